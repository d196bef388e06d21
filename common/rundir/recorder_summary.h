// recorder_summary.yaml: dnmpc-record's totals of a multi-process run (agents lost and rejoined,
// delivery timeouts, overruns, ...), one "key: value" line each, written by
// tools/record/recorder.cc and read by dnmpc-launch and the tests.
#pragma once

#include <map>
#include <string>

namespace dnmpc {

inline constexpr const char* kRecorderSummaryFile = "recorder_summary.yaml";

// The "key: value" lines of DIRECTORY/recorder_summary.yaml (comments and other lines skipped);
// empty when the file is missing.
std::map<std::string, std::string> readRecorderSummary(const std::string& directory);

}  // namespace dnmpc
