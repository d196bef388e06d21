// `dnmpc-bench ldlt-order`: the hand-written minimum-degree order against SuiteSparse's AMD
// (with the delayed-row fix-up) for our sparse LDL^T (common/linsolve/sparse_ldlt.h).
//   - on Matrix Market KKT matrices (default tests/data/kkt, written by `kkt-capture`): order
//     time, nonzeros of L, flops, factorise + solve time (median of --repeat), inertia and the
//     relative residual of one fixed-seed solve;
//   - with --closed-loop: the in-process closed loop of a scenario once per --order (CPU s per
//     simulated s, solve-time percentiles, fallbacks, and the run's outcome: minimum
//     separation, formation error).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace dnmpc::bench {

struct LdltOrderBenchmarkOptions {
  std::string kkt_dir = "tests/data/kkt";
  int repeat = 200;
  bool closed_loop = false;
  std::string scenario_path = "scenarios/paper_weak.yaml";
  double duration_s = -1.0;                         // < 0: the scenario's
  std::vector<std::string> orders = {"md", "amd"};  // in this order
};

CLI::App* addLdltOrderBenchmarkCommand(CLI::App* app, LdltOrderBenchmarkOptions* options);
int runLdltOrderBenchmark(const LdltOrderBenchmarkOptions& options, std::ostream& out,
                          std::ostream& err);

}  // namespace dnmpc::bench
