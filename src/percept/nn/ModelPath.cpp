#include "percept/nn/ModelPath.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"

#include <system_error>

namespace percept::nn {

namespace fs = std::filesystem;

std::vector<fs::path> ModelSearchPath() { return FileSearchPath("PERCEPT_MODELS_DIR", "models", "models"); }

fs::path TryFindModelFile(const fs::path& relative) {
    std::error_code ec;
    if (relative.is_absolute() || relative.string().rfind("./", 0) == 0)
        return fs::exists(relative, ec) ? relative : fs::path();
    for (const auto& dir : ModelSearchPath())
        if (fs::exists(dir / relative, ec)) return dir / relative;
    if (fs::exists(relative, ec) && fs::is_regular_file(relative, ec)) return relative;
    return {};
}

fs::path FindModelFile(const fs::path& relative) {
    fs::path found = TryFindModelFile(relative);
    if (!found.empty()) return found;
    std::string dirs;
    for (const auto& dir : ModelSearchPath()) dirs += (dirs.empty() ? "" : ", ") + dir.string();
    PERCEPT_THROW("model file {} not found (looked in {}); fetch the models with "
                  "scripts/fetch-models.sh, or set PERCEPT_MODELS_DIR",
                  relative.string(), dirs);
}

}  // namespace percept::nn
