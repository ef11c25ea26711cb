#include "TestSupport.hpp"

#include <fstream>
#include <sstream>

namespace percept::test {

void WriteText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
}

std::string ReadText(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace percept::test

#if defined(__SANITIZE_THREAD__)
// ThreadSanitizer builds (PERCEPT_TSAN): reports from inside third-party libraries percept does
// not build are suppressed: OpenNI2 (pulled in by PCL's io) unlocks a mutex twice at load time,
// and GDAL (tried by OpenCV's imread) takes two of its own locks in both orders.
extern "C" const char* __tsan_default_suppressions() {
    return "called_from_lib:libOpenNI2.so\ndeadlock:libgdal.so\ncalled_from_lib:libgdal.so\n";
}
#endif
