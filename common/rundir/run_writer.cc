#include "common/rundir/run_writer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace dnmpc {
namespace {

// Fixed formatting so that identical runs give byte-identical files.
void put(std::ofstream& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  out << buffer;
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

const char* toString(PacketEventKind kind) {
  switch (kind) {
    case PacketEventKind::kSent:
      return "sent";
    case PacketEventKind::kRelayed:
      return "relayed";
    case PacketEventKind::kAccepted:
      return "accepted";
    case PacketEventKind::kDropped:
      return "dropped";
  }
  return "unknown";
}

RunWriter::RunWriter(const std::string& directory, int plan_every_steps)
    : directory_(directory), plan_every_steps_(plan_every_steps) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) {
    throw std::runtime_error("cannot create run directory '" + directory_ +
                             "': " + error.message());
  }
  trajectories_ = open("trajectories.csv", kTrajectoriesHeader);
  steps_ = open("steps.csv", kStepsHeader);
  packets_ = open("packets.csv", kPacketsHeader);
  plans_ = open("plans.csv", kPlansHeader);
  neighbour_plans_ = open("neighbour_plans.csv", kNeighbourPlansHeader);
}

std::ofstream RunWriter::open(const std::string& name, const char* header) {
  const std::string path = directory_ + "/" + name;
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << header << '\n';
  return out;
}

std::string missionRow(const MissionMessage& mission) {
  std::ostringstream row;
  char number[32];
  const auto put_number = [&](double value) {
    std::snprintf(number, sizeof number, "%.12g", value);
    row << number;
  };
  put_number(static_cast<double>(mission.effective_ns) * 1e-9);
  row << ',' << mission.mission_id << ',' << mission.leader_id << ',';
  for (std::size_t i = 0; i < mission.waypoints_m.size(); ++i) {
    if (i > 0) row << ';';
    put_number(mission.waypoints_m[i](0));
    row << ' ';
    put_number(mission.waypoints_m[i](1));
  }
  row << ',';
  for (std::size_t i = 0; i < mission.agent_ids.size() && i < mission.formation_offsets_m.size();
       ++i) {
    if (i > 0) row << ';';
    row << mission.agent_ids[i] << ':';
    put_number(mission.formation_offsets_m[i](0));
    row << ' ';
    put_number(mission.formation_offsets_m[i](1));
  }
  return row.str();
}

SimulatorLogWriter::SimulatorLogWriter(const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  const std::string path = directory + "/simulator.csv";
  out_.open(path, std::ios::trunc);
  if (error || !out_) throw std::runtime_error("cannot write '" + path + "'");
  out_ << kSimulatorHeader << '\n';
}

void SimulatorLogWriter::write(const SimulatedVehicleRow& row) {
  put(out_, seconds(row.stamp_ns));
  out_ << ',' << row.agent_id;
  for (int i = 0; i < kStateSize; ++i) {
    out_ << ',';
    put(out_, row.state(i));
  }
  for (int i = 0; i < kInputSize; ++i) {
    out_ << ',';
    put(out_, row.input(i));
  }
  out_ << ',' << row.commands << ',';
  if (row.command_offset_s >= 0.0) put(out_, row.command_offset_s);
  out_ << ',' << (row.command_offset_s < 0.0 ? 1 : 0) << '\n';
}

void RunWriter::writeScenarioYaml(const std::string& yaml) {
  const std::string path = directory_ + "/scenario.yaml";
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << yaml;
}

void RunWriter::writeStep(const AgentStepReport& r) {
  put(trajectories_, seconds(r.stamp_ns));
  trajectories_ << ',' << r.agent_id;
  for (int i = 0; i < kStateSize; ++i) {
    trajectories_ << ',';
    put(trajectories_, r.state(i));
  }
  for (int i = 0; i < kInputSize; ++i) {
    trajectories_ << ',';
    put(trajectories_, r.input(i));
  }
  trajectories_ << '\n';

  put(steps_, seconds(r.stamp_ns));
  steps_ << ',' << r.agent_id << ',';
  put(steps_, r.cost);
  steps_ << ',';
  put(steps_, r.potential);
  steps_ << ',' << r.solver_status << ',' << r.iterations << ',';
  put(steps_, r.solve_time_s * 1e3);
  steps_ << ',' << (r.fallback ? 1 : 0) << ',' << r.fallback_reason << ',' << r.fallback_plan
         << ',' << r.solves << ','
         << r.solver_retries << ',' << r.collision_terms << ',';
  put(steps_, r.plan_slack);
  steps_ << ',';
  put(steps_, r.separation_slack_m);
  steps_ << ',' << (r.filter_bound_met ? 1 : 0) << ',';
  put(steps_, r.codec_max_error_m);
  steps_ << ',';
  put(steps_, r.codec_rms_m);
  steps_ << ',';
  put(steps_, r.codec_fit_time_s * 1e3);
  steps_ << ',' << r.payload_floats << ',' << r.overhead_floats << ',' << r.wire_bytes << ',';
  put(steps_, r.step_cpu_time_s * 1e3);
  steps_ << '\n';
}

void RunWriter::writePacketEvent(const PacketEvent& e) {
  put(packets_, seconds(e.time_ns));
  packets_ << ',' << toString(e.kind) << ',' << e.agent_id << ',' << e.origin_id << ','
           << e.sender_id << ',' << e.sequence << ',' << e.hop_count << ',';
  put(packets_, e.age_s);
  // Reasons never contain commas in the log: decoder messages are sanitised.
  std::string reason = e.reason;
  for (char& ch : reason) {
    if (ch == ',' || ch == '\n') ch = ';';
  }
  packets_ << ',' << e.wire_bytes << ',' << reason << '\n';
}

bool RunWriter::logsPlanAt(std::uint64_t step_index) const {
  return plansLoggedAt(plan_every_steps_, step_index);
}

void RunWriter::writeNeighbourPlans(int agent_id, std::uint64_t step_index, std::int64_t stamp_ns,
                                    const std::vector<NeighbourPlanBelief>& beliefs) {
  if (!logsPlanAt(step_index)) return;
  for (const NeighbourPlanBelief& belief : beliefs) {
    for (std::size_t k = 0; 2 * k + 1 < belief.positions_m.size(); ++k) {
      put(neighbour_plans_, seconds(stamp_ns));
      neighbour_plans_ << ',' << agent_id << ',' << belief.neighbour_id << ',';
      if (std::isfinite(belief.plan_stamp_s)) put(neighbour_plans_, belief.plan_stamp_s);
      neighbour_plans_ << ',' << k << ',';
      put(neighbour_plans_, belief.positions_m[2 * k]);
      neighbour_plans_ << ',';
      put(neighbour_plans_, belief.positions_m[2 * k + 1]);
      neighbour_plans_ << '\n';
    }
  }
}

void RunWriter::writePlan(int agent_id, std::uint64_t step_index, const PlannedTrajectory& plan) {
  if (!logsPlanAt(step_index)) return;
  for (Eigen::Index k = 0; k < plan.states.cols(); ++k) {
    put(plans_, seconds(plan.stamp_ns));
    plans_ << ',' << agent_id << ',' << k;
    for (int i = 0; i < kStateSize; ++i) {
      plans_ << ',';
      put(plans_, plan.states(i, k));
    }
    plans_ << '\n';
  }
}

void RunWriter::flush() {
  trajectories_.flush();
  steps_.flush();
  packets_.flush();
  plans_.flush();
  neighbour_plans_.flush();
}

}  // namespace dnmpc
