#include "percept/io/Versions.hpp"

#include <opencv2/core/version.hpp>

namespace percept::io {

std::string OpenCvVersion() { return CV_VERSION; }

std::string YamlCppVersion() {
#ifdef PERCEPT_YAML_CPP_VERSION
    return PERCEPT_YAML_CPP_VERSION;
#else
    return "unknown";
#endif
}

}  // namespace percept::io
