#pragma once
// Runs the percept executable as a user would and collects its exit code and output.
#include "TestSupport.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace percept::test {

struct CommandResult {
    int code = -1;
    std::string out, err;
};

/// `percept ARGS` in the folder `cwd` (empty: the current one), stdout and stderr captured.
inline CommandResult RunPercept(const std::string& args, const std::filesystem::path& cwd = {}) {
    TempDir capture;
    std::string cmd = std::string(PERCEPT_EXE) + " " + args + " >" + (capture / "out").string() + " 2>" +
                      (capture / "err").string();
    if (!cwd.empty()) cmd = "cd " + cwd.string() + " && " + cmd;
    const int status = std::system(cmd.c_str());
    CommandResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadText(capture / "out");
    r.err = ReadText(capture / "err");
    return r;
}

}  // namespace percept::test
