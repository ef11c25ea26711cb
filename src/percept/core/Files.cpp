#include "percept/core/Files.hpp"

#include "percept/core/BuildInfo.hpp"
#include "percept/core/Error.hpp"

#include <cstdlib>

namespace percept {

void RequireRegularFile(const std::filesystem::path& file, std::string_view what) {
    std::error_code ec;
    const auto st = std::filesystem::status(file, ec);
    if (ec || !std::filesystem::exists(st)) PERCEPT_THROW("{}: no such {}", file.string(), what);
    if (!std::filesystem::is_regular_file(st))
        PERCEPT_THROW("{}: not a regular file (a folder, FIFO, socket or device), expected a {}", file.string(), what);
}

std::vector<std::filesystem::path> FileSearchPath(const char* env, std::string_view installed, std::string_view source) {
    namespace fs = std::filesystem;
    std::vector<fs::path> out;
    if (const char* v = std::getenv(env); v && *v) out.emplace_back(v);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) out.push_back(exe.parent_path().parent_path() / "share" / "percept" / installed);
    out.push_back(fs::path(build::kSourceDir) / source);
    return out;
}

}  // namespace percept
