#pragma once
/// Versions of the libraries io is built with (for `percept info`).

#include <string>

namespace percept::io {

/// e.g. "4.6.0".
std::string OpenCvVersion();
/// e.g. "0.7.0"; "unknown" when the library does not say.
std::string YamlCppVersion();

}  // namespace percept::io
