// The error for a bad scenario (user input). It carries the key path of the offending value
// (e.g. "agents[2].initial_state") so the YAML layer can add the file name and line; the
// message reads "source:line: key_path: detail", or "key_path: detail" when built in code.
#pragma once

#include <stdexcept>
#include <string>

namespace dnmpc {

class ScenarioError : public std::runtime_error {
 public:
  // An error found without a file (validateScenario on settings built in code).
  ScenarioError(std::string key_path, std::string detail)
      : std::runtime_error(formatMessage("", 0, key_path, detail)),
        key_path_(std::move(key_path)),
        detail_(std::move(detail)) {}
  // An error located in a file; line is 1-based (0: unknown). An empty key path means the
  // document as a whole.
  ScenarioError(std::string source_name, int line, std::string key_path, std::string detail)
      : std::runtime_error(formatMessage(source_name, line, key_path, detail)),
        source_name_(std::move(source_name)),
        line_(line),
        key_path_(std::move(key_path)),
        detail_(std::move(detail)) {}

  const std::string& sourceName() const { return source_name_; }
  int line() const { return line_; }
  const std::string& keyPath() const { return key_path_; }
  const std::string& detail() const { return detail_; }

 private:
  static std::string formatMessage(const std::string& source_name, int line,
                                   const std::string& key_path, const std::string& detail) {
    std::string message;
    if (!source_name.empty()) {
      message += source_name + ":";
      if (line > 0) message += std::to_string(line) + ":";
      message += " ";
    }
    if (!key_path.empty()) message += key_path + ": ";
    return message + detail;
  }

  std::string source_name_;
  int line_ = 0;
  std::string key_path_;
  std::string detail_;
};

}  // namespace dnmpc
