// `dnmpc-bench frame`: does a run depend on the compass direction? Runs a scenario and its rigid
// transform (dnmpc-scenario transform: rotation, mirror) in process and prints how far the
// transformed run strays from the original run transformed, against the time.
//
// compareTransformedRuns is the one definition of that difference, used by the frame-invariance
// test too: for every (stamp, agent) present in both runs, the distance between
// transformState(original state) and the transformed run's state, and the heading difference
// wrapped to (-pi, pi].
//
// --perturb-m E moves agent 1's initial x by E metres in the transformed run: a run of the
// untransformed scenario with --perturb-m shows how sensitive the closed loop is to a tiny
// change, the scale against which a direction dependence can be read.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "agent/closed_loop.h"
#include "tools/scenario/scenario_generator.h"

namespace dnmpc::bench {

struct TransformedRunDifference {
  double position_m = 0.0;     // largest over the compared steps
  double heading_rad = 0.0;
  std::size_t compared = 0;    // (stamp, agent) pairs in both runs
  // First stamp at which the position difference exceeds `parting_m` (< 0: never).
  double first_parting_s = -1.0;
  int first_parting_agent = 0;
};

std::ostream& operator<<(std::ostream& out, const TransformedRunDifference& d);

// Steps up to and including until_s (< 0: all).
TransformedRunDifference compareTransformedRuns(const ClosedLoopResult& original,
                                                const ClosedLoopResult& transformed,
                                                const scenario::TransformOptions& transform,
                                                double until_s = -1.0, double parting_m = 1e-3);

struct FrameBenchmarkOptions {
  std::string scenario_path = "scenarios/paper_weak.yaml";
  double rotate_deg = 90.0;
  bool mirror = false;
  double perturb_m = 0.0;
  std::string codec;             // empty: the scenario's codec.kind
  double duration_s = -1.0;      // < 0: the scenario's
  std::vector<double> report_s;  // times to report (default: every 10 s and the end)
};

CLI::App* addFrameBenchmarkCommand(CLI::App* app, FrameBenchmarkOptions* options);
int runFrameBenchmark(const FrameBenchmarkOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dnmpc::bench
