#pragma once
// Where percept looks for its models and for test data.

#include "percept/nn/ModelPath.hpp"

#include <filesystem>
#include <vector>

namespace percept::apps {

using nn::ModelSearchPath;

/// Candidate data folders: $PERCEPT_TEST_DATA, <source tree>/../shared/data.
std::vector<std::filesystem::path> DataSearchPath();
/// The folder holding the running executable.
std::filesystem::path ExecutableDir();

}  // namespace percept::apps
