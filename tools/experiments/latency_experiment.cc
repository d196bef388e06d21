// dnmpc-experiment latency (tools/experiments/experiments.h): real-time runs with the vehicles
// in dnmpc-sim, so that a late command is really late at the vehicle (it holds the previous one
// until the new one arrives), a computing delay added to every step, compensation off and on.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/analysis/real_time_timing.h"
#include "common/analysis/run_data.h"
#include "common/core/stop_signal.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "tools/experiments/experiments.h"
#include "tools/launch/multi_process_run.h"

namespace dnmpc::experiments {

int runLatencyExperiment(const ExperimentContext& context, const LatencyOptions& options) {
  const ScenarioSettings base = loadScenarioFile(scenarioPath(context, options.scenario));
  if (!(options.gust_force_n >= 0.0)) {
    throw std::invalid_argument("latency: --gust-force-n: expected >= 0");
  }
  installStopHandlers();
  Table table;
  table.title = "Computing delay in real time, with and without latency compensation (" +
                base.name + ", " + cell(options.duration_s, 3) + " s, dnmpc-sim)";
  table.columns = {"added_delay_ms",       "compensation",
                   "command_delay_mean_ms", "command_delay_max_ms",
                   "predicted_mean_ms",     "overrun_rate_after_5s", "skipped_steps",
                   "held_vehicle_steps",    "formation_error_rms_m",
                   "formation_error_rms_after_settle_m", "min_separation_m",
                   "collisions"};
  int index = 0;
  for (double added_ms : options.added_delay_ms) {
    if (!(added_ms >= 0.0) || added_ms >= 1e3 * base.horizon.sample_time_s * 10.0) {
      throw std::invalid_argument("latency: --added-delay-ms: expected values in [0, 10 T)");
    }
    for (bool compensate : {false, true}) {
      ScenarioSettings scenario = base;
      scenario.simulation.gust_force_n = options.gust_force_n;
      scenario.simulation.seed = options.seed;
      scenario.name = base.name + "_latency" + std::to_string(index++);
      validateScenario(scenario);
      const std::string directory = context.out_directory + "/runs/" + scenario.name;
      std::error_code error;
      std::filesystem::remove_all(directory, error);
      std::filesystem::create_directories(context.out_directory + "/runs");
      const std::string scenario_path = directory + ".yaml";
      std::ofstream(scenario_path) << scenarioToYaml(scenario);
      progressLine(context, "latency: added " + cell(added_ms, 3) + " ms, compensation " +
                                (compensate ? "on" : "off"));
      MultiProcessOptions run;
      run.scenario_path = scenario_path;
      run.out_dir = directory;
      run.mode = DaemonMode::kRealTime;
      run.duration_s = options.duration_s;
      run.progress = !context.quiet;
      run.run_report = false;
      run.simulator = true;
      run.compensate_latency = compensate;
      run.added_compute_delay_s = added_ms * 1e-3;
      const int code = runMultiProcess(scenario, run, g_stop_requested);
      if (code != 0) {
        throw std::runtime_error("latency: the run in " + directory + " exited " +
                                 std::to_string(code) + " (its logs/ say why)");
      }
      const RunOutcome outcome = analyseRunDirectory(context, scenario, directory);
      const RealTimeTiming timing =
          realTimeTiming(readDaemonFile(directory), kRealTimeSettledAfterS);
      long long held = 0;
      for (const SimulatedVehicleRow& row : readSimulatorFile(directory)) {
        held += row.command_offset_s < 0.0 ? 1 : 0;
      }
      const RunMetrics& m = outcome.analysis.metrics;
      table.rows.push_back({cell(added_ms, 3), compensate ? "on" : "off",
                            cell(timing.mean_command_delay_ms), cell(timing.max_command_delay_ms),
                            cell(timing.mean_predicted_ms), cell(timing.overrun_rate),
                            cell(static_cast<long long>(timing.skipped_steps)),
                            cell(held), cell(m.formation_error_rms_m),
                            cell(m.formation_error_rms_after_settle_m), cell(m.min_separation_m),
                            cell(static_cast<long long>(m.collisions))});
    }
  }
  table.notes =
      "Real-time multi-process runs (dnmpc-launch --simulator --mode realtime): the vehicles in "
      "dnmpc-sim, which holds each vehicle's last command until the next arrives. Every agent "
      "waits added_delay_ms after each solve before sending its command "
      "(dnmpc-agent --added-compute-delay-ms), as a slower computer would. Compensation: "
      "dnmpc-agent --compensate-latency, the measurement predicted over the recent delays "
      "under the command in force. Command delay (daemon.csv command_delay_ms) and overruns over "
      "the agent-steps from t = 5 s (common/analysis/real_time_timing.h), and so are the "
      "skipped steps: late steps the agents went past (a step ending more than a period after "
      "the next tick); held vehicle-steps: simulator.csv rows "
      "where no command meant for the step arrived within it. Formation error RMS over "
      "followers on the settled "
      "straight segments (common/analysis/run_metrics.h).";
  writeTable(context, "latency", table);
  plotExperiment(context, "latency");
  return 0;
}

}  // namespace dnmpc::experiments
