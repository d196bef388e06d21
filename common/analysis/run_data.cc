#include "common/analysis/run_data.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include "common/core/types.h"

namespace dnmpc {
namespace {

// One CSV file read line by line; fields are looked up by header name and parsed with the
// file, line and column in every error.
class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source_name, const std::vector<std::string>& required)
      : in_(in), source_(std::move(source_name)) {
    std::string header;
    if (!std::getline(in_, header)) fail(1, 0, "", "the file is empty; expected a header line");
    stripCarriageReturn(&header);
    line_number_ = 1;
    split(header, &header_);
    for (std::size_t c = 0; c < header_.size(); ++c) columns_[header_[c]] = c;
    for (const std::string& name : required) {
      if (columns_.count(name) == 0) {
        fail(1, 0, "", "missing column '" + name + "' in the header '" + header + "'");
      }
    }
  }

  // Advances to the next non-empty line; false at the end of the file.
  bool next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      stripCarriageReturn(&line);
      if (line.empty()) continue;
      split(line, &fields_);
      if (fields_.size() != header_.size()) {
        fail(line_number_, 0, "",
             "expected " + std::to_string(header_.size()) +
                 " comma-separated fields as in the "
                 "header, found " +
                 std::to_string(fields_.size()));
      }
      return true;
    }
    return false;
  }

  int lineNumber() const { return line_number_; }
  bool has(const std::string& name) const { return columns_.count(name) != 0; }
  const std::string& source() const { return source_; }

  const std::string& text(const std::string& name) const { return fields_[columns_.at(name)]; }

  double number(const std::string& name) const {
    const std::string& field = text(name);
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE) {
      failAt(name, "expected a number, found '" + field + "'");
    }
    return value;
  }

  double finiteNumber(const std::string& name) const {
    const double value = number(name);
    if (!std::isfinite(value)) failAt(name, "expected a finite number, found '" + text(name) + "'");
    return value;
  }

  long long integer(const std::string& name) const {
    const std::string& field = text(name);
    errno = 0;
    char* end = nullptr;
    const long long value = std::strtoll(field.c_str(), &end, 10);
    if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE) {
      failAt(name, "expected an integer, found '" + field + "'");
    }
    return value;
  }

  int int32(const std::string& name) const {
    const long long value = integer(name);
    if (value < INT32_MIN || value > INT32_MAX) {
      failAt(name, "expected a 32-bit integer, found '" + text(name) + "'");
    }
    return static_cast<int>(value);
  }

  bool flag(const std::string& name) const {
    const long long value = integer(name);
    if (value != 0 && value != 1) failAt(name, "expected 0 or 1, found '" + text(name) + "'");
    return value == 1;
  }

  [[noreturn]] void failAt(const std::string& name, const std::string& detail) const {
    fail(line_number_, static_cast<int>(columns_.at(name)) + 1, name, detail);
  }

  [[noreturn]] void fail(int line, int column, const std::string& name,
                         const std::string& detail) const {
    std::string message = source_ + ":" + std::to_string(line) + ":";
    if (column > 0) message += std::to_string(column) + ": (" + name + ")";
    throw RunDataError(message + " " + detail);
  }

 private:
  static void stripCarriageReturn(std::string* line) {
    if (!line->empty() && line->back() == '\r') line->pop_back();
  }
  static void split(const std::string& line, std::vector<std::string>* fields) {
    fields->clear();
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      if (comma == std::string::npos) {
        fields->push_back(line.substr(start));
        return;
      }
      fields->push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
  }

  std::istream& in_;
  std::string source_;
  int line_number_ = 0;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> columns_;
  std::vector<std::string> fields_;
};

const std::vector<std::string> kStateColumns = {"x_m",    "vx_mps",    "y_m",
                                                "vy_mps", "theta_rad", "omega_radps"};
const std::vector<std::string> kInputColumns = {"u_right_n", "u_left_n"};

PacketEventKind packetKindFromName(const CsvReader& csv) {
  const std::string& name = csv.text("event");
  if (name == "sent") return PacketEventKind::kSent;
  if (name == "relayed") return PacketEventKind::kRelayed;
  if (name == "accepted") return PacketEventKind::kAccepted;
  if (name == "dropped") return PacketEventKind::kDropped;
  csv.failAt("event", "expected sent, relayed, accepted or dropped, found '" + name + "'");
}

std::ifstream openInput(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RunDataError(path + ": cannot be opened for reading (is it a run directory?)");
  return in;
}

}  // namespace

std::int64_t secondsToNanoseconds(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

std::vector<AgentStepReport> readTrajectoriesCsv(std::istream& in, const std::string& source_name) {
  std::vector<std::string> required = {"t_s", "agent"};
  required.insert(required.end(), kStateColumns.begin(), kStateColumns.end());
  required.insert(required.end(), kInputColumns.begin(), kInputColumns.end());
  CsvReader csv(in, source_name, required);
  std::vector<AgentStepReport> reports;
  while (csv.next()) {
    AgentStepReport r;
    r.stamp_ns = secondsToNanoseconds(csv.finiteNumber("t_s"));
    r.agent_id = csv.int32("agent");
    for (int i = 0; i < kStateSize; ++i) r.state(i) = csv.number(kStateColumns[i]);
    for (int i = 0; i < kInputSize; ++i) r.input(i) = csv.number(kInputColumns[i]);
    reports.push_back(r);
  }
  return reports;
}

void readStepsCsv(std::istream& in, const std::string& source_name,
                  std::vector<AgentStepReport>* reports) {
  CsvReader csv(in, source_name,
                {"t_s",
                 "agent",
                 "cost",
                 "potential",
                 "solver_status",
                 "iterations",
                 "solve_ms",
                 "fallback",
                 "fallback_reason",
                 "fallback_plan",
                 "solves",
                 "retries",
                 "collision_terms",
                 "plan_slack",
                 "separation_slack_m",
                 "filter_bound_met",
                 "codec_max_error_m",
                 "codec_rms_m",
                 "codec_fit_ms",
                 "payload_floats",
                 "overhead_floats",
                 "wire_bytes",
                 "step_cpu_ms"});
  std::size_t row = 0;
  while (csv.next()) {
    if (row >= reports->size()) {
      csv.fail(csv.lineNumber(), 0, "",
               "more rows than trajectories.csv (" + std::to_string(reports->size()) +
                   "); expected one steps row per trajectories row");
    }
    AgentStepReport& r = (*reports)[row++];
    if (secondsToNanoseconds(csv.finiteNumber("t_s")) != r.stamp_ns) {
      csv.failAt("t_s", "expected the time of trajectories.csv row " + std::to_string(row) +
                            ", found " + csv.text("t_s"));
    }
    if (csv.int32("agent") != r.agent_id) {
      csv.failAt("agent", "expected agent " + std::to_string(r.agent_id) +
                              " as in trajectories.csv, found " + csv.text("agent"));
    }
    r.cost = csv.number("cost");
    r.potential = csv.number("potential");
    r.solver_status = csv.int32("solver_status");
    r.iterations = csv.int32("iterations");
    r.solve_time_s = csv.number("solve_ms") * 1e-3;
    r.fallback = csv.flag("fallback");
    r.fallback_reason = csv.int32("fallback_reason");
    r.fallback_plan = csv.int32("fallback_plan");
    r.solves = csv.int32("solves");
    r.solver_retries = csv.int32("retries");
    r.collision_terms = csv.int32("collision_terms");
    r.plan_slack = csv.number("plan_slack");
    r.separation_slack_m = csv.number("separation_slack_m");
    r.filter_bound_met = csv.flag("filter_bound_met");
    r.codec_max_error_m = csv.number("codec_max_error_m");
    r.codec_rms_m = csv.number("codec_rms_m");
    r.codec_fit_time_s = csv.number("codec_fit_ms") * 1e-3;
    r.payload_floats = csv.int32("payload_floats");
    r.overhead_floats = csv.int32("overhead_floats");
    r.wire_bytes = csv.int32("wire_bytes");
    r.step_cpu_time_s = csv.number("step_cpu_ms") * 1e-3;
  }
  if (row != reports->size()) {
    csv.fail(csv.lineNumber(), 0, "",
             "has " + std::to_string(row) + " rows but trajectories.csv has " +
                 std::to_string(reports->size()) + "; expected one per agent and step");
  }
}

std::vector<PacketEvent> readPacketsCsv(std::istream& in, const std::string& source_name) {
  CsvReader csv(in, source_name,
                {"t_s", "event", "agent", "origin", "sender", "sequence", "hop", "age_s",
                 "wire_bytes", "reason"});
  std::vector<PacketEvent> events;
  while (csv.next()) {
    PacketEvent e;
    e.time_ns = secondsToNanoseconds(csv.finiteNumber("t_s"));
    e.kind = packetKindFromName(csv);
    e.agent_id = csv.int32("agent");
    e.origin_id = csv.int32("origin");
    e.sender_id = csv.int32("sender");
    const long long sequence = csv.integer("sequence");
    if (sequence < 0) csv.failAt("sequence", "expected a sequence number >= 0");
    e.sequence = static_cast<std::uint64_t>(sequence);
    e.hop_count = csv.int32("hop");
    e.age_s = csv.finiteNumber("age_s");
    e.wire_bytes = csv.int32("wire_bytes");
    e.reason = csv.text("reason");
    events.push_back(std::move(e));
  }
  return events;
}

std::vector<DaemonStepRow> readDaemonCsv(std::istream& in, const std::string& source_name) {
  CsvReader csv(in, source_name,
                {"t_s", "agent", "mode", "step_wall_ms", "overrun", "deadline_missed",
                 "command_delay_ms", "measurement_age_ms", "predicted_ms", "skipped_before"});
  // process_cpu_s came later: a daemon.csv without it still reads, its CPU unknown.
  const bool has_cpu = csv.has("process_cpu_s");
  std::vector<DaemonStepRow> rows;
  while (csv.next()) {
    DaemonStepRow row;
    row.time_ns = secondsToNanoseconds(csv.finiteNumber("t_s"));
    row.agent_id = csv.int32("agent");
    const std::string& mode = csv.text("mode");
    if (mode != "realtime" && mode != "lockstep") {
      csv.failAt("mode", "expected realtime or lockstep, found '" + mode + "'");
    }
    row.real_time = mode == "realtime";
    row.step_wall_s = csv.finiteNumber("step_wall_ms") * 1e-3;
    row.overrun = csv.flag("overrun");
    row.deadline_missed = csv.flag("deadline_missed");
    row.command_delay_s = csv.finiteNumber("command_delay_ms") * 1e-3;
    row.measurement_age_s = csv.finiteNumber("measurement_age_ms") * 1e-3;
    row.predicted_s = csv.finiteNumber("predicted_ms") * 1e-3;
    const long long skipped = csv.integer("skipped_before");
    if (skipped < 0) csv.failAt("skipped_before", "expected a step count >= 0");
    row.skipped_before = static_cast<std::uint64_t>(skipped);
    // Empty: the agent sent no usable CPU time (dnmpc-record writes none that is not finite
    // and >= 0); the row's CPU is then unknown.
    if (has_cpu && !csv.text("process_cpu_s").empty()) {
      row.process_cpu_s = csv.finiteNumber("process_cpu_s");
      if (row.process_cpu_s < 0.0) csv.failAt("process_cpu_s", "expected a CPU time >= 0");
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<SimulatedVehicleRow> readSimulatorCsv(std::istream& in,
                                                  const std::string& source_name) {
  static const char* const kStateColumns[kStateSize] = {"x_m",    "vx_mps",    "y_m",
                                                        "vy_mps", "theta_rad", "omega_radps"};
  CsvReader csv(in, source_name,
                {"t_s", "agent", "x_m", "vx_mps", "y_m", "vy_mps", "theta_rad", "omega_radps",
                 "u_right_n", "u_left_n", "commands", "command_offset_s", "held"});
  std::vector<SimulatedVehicleRow> rows;
  while (csv.next()) {
    SimulatedVehicleRow row;
    row.stamp_ns = secondsToNanoseconds(csv.finiteNumber("t_s"));
    row.agent_id = csv.int32("agent");
    for (int i = 0; i < kStateSize; ++i) row.state(i) = csv.finiteNumber(kStateColumns[i]);
    row.input(kRight) = csv.finiteNumber("u_right_n");
    row.input(kLeft) = csv.finiteNumber("u_left_n");
    row.commands = csv.int32("commands");
    const bool held = csv.flag("held");
    if (held != csv.text("command_offset_s").empty()) {
      csv.failAt("held", "expected 1 exactly when command_offset_s is empty");
    }
    row.command_offset_s = held ? -1.0 : csv.finiteNumber("command_offset_s");
    rows.push_back(row);
  }
  return rows;
}

std::vector<DaemonStepRow> readDaemonFile(const std::string& directory) {
  const std::string path = directory + "/daemon.csv";
  std::ifstream in = openInput(path);
  return readDaemonCsv(in, path);
}

std::vector<SimulatedVehicleRow> readSimulatorFile(const std::string& directory) {
  const std::string path = directory + "/simulator.csv";
  std::ifstream in = openInput(path);
  return readSimulatorCsv(in, path);
}

RunData readRunDirectory(const std::string& directory) {
  RunData run;
  const std::string trajectories_path = directory + "/trajectories.csv";
  const std::string steps_path = directory + "/steps.csv";
  const std::string packets_path = directory + "/packets.csv";
  {
    std::ifstream in = openInput(trajectories_path);
    run.steps = readTrajectoriesCsv(in, trajectories_path);
  }
  {
    std::ifstream in = openInput(steps_path);
    readStepsCsv(in, steps_path, &run.steps);
  }
  {
    std::ifstream in = openInput(packets_path);
    run.packets = readPacketsCsv(in, packets_path);
  }
  return run;
}

}  // namespace dnmpc
