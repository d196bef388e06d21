// Reading a run directory back (the files common/rundir/run_writer.h writes): trajectories.csv
// and steps.csv joined into one AgentStepReport per agent and step, packets.csv into
// PacketEvents. Columns are found by their header names, so a writer that adds columns does not
// break the reader; a missing column or a bad value is a RunDataError naming the file, the line
// and the column.
#pragma once

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/bus/packets.h"
#include "common/rundir/run_writer.h"

namespace dnmpc {

// Bad run-directory input: "path:line:column (column_name): what was wrong, what was expected".
class RunDataError : public std::invalid_argument {
 public:
  explicit RunDataError(const std::string& message) : std::invalid_argument(message) {}
};

struct RunData {
  // One per agent and step, in file order (agent by agent within a step, steps in order), as
  // runClosedLoop returns them. solve_time_s, codec_fit_time_s and step_cpu_time_s come from
  // the millisecond columns.
  std::vector<AgentStepReport> steps;
  std::vector<PacketEvent> packets;
};

// Seconds as written by the run writer ("%.12g") to the nanosecond stamp they came from.
std::int64_t secondsToNanoseconds(double seconds);

// The parsers of the three files; source_name is used in error messages.
std::vector<AgentStepReport> readTrajectoriesCsv(std::istream& csv, const std::string& source_name);
// Fills the step columns of reports, which must hold the trajectories rows of the same run in
// the same order (same t_s and agent per row); throws RunDataError otherwise.
void readStepsCsv(std::istream& csv, const std::string& source_name,
                  std::vector<AgentStepReport>* reports);
std::vector<PacketEvent> readPacketsCsv(std::istream& csv, const std::string& source_name);

// A row of daemon.csv (multi-process runs: the daemons' timing per agent and step, written by
// dnmpc-record), the columns the analyses use.
struct DaemonStepRow {
  std::int64_t time_ns = 0;
  std::int32_t agent_id = 0;
  bool real_time = false;
  double step_wall_s = 0.0;
  bool overrun = false;
  bool deadline_missed = false;
  double command_delay_s = 0.0;      // real time: tick to command ready
  double measurement_age_s = 0.0;    // step time minus the measurement's stamp
  double predicted_s = 0.0;          // latency compensation's prediction (0: off)
  std::uint64_t skipped_before = 0;  // real time: late steps skipped just before this one
  // The agent process's CPU time when it sent the record; -1: not in the file (an older one).
  double process_cpu_s = -1.0;
};
std::vector<DaemonStepRow> readDaemonCsv(std::istream& csv, const std::string& source_name);

// The rows of simulator.csv (dnmpc-sim; common/rundir/run_writer.h: kSimulatorHeader).
std::vector<SimulatedVehicleRow> readSimulatorCsv(std::istream& csv,
                                                  const std::string& source_name);

// Opens DIR/NAME and parses it with one of the readers above; RunDataError when it cannot.
std::vector<DaemonStepRow> readDaemonFile(const std::string& directory);
std::vector<SimulatedVehicleRow> readSimulatorFile(const std::string& directory);

// Reads DIR/trajectories.csv, DIR/steps.csv and DIR/packets.csv. Throws RunDataError naming the
// file when one cannot be opened or is malformed.
RunData readRunDirectory(const std::string& directory);

}  // namespace dnmpc
