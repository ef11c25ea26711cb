#pragma once
// Helpers shared by the test suites: real-data lookup and temporary folders.

#include "percept/core/Error.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <string>

namespace percept::test {

/// The shared real-data folder: $PERCEPT_TEST_DATA, else <source>/../shared/data.
inline std::optional<std::filesystem::path> SharedData(const std::string& sub = {}) {
    std::filesystem::path root;
    if (const char* env = std::getenv("PERCEPT_TEST_DATA"); env && *env) {
        root = env;
    } else {
        root = std::filesystem::path(PERCEPT_SOURCE_DIR).parent_path() / "shared" / "data";
    }
    const auto p = sub.empty() ? root : root / sub;
    if (!std::filesystem::exists(p)) return std::nullopt;
    return p;
}

/// A fresh folder under the system temp dir, removed when the object goes.
class TempDir {
public:
    TempDir() {
        std::random_device rd;
        path_ = std::filesystem::temp_directory_path() /
                ("percept-test-" + std::to_string(rd()) + std::to_string(rd()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

/// Writes text to a file (for bad-input tests).
void WriteText(const std::filesystem::path& file, const std::string& text);
std::string ReadText(const std::filesystem::path& file);

}  // namespace percept::test

/// Skips the test with a clear message when a shared real-data folder is absent.
#define PERCEPT_REQUIRE_DATA(var, sub)                                                     \
    const auto var##_opt = ::percept::test::SharedData(sub);                              \
    if (!var##_opt) {                                                                      \
        GTEST_SKIP() << "real data '" << (sub) << "' not found (set PERCEPT_TEST_DATA or " \
                     << "place ../shared/data beside the source tree)";                  \
    }                                                                                      \
    const std::filesystem::path var = *var##_opt

/// Expects `statement` to throw percept::Error whose message contains `substring`.
#define EXPECT_ERROR_CONTAINS(statement, substring)                                       \
    do {                                                                                  \
        try {                                                                             \
            statement;                                                                    \
            ADD_FAILURE() << "expected percept::Error containing '" << (substring) << "'"; \
        } catch (const ::percept::Error& e) {                                             \
            EXPECT_NE(std::string(e.what()).find(substring), std::string::npos)           \
                << "message was: " << e.what();                                           \
        }                                                                                 \
    } while (false)
