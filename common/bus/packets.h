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
};

// Lockstep: the clock releases step `step` at simulated time stamp_ns ...
struct ClockTick {
  std::uint64_t step = 0;
  std::int64_t stamp_ns = 0;
  bool stop = false;                // true: the run is over, agents shut down
};

// ... and waits until every agent reports that it has finished it.
struct StepDone {
  std::int32_t agent_id = 0;
  std::uint64_t step = 0;
};

}  // namespace dnmpc
