// `dnmpc-bench kkt-capture [SCENARIO] --out DIR`: runs the in-process closed loop and writes
// KKT matrices that Ipopt handed to our LDL^T (common/ipopt/ma27_compatible.h) at a small
// barrier parameter, as Matrix Market files with mu and the inertia Ipopt expected. Which
// solves: the --hardest ones (most interior-point iterations, at different steps: the corners)
// and the first ones after --spread evenly spaced times. Of a solve, the matrix of its last
// iteration whose mu is <= --max-mu (the last factorisation before Ipopt's intermediate
// callback: the one whose step Ipopt took).
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace dnmpc::bench {

struct KktCaptureOptions {
  std::string scenario_path = "scenarios/paper_weak.yaml";
  double duration_s = -1.0;  // < 0: the scenario's
  std::string out_dir;       // required
  double max_mu = 1e-6;
  int hardest = 2;
  int spread = 2;
};

CLI::App* addKktCaptureCommand(CLI::App* app, KktCaptureOptions* options);
int runKktCapture(const KktCaptureOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dnmpc::bench
