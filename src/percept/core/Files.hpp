#pragma once
/// Checks for the files percept reads.
#include <filesystem>
#include <string_view>

namespace percept {

/// Throws percept::Error "<file>: no such <what>" when it does not exist, and "<file>: not a
/// regular file (a folder, FIFO, socket or device)" when it is something a reader could block
/// on or never finish: a FIFO given as a cloud, image or YAML file blocked for ever.
void RequireRegularFile(const std::filesystem::path& file, std::string_view what = "file");

}  // namespace percept
