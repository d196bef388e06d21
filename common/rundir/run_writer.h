// Writes a run directory (docs/run-directory.md): the same files whether the run was the
// in-process closed loop or separate DDS daemons recorded by dnmpc-record.
//   scenario.yaml      the scenario as run (written by the caller, see scenarioToYaml)
//   trajectories.csv   t_s, agent, true state, applied input: deterministic, no timings
//   steps.csv          per agent and step: J, Phi, solver status, iterations, times, codec
//   packets.csv        sent, relayed, accepted and dropped packets with age and bytes
//   plans.csv          every n-th planned trajectory (for dnmpc-bench codec --plans)
//   neighbour_plans.csv  at the same steps, what each agent took its neighbours' plans to be
//   simulator.csv      dnmpc-sim: per vehicle and step the true state and the command held
//   missions.csv       multi-process runs with a leader: the mission in force and every change
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "common/bus/packets.h"
#include "common/codec/encoded_trajectory.h"

namespace dnmpc {

// Column names, shared with the readers.
inline constexpr const char* kTrajectoriesHeader =
    "t_s,agent,x_m,vx_mps,y_m,vy_mps,theta_rad,omega_radps,u_right_n,u_left_n";
inline constexpr const char* kStepsHeader =
    "t_s,agent,cost,potential,solver_status,iterations,solve_ms,fallback,fallback_reason,"
    "fallback_plan,solves,"
    "retries,"
    "collision_terms,plan_slack,separation_slack_m,filter_bound_met,codec_max_error_m,"
    "codec_rms_m,codec_fit_ms,payload_floats,overhead_floats,wire_bytes,step_cpu_ms";
inline constexpr const char* kPacketsHeader =
    "t_s,event,agent,origin,sender,sequence,hop,age_s,wire_bytes,reason";
inline constexpr const char* kPlansHeader =
    "stamp_s,agent,step,x_m,vx_mps,y_m,vy_mps,theta_rad,omega_radps";
// neighbour_plans.csv: per agent, logged step (stamp_s, as in plans.csv), neighbour and horizon
// sample k the position it believed (NeighbourPlanBelief); plan_stamp_s empty for a sensed one.
inline constexpr const char* kNeighbourPlansHeader =
    "stamp_s,agent,neighbour,plan_stamp_s,step,x_m,y_m";

// dnmpc-sim's log: per vehicle and step k the true state at k T, the command in force at the
// end of [k T, (k + 1) T), how many commands were taken in the step, the offset into the step
// at which the first one meant for step k took effect (empty when none came: held = 1, the
// previous command stayed applied all step).
inline constexpr const char* kSimulatorHeader =
    "t_s,agent,x_m,vx_mps,y_m,vy_mps,theta_rad,omega_radps,u_right_n,u_left_n,commands,"
    "command_offset_s,held";

// missions.csv: one row per mission the leader took up (mission_id 0: the scenario's), from
// its effective time; waypoints "x y;x y;...", offsets "id:x y;..." in agent_ids order.
inline constexpr const char* kMissionsHeader =
    "effective_s,mission_id,leader,waypoints_m,formation_offsets_m";
std::string missionRow(const MissionMessage& mission);

const char* toString(PacketEventKind kind);

struct SimulatedVehicleRow {
  std::int64_t stamp_ns = 0;
  std::int32_t agent_id = 0;
  State state = State::Zero();     // true state at stamp_ns
  Input input = Input::Zero();     // in force at the end of the step
  int commands = 0;                // commands taken in the step
  double command_offset_s = -1.0;  // < 0: no command meant for this step arrived in it
};

// simulator.csv of a run directory (created with its parents). Throws std::runtime_error
// naming the path when it cannot.
class SimulatorLogWriter {
 public:
  explicit SimulatorLogWriter(const std::string& directory);
  void write(const SimulatedVehicleRow& row);
  void flush() { out_.flush(); }

 private:
  std::ofstream out_;
};

// Whether plans (plans.csv, neighbour_plans.csv) are logged at step_index: every
// plan_every_steps-th step from 0; never when plan_every_steps <= 0. The daemon decides with it
// what its step log carries, the writer what it writes.
inline bool plansLoggedAt(int plan_every_steps, std::uint64_t step_index) {
  return plan_every_steps > 0 && step_index % static_cast<std::uint64_t>(plan_every_steps) == 0;
}

class RunWriter {
 public:
  // Creates the directory (and parents) and the CSV files with their headers. Throws
  // std::runtime_error naming the path when it cannot.
  explicit RunWriter(const std::string& directory, int plan_every_steps = 10);
  const std::string& directory() const { return directory_; }

  void writeScenarioYaml(const std::string& yaml);
  void writeStep(const AgentStepReport& report);  // trajectories.csv and steps.csv
  void writePacketEvent(const PacketEvent& event);
  // Writes the plan if step_index is a multiple of plan_every_steps.
  void writePlan(int agent_id, std::uint64_t step_index, const PlannedTrajectory& plan);
  // Whether step_index is one at which plans are written (plansLoggedAt).
  bool logsPlanAt(std::uint64_t step_index) const;
  // neighbour_plans.csv rows of the agent's step at stamp_ns, when logsPlanAt(step_index).
  void writeNeighbourPlans(int agent_id, std::uint64_t step_index, std::int64_t stamp_ns,
                           const std::vector<NeighbourPlanBelief>& beliefs);
  void flush();

 private:
  std::ofstream open(const std::string& name, const char* header);
  std::string directory_;
  int plan_every_steps_;
  std::ofstream trajectories_;
  std::ofstream steps_;
  std::ofstream packets_;
  std::ofstream plans_;
  std::ofstream neighbour_plans_;
};

}  // namespace dnmpc
