// `dnmpc-bench collision`: the collision success rate over random crossings. For every N in
// --agents, every mode in --modes (collision.mode) and --seeds seeds from --first-seed (default
// 1) it generates a random crossing (tools/scenario/scenario_generator.h) on the base scenario,
// runs the in-process
// closed loop (runClosedLoop) and scores the run (scoreCollisionRun). Prints one progress line
// per run on stderr and a Markdown table per (N, mode) on stdout, and writes every run and the
// summary as JSON (--json). --jobs J runs J forked worker processes, worker w taking runs
// w, w + J, ...; each sends its rows back through a pipe (Ipopt is not trusted across threads).
//
// A run is a success when no pair of agents is ever closer than collision.safety_radius_m
// (true positions at every step) AND, at the end of the run (the last step's state), every
// agent with its own path (independent agents, the leader) is within goal_tolerance_m of the
// path's end or past it along the last segment's direction ((p - end) . direction >= 0).
// Time to goal: the first step at which that holds, against the straight-line time (path length
// / cruise speed). Percentiles are common/analysis quantile (linear interpolation).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "common/bus/packets.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc::bench {

struct CollisionBenchmarkOptions {
  std::string base_path = "scenarios/crossing.yaml";  // every section but the agents
  std::vector<int> agents = {4, 8, 12, 16};
  int seeds = 20;                                     // seeds first_seed..first_seed+seeds-1
  int first_seed = 1;
  // Empty: defaultCrossingRadius_m(N); one value: every N; else one per --agents entry.
  std::vector<double> radius_m;
  std::vector<std::string> modes = {"potential", "constraints"};
  double duration_s = -1.0;                           // < 0: the generated duration
  int jobs = 1;                                       // worker processes
  std::string json_path = "runs/bench_collision.json";
};

// 30 m for N <= 4, 40 m for N <= 8, 50 m above.
double defaultCrossingRadius_m(int agents);

struct CollisionScoreOptions {
  double goal_tolerance_m = 2.0;        // "at the end": within this of the path's end, or past it
  double deep_intrusion_fraction = 0.8; // a pair closer than this times R_min is counted apart
};

struct CollisionRunScore {
  double safety_radius_m = 0.0;
  double min_separation_m = 0.0;        // over all pairs and steps (analyseRun); NaN: < 2 agents
  int min_separation_pair[2] = {-1, -1};
  double min_separation_time_s = 0.0;
  bool separated = true;                // no pair ever closer than R_min
  bool deep_intrusion = false;          // some pair closer than deep_intrusion_fraction R_min
  std::vector<int> scored_agents;       // ids of the agents with their own path
  std::vector<double> straight_line_time_s;  // per scored agent: path length / cruise speed
  std::vector<double> goal_time_s;      // per scored agent: first time at the goal; NaN: never
  int at_goal_at_end = 0;               // scored agents at the goal at their last step
  int never_reached = 0;                // scored agents never at the goal
  double goal_time_ratio_mean = 0.0;    // mean goal_time / straight_line_time of those that got
                                        // there; NaN when none did
  bool success = false;                 // separated and every scored agent at the goal at the end
  int solves = 0;                       // agent-steps
  int fallbacks = 0;
  double step_cpu_s = 0.0;              // sum of the reports' step_cpu_time_s
  double sim_duration_s = 0.0;          // steps x T
};

// Scores one run's reports (agent by agent within a step, steps in order, as runClosedLoop
// returns them) against the scenario it ran. Throws RunDataError for reports that do not fit it.
CollisionRunScore scoreCollisionRun(const ScenarioSettings& scenario,
                                    const std::vector<AgentStepReport>& reports,
                                    const CollisionScoreOptions& options = {});

CLI::App* addCollisionBenchmarkCommand(CLI::App* app, CollisionBenchmarkOptions* options);
// Throws scenario::ScenarioGeneratorError for an N the radius cannot hold (a usage error). A run
// that throws, or a worker that dies, is listed under "failures" in the JSON and on stderr; the
// table and JSON hold the runs that finished, and the result is 1.
int runCollisionBenchmark(const CollisionBenchmarkOptions& options, std::ostream& out,
                          std::ostream& err);

}  // namespace dnmpc::bench
