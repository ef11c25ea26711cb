#include "percept/nn/ModelPath.hpp"

#include "percept/core/BuildInfo.hpp"
#include "percept/core/Error.hpp"

#include <cstdlib>
#include <system_error>

namespace percept::nn {

namespace fs = std::filesystem;

std::vector<fs::path> ModelSearchPath() {
    std::vector<fs::path> out;
    if (const char* env = std::getenv("PERCEPT_MODELS_DIR"); env && *env) out.emplace_back(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) out.push_back(exe.parent_path().parent_path() / "share" / "percept" / "models");
    out.push_back(fs::path(build::kSourceDir) / "models");
    return out;
}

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
