#pragma once
// Shared by the fuzz targets: the contract every reader keeps is "a percept::Error or a
// result"; any other exception (bad_alloc, std::out_of_range, an OpenCV assertion) escapes the
// target and libFuzzer reports it as a crash, as it does ASan's and UBSan's findings.
#include "percept/core/Error.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace percept::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// The input written to a file of this process (readers that take a path), in a folder of its
/// own under the temp folder; the same path every call.
inline std::filesystem::path AsFile(const std::uint8_t* data, std::size_t size, const std::string& name) {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("percept-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    const auto file = dir / name;
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
    return file;
}

/// Runs `read`; a percept::Error is the expected answer to bad input.
template <typename F>
int Expect(F&& read) {
    try {
        read();
    } catch (const percept::Error&) {
    }
    return 0;
}

}  // namespace percept::fuzz
