// dnmpc-monitor --replay RUN_DIR: a recorded run turned into the frames of a live one. The run
// directory's files (docs/run-directory.md: scenario.yaml, trajectories.csv, steps.csv,
// packets.csv, plans.csv, neighbour_plans.csv, and daemon.csv when the run had one) become the
// step records the agents would have sent (AgentStepLog), fed step by step through the same
// FleetView as a live fleet's, one frame per step.
#pragma once

#include <string>
#include <vector>

#include "common/bus/daemon_messages.h"
#include "tools/monitor/fleet_view.h"

namespace dnmpc::monitor {

struct Replay {
  FleetLayout layout;
  std::vector<std::string> frames;  // frameJson, one per step, plans only where they changed
};

// The run's records in step order (within a step, in trajectories.csv's order). Throws
// std::invalid_argument (RunDataError, ScenarioError) naming the file, the line and the column
// of what is wrong, or a file that is missing.
std::vector<AgentStepLog> readRunRecords(const std::string& run_directory,
                                         const FleetLayout& layout);

// Reads the run directory (its scenario.yaml for the layout) and makes its frames.
Replay loadReplay(const std::string& run_directory);

// The frames as one JSON array.
std::string framesJson(const std::vector<std::string>& frames);

}  // namespace dnmpc::monitor
