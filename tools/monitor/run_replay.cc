#include "tools/monitor/run_replay.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <tuple>
#include <sstream>
#include <stdexcept>

#include "common/analysis/run_data.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "tools/monitor/snapshot_json.h"

namespace dnmpc::monitor {
namespace {

// plans.csv and neighbour_plans.csv by column name, every error with file, line and column.
class Csv {
 public:
  Csv(const std::string& path, const std::vector<std::string>& required) : path_(path), in_(path) {
    if (!in_) throw RunDataError(path + ": cannot be opened");
    std::string header;
    if (!std::getline(in_, header)) throw RunDataError(path + ":1: empty; expected a header");
    split(header, &names_);
    for (std::size_t c = 0; c < names_.size(); ++c) columns_[names_[c]] = c;
    for (const std::string& name : required) {
      if (columns_.count(name) == 0) {
        throw RunDataError(path + ":1: missing column '" + name + "' in '" + header + "'");
      }
    }
  }

  bool next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      split(line, &fields_);
      if (fields_.size() != names_.size()) {
        throw RunDataError(path_ + ":" + std::to_string(line_) + ": expected " +
                           std::to_string(names_.size()) + " fields as in the header, found " +
                           std::to_string(fields_.size()));
      }
      return true;
    }
    return false;
  }

  const std::string& text(const std::string& name) const { return fields_[columns_.at(name)]; }

  // NaN for an empty field when `empty_is_nan`.
  double number(const std::string& name, bool empty_is_nan = false) const {
    const std::string& field = text(name);
    if (field.empty() && empty_is_nan) return std::nan("");
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || errno == ERANGE ||
        !std::isfinite(value)) {
      throw RunDataError(path_ + ":" + std::to_string(line_) + ":" +
                         std::to_string(columns_.at(name) + 1) + " (" + name +
                         "): expected a finite number, found '" + field + "'");
    }
    return value;
  }

  int integer(const std::string& name) const {
    const double value = number(name);
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      throw RunDataError(path_ + ":" + std::to_string(line_) + ":" +
                         std::to_string(columns_.at(name) + 1) + " (" + name +
                         "): expected an integer, found '" + text(name) + "'");
    }
    return static_cast<int>(value);
  }

 private:
  static void split(const std::string& line, std::vector<std::string>* fields) {
    fields->clear();
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields->push_back(field);
    if (!line.empty() && line.back() == ',') fields->emplace_back();
  }

  std::string path_;
  std::ifstream in_;
  std::vector<std::string> names_;
  std::map<std::string, std::size_t> columns_;
  std::vector<std::string> fields_;
  int line_ = 1;
};

std::uint64_t stepOf(std::int64_t stamp_ns, std::int64_t sample_time_ns) {
  return stamp_ns <= 0 ? 0
                       : static_cast<std::uint64_t>((stamp_ns + sample_time_ns / 2) /
                                                    sample_time_ns);
}

}  // namespace

std::vector<AgentStepLog> readRunRecords(const std::string& run_directory,
                                         const FleetLayout& layout) {
  const RunData data = readRunDirectory(run_directory);
  const auto sample_time_ns = static_cast<std::int64_t>(std::llround(layout.sample_time_s * 1e9));
  // (step, agent) -> index of its record, records in trajectories.csv's order.
  std::vector<AgentStepLog> records;
  std::map<std::pair<std::uint64_t, int>, std::size_t> index;
  for (const AgentStepReport& report : data.steps) {
    AgentStepLog log;
    log.agent_id = report.agent_id;
    log.step = stepOf(report.stamp_ns, sample_time_ns);
    log.report = report;
    log.report.stamp_ns = static_cast<std::int64_t>(log.step) * sample_time_ns;
    index[{log.step, log.agent_id}] = records.size();
    records.push_back(std::move(log));
  }
  auto record = [&](std::uint64_t step, int agent) -> AgentStepLog* {
    const auto found = index.find({step, agent});
    return found == index.end() ? nullptr : &records[found->second];
  };
  for (const PacketEvent& event : data.packets) {
    if (event.kind != PacketEventKind::kAccepted) continue;
    if (AgentStepLog* log = record(stepOf(event.time_ns, sample_time_ns), event.agent_id)) {
      log->events.push_back(event);
    }
  }
  {
    Csv plans(run_directory + "/plans.csv", {"stamp_s", "agent", "step", "x_m", "vx_mps", "y_m",
                                             "vy_mps", "theta_rad", "omega_radps"});
    std::map<std::pair<std::uint64_t, int>, std::vector<State>> samples;
    while (plans.next()) {
      const std::int64_t stamp_ns = secondsToNanoseconds(plans.number("stamp_s"));
      State state;
      state << plans.number("x_m"), plans.number("vx_mps"), plans.number("y_m"),
          plans.number("vy_mps"), plans.number("theta_rad"), plans.number("omega_radps");
      samples[{stepOf(stamp_ns, sample_time_ns), plans.integer("agent")}].push_back(state);
    }
    for (const auto& [key, states] : samples) {
      AgentStepLog* log = record(key.first, key.second);
      if (log == nullptr) continue;
      log->has_plan = true;
      log->plan.stamp_ns = log->report.stamp_ns;
      log->plan.sample_time_s = layout.sample_time_s;
      log->plan.states.resize(kStateSize, static_cast<Eigen::Index>(states.size()));
      for (std::size_t k = 0; k < states.size(); ++k) {
        log->plan.states.col(static_cast<Eigen::Index>(k)) = states[k];
      }
    }
  }
  {
    Csv beliefs(run_directory + "/neighbour_plans.csv",
                {"stamp_s", "agent", "neighbour", "plan_stamp_s", "step", "x_m", "y_m"});
    std::map<std::tuple<std::uint64_t, int, int>, NeighbourPlanBelief> grouped;
    std::vector<std::tuple<std::uint64_t, int, int>> order;
    while (beliefs.next()) {
      const std::uint64_t step =
          stepOf(secondsToNanoseconds(beliefs.number("stamp_s")), sample_time_ns);
      const auto key = std::make_tuple(step, beliefs.integer("agent"), beliefs.integer("neighbour"));
      auto [entry, fresh] = grouped.try_emplace(key);
      if (fresh) {
        order.push_back(key);
        entry->second.neighbour_id = std::get<2>(key);
        entry->second.plan_stamp_s = beliefs.number("plan_stamp_s", true);
      }
      entry->second.positions_m.push_back(beliefs.number("x_m"));
      entry->second.positions_m.push_back(beliefs.number("y_m"));
    }
    for (const auto& key : order) {
      AgentStepLog* log = record(std::get<0>(key), std::get<1>(key));
      if (log != nullptr) log->neighbour_plans.push_back(grouped.at(key));
    }
  }
  if (std::filesystem::exists(run_directory + "/daemon.csv")) {
    std::map<int, std::uint64_t> overruns;
    std::map<std::pair<std::uint64_t, int>, std::uint64_t> counts;
    for (const DaemonStepRow& row : readDaemonFile(run_directory)) {
      if (row.overrun) ++overruns[row.agent_id];
      counts[{stepOf(row.time_ns, sample_time_ns), row.agent_id}] = overruns[row.agent_id];
    }
    for (const auto& [key, count] : counts) {
      if (AgentStepLog* log = record(key.first, key.second)) log->overrun_count = count;
    }
  }
  // Step order (stable: trajectories.csv's order within a step, the scenario's).
  std::stable_sort(records.begin(), records.end(),
                   [](const AgentStepLog& a, const AgentStepLog& b) { return a.step < b.step; });
  return records;
}

Replay loadReplay(const std::string& run_directory) {
  const std::string scenario_path = run_directory + "/scenario.yaml";
  if (!std::filesystem::is_directory(run_directory)) {
    throw std::invalid_argument("--replay: '" + run_directory + "' is not a directory");
  }
  if (!std::filesystem::exists(scenario_path)) {
    throw std::invalid_argument("--replay: '" + run_directory +
                                "' has no scenario.yaml; expected a run directory "
                                "(docs/run-directory.md)");
  }
  ScenarioSettings scenario = loadScenarioFile(scenario_path);
  validateScenario(scenario);
  Replay replay;
  replay.layout = fleetLayout(scenario);
  const std::vector<AgentStepLog> records = readRunRecords(run_directory, replay.layout);
  FleetView view(replay.layout);
  std::map<int, double> plan_stamps;
  for (std::size_t i = 0; i < records.size(); ++i) {
    view.add(records[i], 0.0);
    const bool step_complete = i + 1 == records.size() || records[i + 1].step != records[i].step;
    if (step_complete) replay.frames.push_back(frameJson(view.snapshot(0.0), &plan_stamps));
  }
  return replay;
}

std::string framesJson(const std::vector<std::string>& frames) {
  std::string json = "[";
  for (std::size_t i = 0; i < frames.size(); ++i) json += (i ? "," : "") + frames[i];
  return json + "]";
}

}  // namespace dnmpc::monitor
