// The experiments of dnmpc-experiment: each runs in-process closed loops with modified settings
// and writes a table (NAME.md, NAME.csv), its series and a plot (NAME.png) into the out directory.
//   filters  spatial vs average vs forgetting (and no potential): minimum separation, when
//            repulsion starts and the separation then, on the crossing and paper scenarios
//   codecs   rate-distortion of every codec size on recorded closed-loop plans, and the
//            closed-loop effect of each codec
//   delays   maximum delay swept from 0 to 10 T: formation error, separation, packets dropped
//   wire     bytes per packet of each codec against raw, measured on closed loops
//   disturbances  the plant off the model (simulation: section): gusts, mass mismatch, sensor
//            noise, each swept alone, then combined: formation error, separation, fallbacks
//   latency  real time, multi-process with dnmpc-sim: a computing delay added to every step,
//            with and without latency compensation: delay, held steps, formation error
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/experiments/experiment_support.h"

namespace dnmpc::experiments {

struct FiltersOptions {
  std::string crossing_scenario = "scenarios/crossing_potential.yaml";
  std::string paper_scenario = "scenarios/paper_weak.yaml";
  double crossing_duration_s = 20.0;  // the four meet at the origin near t = 10 s
  double paper_duration_s = 40.0;     // convergence and the first corner (t = 30 s)
  // Filters compared; nothing: the potential off.
  std::vector<std::optional<FilterKind>> filters = {FilterKind::kSpatial, FilterKind::kAverage,
                                                    FilterKind::kForgetting, std::nullopt};
  double evasion_threshold_m = 1.0;  // deviation from the own goal that counts as evading
};
int runFiltersExperiment(const ExperimentContext& context, const FiltersOptions& options);

struct CodecsOptions {
  std::string scenario = "scenarios/paper_weak.yaml";
  std::string plans_directory;      // a run with plans.csv; empty: record one
  double record_duration_s = 15.0;  // of the recording run (every plan kept)
  int max_plans_per_agent = 150;    // consecutive plans re-encoded per agent
  std::vector<double> nn_hidden = {2, 4, 6, 8, 10};
  std::vector<double> chebyshev_coefficients = {4, 6, 8, 10, 12, 14, 16, 18, 20};
  double closed_loop_duration_s = 40.0;  // through the first corner
  std::vector<CodecKind> closed_loop_codecs = {CodecKind::kNeuralNetwork, CodecKind::kChebyshev,
                                               CodecKind::kRaw};
};
int runCodecsExperiment(const ExperimentContext& context, const CodecsOptions& options);

struct DelaysOptions {
  std::string scenario = "scenarios/paper_weak.yaml";
  double duration_s = 40.0;                                   // through the first corner
  std::vector<double> max_delay_steps = {0, 2, 4, 6, 8, 10};  // in units of T
  double loss_threshold_s = -1.0;                             // < 0: the scenario's
};
int runDelaysExperiment(const ExperimentContext& context, const DelaysOptions& options);

struct WireOptions {
  std::string scenario = "scenarios/paper_weak.yaml";
  double duration_s = 5.0;
  std::vector<CodecKind> codecs = {CodecKind::kNeuralNetwork, CodecKind::kChebyshev,
                                   CodecKind::kRaw};
  std::vector<double> nn_hidden = {2, 4, 6, 8, 10};
  std::vector<double> chebyshev_coefficients = {4, 8, 14, 20};
};
int runWireExperiment(const ExperimentContext& context, const WireOptions& options);

struct DisturbancesOptions {
  std::string scenario = "scenarios/paper_weak.yaml";
  double duration_s = 80.0;                               // the whole mission, both corners
  std::vector<double> gust_force_n = {0.25, 0.5, 1.0, 2.0};  // std. dev. per component
  std::vector<double> mass_factor = {0.8, 1.2, 1.5, 2.0};
  std::vector<double> position_noise_m = {0.05, 0.1, 0.2};
  double gust_period_s = 1.0;
  std::uint64_t seed = 1;
  // estimation.disturbance_gain of the controllers: every case runs once per gain (0: the
  // paper's controller; > 0: offset-free MPC).
  std::vector<double> disturbance_gains = {0.0};
};
int runDisturbancesExperiment(const ExperimentContext& context,
                              const DisturbancesOptions& options);

struct LatencyOptions {
  std::string scenario = "scenarios/paper_weak.yaml";
  double duration_s = 40.0;  // through the first corner (t = 30 s)
  std::vector<double> added_delay_ms = {0.0, 30.0, 60.0, 90.0};
  double gust_force_n = 0.0;  // simulation.gust_force_n of every run
  std::uint64_t seed = 1;
};
// Each case is a real-time dnmpc-launch --simulator run (the wall time of the run, one case
// after the other; nothing else should load the machine meanwhile).
int runLatencyExperiment(const ExperimentContext& context, const LatencyOptions& options);

}  // namespace dnmpc::experiments
