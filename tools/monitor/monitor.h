// dnmpc-monitor's live loop: joins a running fleet as a participant that only reads (the
// agents' step logs, dnmpc/agent_step_log, with a BEST_EFFORT reader: the agents' RELIABLE
// writers send it each record once and never wait for it, repair nothing for it, and count it
// in no acknowledgement), feeds a FleetView, and every refresh draws the terminal view,
// publishes a frame to the web view and appends the snapshot to the snapshots file. It creates
// no writer: with a keystore it authenticates as the `monitor` identity, whose permissions
// allow subscribing only (tools/keys/keystore.h).
#pragma once

#include <atomic>
#include <string>

#include "common/settings/scenario_settings.h"
#include "tools/monitor/web_server.h"

namespace dnmpc::monitor {

enum class TerminalMode { kAuto, kTable, kPlain, kNone };

struct MonitorOptions {
  int domain_id = 0;
  std::string partition;
  std::string keystore;          // DDS Security: identity "monitor"; empty: none
  bool insecure = false;         // --insecure: a profile beyond loopback without a keystore
  double refresh_hz = 4.0;       // views redrawn this often
  TerminalMode terminal = TerminalMode::kAuto;  // auto: a table on a terminal, else plain
  bool http = false;             // serve the web view at http_address
  HttpAddress http_address;
  std::string snapshots_path;    // CSV of every snapshot (docs/monitor.md); empty: none
  bool exit_when_finished = false;  // end once every agent sent its final record
  double wait_s = 0.0;           // > 0: exit 3 when no record came this long after the start
};

// The snapshots file: trajectories.csv's columns (common/rundir/run_writer.h
// kTrajectoriesHeader), then what the monitor adds (nearest -1 and nearest_m empty: none heard).
inline constexpr const char* kSnapshotsHeader =
    "t_s,agent,x_m,vx_mps,y_m,vy_mps,theta_rad,omega_radps,u_right_n,u_left_n,step,speed_mps,"
    "nearest,nearest_m,fallbacks,overruns";

// Returns the exit code: 0 (stopped, or the fleet finished with exit_when_finished), 3 nothing
// heard within wait_s. Throws DdsError for Fast DDS failures, std::runtime_error when the
// snapshots file or the HTTP address cannot be opened.
int runLiveMonitor(const ScenarioSettings& scenario, const MonitorOptions& options,
                   const std::atomic<bool>& stop_requested);

// Serves a run directory (run_replay.h) until stopped; returns 0.
int runReplayServer(const std::string& run_directory, const HttpAddress& address,
                    const std::atomic<bool>& stop_requested);

inline constexpr const char* kMonitorParticipantPrefix = "dnmpc_monitor";

}  // namespace dnmpc::monitor
