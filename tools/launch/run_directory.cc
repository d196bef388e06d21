#include "tools/launch/run_directory.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace dnmpc {

std::string runDirectoryStem(const std::string& scenario_name) {
  std::string stem = scenario_name;
  for (char& c : stem) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    if (!keep) c = '_';
  }
  // "." and ".." would not name a new directory.
  if (stem.find_first_not_of('.') == std::string::npos) stem = "run";
  return stem;
}

std::string createRunDirectory(const std::string& parent, const std::string& scenario_name,
                               std::time_t now) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(parent.empty() ? "." : parent, error);
  if (error) {
    throw std::runtime_error("cannot create the runs directory '" + parent +
                             "': " + error.message());
  }
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  const fs::path base =
      fs::path(parent.empty() ? "." : parent) / (runDirectoryStem(scenario_name) + "-" + stamp);
  for (int n = 1; n < 10000; ++n) {
    const fs::path candidate = n == 1 ? base : fs::path(base.string() + "-" + std::to_string(n));
    // create_directory is atomic: false (no error) when the path exists, whoever made it.
    if (fs::create_directory(candidate, error)) return candidate.string();
    if (error) {
      throw std::runtime_error("cannot create the run directory '" + candidate.string() +
                               "': " + error.message());
    }
  }
  throw std::runtime_error("cannot create a run directory: " + base.string() +
                           "-2 ... -9999 all exist");
}

}  // namespace dnmpc
