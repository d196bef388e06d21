// dnmpc-record: subscribes to the agents' step logs over Fast DDS and writes the run
// directory (common/rundir/run_writer.h, plus daemon.csv and recorder_summary.yaml), in the
// in-process closed loop's order (recording_assembler.h). With `clock` it is also the
// lockstep clock of agent/daemon_protocol.h: it waits until every agent is ready, sends tick n
// once every agent still running has reported step n - 1 (StepDone and step log), and the
// stop tick after the last step.
//
// Dead agents: an agent whose participant leaves discovery (its lease is 5 s) or that has not
// finished a step step_timeout_s after the tick is no longer waited for; whatever it sent is
// kept. plans.csv comes from the raw plans the agents send every plan_every_steps steps.
#pragma once

#include <atomic>
#include <string>

#include "common/settings/scenario_settings.h"

namespace dnmpc {

struct RecorderOptions {
  std::string out_dir;  // run directory (created)
  bool clock = false;   // be the lockstep clock
  int domain_id = 0;
  std::string partition;
  std::string keystore;  // DDS Security keystore (dnmpc-keys), identity "recorder"; empty: none
  bool insecure = false;  // no keystore although the profile is off loopback
  double discovery_timeout_s = 120.0;  // clock: all agents ready by then, else exit 3
  double duration_s = -1.0;            // clock: simulated time (< 0: the scenario's)
  double step_timeout_s = 30.0;        // clock: an agent this late on a step is given up
  double final_timeout_s = 10.0;       // after the stop: wait this long for final records
  int plan_every_steps = 10;           // RunWriter's plan decimation (the agents' too)
  bool progress = false;               // progress line on stderr
};

// Returns the exit code: 0 done (also after SIGINT: what was received is written), 3 the
// agents were not all there in time (clock). Throws std::runtime_error when the directory
// cannot be written, DdsError for Fast DDS failures.
int runRecorder(const ScenarioSettings& scenario, const RecorderOptions& options,
                const std::atomic<bool>& stop_requested);

}  // namespace dnmpc
