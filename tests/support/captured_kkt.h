// The KKT matrices captured from paper_weak (tests/data/kkt, `dnmpc-bench kkt-capture`), for the
// linsolve and Ipopt adapter tests.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace dnmpc::testing {

// The .mtx files of tests/data/kkt under $DNMPC_SOURCE_DIR (or ".") in name order; empty when
// the directory is missing.
inline std::vector<std::filesystem::path> capturedKktMatrices() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  const std::filesystem::path dir =
      std::filesystem::path(root != nullptr ? root : ".") / "tests" / "data" / "kkt";
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".mtx") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace dnmpc::testing
