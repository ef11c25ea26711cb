#include "Paths.hpp"

#include "percept/core/BuildInfo.hpp"
#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"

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

std::vector<fs::path> ScenarioDirs() { return FileSearchPath("PERCEPT_SCENARIOS_DIR", "scenarios", "config/scenarios"); }

fs::path FindScenario(const std::string& name) {
    if (fs::is_regular_file(name)) return name;
    for (const fs::path& d : ScenarioDirs()) {
        if (fs::is_regular_file(d / (name + ".yaml"))) return d / (name + ".yaml");
    }
    PERCEPT_THROW("no scenario '{}' (not a file, and not in the scenario folders; see percept sim --list)",
                  name);
}

}  // namespace percept::apps
