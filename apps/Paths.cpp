#include "Paths.hpp"

#include "percept/core/BuildInfo.hpp"

#include <cstdlib>
#include <system_error>

namespace percept::apps {

namespace fs = std::filesystem;

fs::path ExecutableDir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::current_path() : exe.parent_path();
}

std::vector<fs::path> DataSearchPath() {
    std::vector<fs::path> out;
    if (const char* env = std::getenv("PERCEPT_TEST_DATA"); env && *env) out.emplace_back(env);
    out.push_back(fs::path(build::kSourceDir).parent_path() / "shared" / "data");
    return out;
}

}  // namespace percept::apps
