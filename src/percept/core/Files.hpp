#pragma once
/// Checks for the files percept reads.
#include <filesystem>
#include <string_view>
#include <vector>

namespace percept {

/// Throws percept::Error "<file>: no such <what>" when it does not exist, and "<file>: not a
/// regular file (a folder, FIFO, socket or device)" when it is something a reader could block
/// on or never finish: a FIFO given as a cloud, image or YAML file blocked for ever.
void RequireRegularFile(const std::filesystem::path& file, std::string_view what = "file");

/// Where percept looks for a kind of its files, in order: $<env> when set, the installed
/// <prefix>/share/percept/<installed> (prefix: the running executable's folder's parent), and
/// the source tree's <source> (e.g. "models", "web", "config/scenarios").
std::vector<std::filesystem::path> FileSearchPath(const char* env, std::string_view installed, std::string_view source);

}  // namespace percept
