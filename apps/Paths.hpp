#pragma once
// Where percept looks for its models and for test data.

#include "percept/nn/ModelPath.hpp"

#include <filesystem>
#include <vector>

namespace percept::apps {

using nn::ModelSearchPath;

/// Candidate data folders: $PERCEPT_TEST_DATA, <source tree>/../shared/data.
std::vector<std::filesystem::path> DataSearchPath();
/// Scenario folders: $PERCEPT_SCENARIOS_DIR, <prefix>/share/percept/scenarios, <source>/config/scenarios.
std::vector<std::filesystem::path> ScenarioDirs();
/// A scenario file by path or by name in the scenario folders; throws percept::Error otherwise.
std::filesystem::path FindScenario(const std::string& name);
/// The folder holding the running executable.
std::filesystem::path ExecutableDir();

}  // namespace percept::apps
