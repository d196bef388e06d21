#include "tools/cli/version.h"

#include "version_config.h"

namespace dnmpc {

const char* projectVersion() { return DNMPC_PROJECT_VERSION; }

const char* gitRevision() { return DNMPC_GIT_REVISION; }

std::string versionLine(const std::string& program) {
  return program + " " + projectVersion() + " (git " + gitRevision() + ")";
}

}  // namespace dnmpc
