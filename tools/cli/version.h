// The version every dnmpc program prints with --version: one definition (dnmpc::cli).
#pragma once

#include <string>

namespace dnmpc {

// The project's version, project(dnmpc VERSION ...) of the top CMakeLists.txt: "0.1.0".
const char* projectVersion();
// `git describe --always --dirty` of the source tree when CMake configured it, "unknown" when
// it was not a git checkout.
const char* gitRevision();
// "PROGRAM VERSION (git REVISION)", the line --version prints.
std::string versionLine(const std::string& program);

}  // namespace dnmpc
