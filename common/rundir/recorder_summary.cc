#include "common/rundir/recorder_summary.h"

#include <fstream>

namespace dnmpc {

std::map<std::string, std::string> readRecorderSummary(const std::string& directory) {
  std::map<std::string, std::string> values;
  std::ifstream in(directory + "/" + kRecorderSummaryFile);
  for (std::string line; std::getline(in, line);) {
    const std::size_t colon = line.find(": ");
    if (line.empty() || line[0] == '#' || colon == std::string::npos) continue;
    values[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return values;
}

}  // namespace dnmpc
