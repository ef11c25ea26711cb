#include "percept/core/Files.hpp"

#include "percept/core/Error.hpp"

namespace percept {

void RequireRegularFile(const std::filesystem::path& file, std::string_view what) {
    std::error_code ec;
    const auto st = std::filesystem::status(file, ec);
    if (ec || !std::filesystem::exists(st)) PERCEPT_THROW("{}: no such {}", file.string(), what);
    if (!std::filesystem::is_regular_file(st))
        PERCEPT_THROW("{}: not a regular file (a folder, FIFO, socket or device), expected a {}", file.string(), what);
}

}  // namespace percept
