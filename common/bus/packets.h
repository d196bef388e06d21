// Messages exchanged between agents and with the recorder, as core value types. The DDS
// adapter converts them with one toIdl/fromIdl pair per topic; nothing else sees IDL.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/codec/encoded_trajectory.h"
#include "common/core/types.h"

namespace dnmpc {

// One agent's compressed plan, possibly relayed.
struct TrajectoryPacket {
  std::int32_t origin_id = 0;     // agent whose plan this is (the DDS key)
  std::int32_t sender_id = 0;     // agent that sent this copy: the origin or a relay
  std::int32_t hop_count = 0;     // 0 when sent by the origin, +1 per relay
  std::uint64_t sequence = 0;     // per origin, strictly increasing
  std::int64_t sent_ns = 0;       // simulated time at which this copy was sent (relays: later
                                  // than trajectory.stamp_ns); the next hop's delay starts here
  EncodedTrajectory trajectory;   // stamp, sample time, horizon, codec data, error bound
  // The origin's signature of the plan (agent/plan_signature.h); empty when unsigned (no
  // keystore). Relays forward it as it is.
  std::vector<std::uint8_t> signature;
};

// One agent's measured vehicle state at a simulated time: what nearby agents sense for
// collision avoidance (whether or not a communication link exists), published once per step.
struct VehicleStateSample {
  std::int32_t agent_id = 0;
  std::int64_t stamp_ns = 0;        // simulated time of the measurement
  State state = State::Zero();      // (x, vx, y, vy, theta, omega)
};

// The vehicle interface (idl/dnmpc.idl: VehicleMeasurement, VehicleCommand): what the vehicle
// measured at a step's start, and the command the agent answers with.
struct VehicleMeasurement {
  std::int32_t agent_id = 0;
  std::int64_t stamp_ns = 0;     // run clock time of the measurement (step k at k T)
  State state = State::Zero();
};

struct VehicleCommand {
  std::int32_t agent_id = 0;
  std::int64_t stamp_ns = 0;              // the step k T the command is for
  std::int64_t measurement_stamp_ns = 0;  // the measurement it was computed from
  std::int64_t apply_at_ns = 0;           // when the agent expects the vehicle to apply it
  Input input = Input::Zero();            // thrusts, held until the next command
  std::uint64_t plan_sequence = 0;        // the agent's plan it came from
};

// What an agent took one neighbour's plan to be at a step (neighbour_plans.csv): the decoded
// plan resampled to the agent's own horizon grid (column k at the step time + k T), or in the
// constraint mode a sensed vehicle's constant-velocity prediction (no plan stamp).
struct NeighbourPlanBelief {
  std::int32_t neighbour_id = 0;
  double plan_stamp_s = 0.0;        // column 0 time of the plan it came from; NaN: sensed
  std::vector<double> positions_m;  // x0, y0, x1, y1, ... (N_p + 1 points)
};

// What an agent reports after each step (recorder, lockstep clock, report).
struct AgentStepReport {
  std::int32_t agent_id = 0;
  std::int64_t stamp_ns = 0;        // simulated time at which `state` was measured
  State state = State::Zero();      // true state at stamp
  Input input = Input::Zero();      // input applied over [stamp, stamp + T)
  double cost = 0.0;                // J of the accepted plan (without the (1 + Phi) factor)
  double potential = 0.0;           // Phi of the accepted plan
  std::int32_t solver_status = 0;   // SolveStatus (nmpc)
  std::int32_t iterations = 0;      // solver iterations
  double solve_time_s = 0.0;        // wall time of the solve (not deterministic)
  bool fallback = false;            // true when the applied input did not come from a solve
  std::int32_t fallback_reason = 0; // FallbackReason (nmpc): why the solver's plan was not used
  std::int32_t fallback_plan = 0;   // FallbackPlan (nmpc): what was applied instead
  std::int32_t solves = 0;          // 2 when a re-solve switched the potential on
  std::int32_t solver_retries = 0;  // solves repeated with MUMPS after a failure (retrying_solver.h)
  std::int32_t collision_terms = 0; // neighbours on collision course in the accepted plan
  double plan_slack = 0.0;          // sigma: > 0 when the plan leaves the terminal set
  double separation_slack_m = 0.0;  // constraint mode: largest separation slack of the plan [m]
  bool filter_bound_met = false;    // Theorem T:Collav's weight-ratio condition held
  double codec_max_error_m = 0.0;   // max position error of the own encoded plan
  double codec_rms_m = 0.0;         // RMS position error of the own encoded plan
  double codec_fit_time_s = 0.0;    // wall time of the encode (not deterministic)
  std::int32_t payload_floats = 0;  // floats in the own packet's payload
  std::int32_t overhead_floats = 0; // normalisation floats in the own packet
  std::int32_t wire_bytes = 0;      // estimated bytes of the own packet
  double step_cpu_time_s = 0.0;     // CPU time of the whole step (solve, fit, decode)
};

// What happened to one packet at one agent (the run's packet log).
enum class PacketEventKind : std::int32_t { kSent = 0, kRelayed = 1, kAccepted = 2, kDropped = 3 };

struct PacketEvent {
  PacketEventKind kind = PacketEventKind::kSent;
  std::int64_t time_ns = 0;         // simulated time of the event
  std::int32_t agent_id = 0;        // where it happened (sender for kSent/kRelayed)
  std::int32_t origin_id = 0;
  std::int32_t sender_id = 0;
  std::uint64_t sequence = 0;
  std::int32_t hop_count = 0;
  double age_s = 0.0;               // time_ns - plan stamp: the delay the receiver estimates
  std::int32_t wire_bytes = 0;
  std::string reason;               // for kDropped: late | stale | duplicate | own_plan |
                                    // malformed: ... | unknown_origin | not_in_neighbour | bad_hop
};

}  // namespace dnmpc

namespace dnmpc {

// The leader's mission, published once (reliable, transient-local) so late joiners get it:
// the paper's leader communicates the formation geometry and the waypoints.
struct MissionMessage {
  std::int32_t leader_id = 0;
  double cruise_speed_mps = 0.0;
  std::vector<Vector2> waypoints_m;
  std::vector<std::int32_t> agent_ids;         // agents of the formation
  std::vector<Vector2> formation_offsets_m;    // same order as agent_ids, leader's body frame
  std::uint64_t mission_id = 0;   // 0: the scenario's; a live change (dnmpc-mission) counts up
  std::int64_t effective_ns = 0;  // run clock: when the leader took it up (its path's time 0)
};

// An operator's request for a new mission (dnmpc-mission), for the leader to take up.
struct MissionRequest {
  MissionMessage mission;
};

// Lockstep: what one agent wrote in a step (its StepDone), as the next tick repeats it.
struct StepWrites {
  std::int32_t agent_id = 0;
  std::uint32_t packets = 0;  // trajectory packets written (own plan and relayed copies)
  std::uint32_t states = 0;   // vehicle states written (0 or 1)
  bool operator==(const StepWrites& other) const {
    return agent_id == other.agent_id && packets == other.packets && states == other.states;
  }
};

// Lockstep: an agent whose process restarted resumes the run at a tick from this state.
struct Rejoin {
  std::int32_t agent_id = 0;
  State state = State::Zero();  // at the tick's stamp_ns
};

// Lockstep: the clock releases step `step` at simulated time stamp_ns ...
struct ClockTick {
  std::uint64_t step = 0;
  std::int64_t stamp_ns = 0;
  bool stop = false;                // true: the run is over, agents shut down
  // The agents that finished step - 1 and what they wrote in it: what a receiver waits for
  // before taking the step in (agent/daemon_protocol.h).
  std::vector<StepWrites> previous_step;
  std::vector<Rejoin> rejoining;  // agents that restarted and resume at this step
};

// ... and waits until every agent reports that it has finished it.
struct StepDone {
  std::int32_t agent_id = 0;
  std::uint64_t step = 0;
  std::uint32_t packets = 0;  // trajectory packets written in the step
  std::uint32_t states = 0;   // vehicle states written in the step
};

}  // namespace dnmpc
