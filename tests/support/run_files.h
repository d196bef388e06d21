// Reading a recorded run directory in the multi-process tests (tests/tools/launch,
// tests/container): whole files, CSV columns by name, recorder_summary.yaml.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/rundir/recorder_summary.h"

namespace dnmpc::testing {

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The index of a named column in a CSV file's header (-1: none, a test failure unless the file
// may still be being created).
inline int columnIndex(const std::string& path, const std::string& name, bool required = true) {
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  std::stringstream fields(header);
  int index = 0;
  for (std::string field; std::getline(fields, field, ','); ++index) {
    if (field == name) return index;
  }
  if (required) ADD_FAILURE() << path << " has no column " << name;
  return -1;
}

// A CSV file as rows of fields, header and empty lines dropped; a last line still being
// written (no newline yet) is left out.
inline std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (in.eof()) break;
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

// "key: value" lines of DIRECTORY/recorder_summary.yaml (common/rundir/recorder_summary.h).
inline std::map<std::string, std::string> readSummary(const std::string& directory) {
  return readRecorderSummary(directory);
}

}  // namespace dnmpc::testing
