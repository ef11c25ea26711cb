#pragma once
// Where percept looks for its models and for test data.

#include <filesystem>
#include <vector>

namespace percept::apps {

/// Candidate model folders, in search order: $PERCEPT_MODELS_DIR, <prefix>/share/percept/models
/// next to the executable, <source tree>/models.
std::vector<std::filesystem::path> ModelSearchPath();
/// Candidate data folders: $PERCEPT_TEST_DATA, <source tree>/../shared/data.
std::vector<std::filesystem::path> DataSearchPath();
/// The folder holding the running executable.
std::filesystem::path ExecutableDir();

}  // namespace percept::apps
