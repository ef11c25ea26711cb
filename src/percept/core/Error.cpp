#include "percept/core/Error.hpp"

#include <filesystem>

namespace percept::detail {

void ThrowEnsureFailure(const char* condition, const char* file, int line,
                        const std::string& message) {
    const std::string where = std::filesystem::path(file).filename().string();
    throw Error(fmt::format("{} [{} failed at {}:{}]", message, condition, where, line));
}

}  // namespace percept::detail
