// One agent's logic, independent of transport and clock (Algorithm 1 per agent): validates and
// decodes received packets, relays the leader's plan to agents that hear it only through
// this one, builds the goal and the neighbour terms, runs the local NMPC, encodes the plan.
// The in-process closed loop and the DDS daemon both drive exactly this class, so their
// lockstep runs compute the same numbers.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "agent/plan_signature.h"
#include "common/bus/packets.h"
#include "common/codec/decoded_trajectory.h"
#include "common/codec/trajectory_encoder.h"
#include "common/core/vehicle_model.h"
#include "common/graph/topology.h"
#include "common/graph/waypoint_path.h"
#include "common/nmpc/local_controller.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// Everything one step produced.
struct AgentStepOutput {
  Input input = Input::Zero();  // to apply over [t, t + T)
  AgentStepReport report;
  ControlStep control;
  PlannedTrajectory plan;                  // the own plan as planned (before encoding)
  std::vector<TrajectoryPacket> outgoing;  // relayed copies first, then the own packet
  std::vector<PacketEvent> events;         // sent, relayed, accepted and dropped packets
  VehicleStateSample own_state;            // the state this step started from, for sensing
};

// The per-agent cost weights and terminal ingredients derived from a scenario.
struct AgentDesign {
  StateMatrix state_weight;          // Q
  InputWeight input_weight;          // R
  StateMatrix neighbour_weight_sum;  // sum_j S_ij over the interaction neighbours
  LocalControllerConfig controller;
};
AgentDesign designAgent(const ScenarioSettings& scenario, const AgentSettings& agent);

class AgentCore {
 public:
  // Throws std::invalid_argument if agent_id is not in the scenario.
  AgentCore(const ScenarioSettings& scenario, int agent_id, std::unique_ptr<NlpSolver> solver);

  int id() const { return agent_.id; }
  const AgentSettings& settings() const { return agent_; }
  const VehicleModel& model() const { return model_; }
  const Topology& topology() const { return topology_; }
  // Agents whose plans this one receives, and the relay duty.
  const std::vector<int>& inNeighbours() const { return topology_.inNeighbours(agent_.id); }
  bool relaysLeader() const { return !relay_targets_.empty(); }

  // Packets released by the inbox at now_ns, in release order.
  void receive(const std::vector<TrajectoryPacket>& packets, std::int64_t now_ns,
               AgentStepOutput* out);
  // Sensed states of other agents at the receiver's time now_ns (any agent, any order; the own
  // and unknown ids, non-finite states, stamps more than delay.loss_threshold_s from now_ns and
  // samples older than the kept ones are ignored, counted in sensingDrops()). A
  // step at now_ns uses, per agent, the newest sample stamped strictly before now_ns and
  // within collision.sensing_radius_m, so the order in which samples of the current step
  // arrive never matters (lockstep runs stay deterministic).
  void sense(const std::vector<VehicleStateSample>& samples, std::int64_t now_ns);
  std::uint64_t sensingDrops() const { return sensing_drops_; }
  // collision.sensed_plan_correction: how many neighbour plans were shifted, and by how much
  // in total (metres), since construction.
  std::uint64_t sensedCorrections() const { return sensed_corrections_; }
  double sensedCorrectionSum_m() const { return sensed_correction_sum_m_; }
  // Whether this scenario uses sensed states at all (constraint mode with a sensing radius):
  // transports need not carry them otherwise.
  static bool sensingEnabled(const ScenarioSettings& scenario);
  // collision.mode constraints with collision enabled.
  static bool constraintMode(const ScenarioSettings& scenario);
  // A live mission change (dnmpc-mission, docs/operations.md, "Changing the mission"): from start_s
  // on the leader's reference is `waypoints_m` at the cruise speed, timed from start_s, and every
  // agent in `offsets_m` takes that formation offset (leader's body frame; agents not named
  // keep theirs). Throws std::invalid_argument for a path WaypointPath refuses or an offset
  // that is not finite; nothing changes then.
  void changeMission(const std::vector<Vector2>& waypoints_m,
                     const std::map<int, Vector2>& offsets_m, double start_s);
  // The control step at now_ns from the measured state.
  void step(std::uint64_t step_index, std::int64_t now_ns, const State& state,
            AgentStepOutput* out);
  // Origin authenticity (agent/plan_signature.h): from now on the own plans are signed and a
  // received plan whose signature does not verify for its origin is dropped as
  // "bad_signature" (before it is decoded, used or relayed). Null: neither.
  void setPlanSignatures(std::unique_ptr<PlanSigner> signer,
                         std::unique_ptr<PlanVerifier> verifier);

  // What the last step took each neighbour's plan to be (the inputs its controller had), in
  // the order it used them; out is overwritten.
  void neighbourPlanBeliefs(std::vector<NeighbourPlanBelief>* out) const;

 private:
  struct KnownPlan {
    DecodedTrajectory trajectory;
    std::uint64_t sequence = 0;
  };
  // Empty string when accepted, else the drop reason.
  std::string validate(const TrajectoryPacket& packet, std::int64_t now_ns) const;
  // Why a decoded plan cannot be a vehicle's (empty when it can): a state that is not finite, a
  // position beyond kPlausibleRange_m, a speed above kPlausibleSpeedFactor x max_speed_mps at a
  // sample, or a start farther from where the origin's last accepted plan put it than
  // kPlausibleJump_m plus that speed times the time between the plans (for its first plan:
  // from the origin's initial state in the scenario, at time 0). Checked before a plan is
  // used or relayed, so one forged plan can neither steer the agents nor, with a high sequence
  // number, lock the genuine ones out as stale.
  std::string implausibility(int origin_id, const DecodedTrajectory& plan) const;
  static constexpr double kPlausibleSpeedFactor = 1.5;  // the drop reason spells it out
  static constexpr double kPlausibleRange_m = 1e6;
  static constexpr double kPlausibleJump_m = 10.0;
  void buildGoal(double time_s, const State& state);
  // In-neighbours with a plan, then (constraint mode) agents only sensed near `state`.
  void buildNeighbours(std::int64_t now_ns, const State& state);
  // The newest kept sample of agent id stamped before now_ns, or null.
  const VehicleStateSample* newestSensedBefore(int id, std::int64_t now_ns) const;
  // collision.sensed_plan_correction: shifts the resampled plan (positions) of neighbour id by
  // its sensed position minus where `trajectory` put it at that stamp, when a sample within the
  // sensing radius of own_state is stamped after the plan began.
  void correctBySensing(int id, const DecodedTrajectory& trajectory, std::int64_t now_ns,
                        const State& own_state, StateSamples* plan);

  ScenarioSettings scenario_;
  AgentSettings agent_;
  Topology topology_;
  VehicleModel model_;
  std::optional<int> leader_id_;
  Vector2 leader_offset_m_ = Vector2::Zero();
  std::optional<WaypointPath> mission_path_;  // the leader's reference (also followers' fallback)
  std::optional<WaypointPath> own_path_;      // independent agents
  std::vector<int> relay_targets_;            // out-neighbours that hear the leader through us
  std::map<int, const AgentSettings*> agents_by_id_;
  std::map<int, KnownPlan> known_;  // latest accepted plan per origin
  // The two newest sensed samples per agent (newest first): a step uses the newest one
  // stamped before it.
  std::map<int, std::array<VehicleStateSample, 2>> sensed_;
  std::uint64_t sensing_drops_ = 0;
  std::uint64_t sensed_corrections_ = 0;
  double sensed_correction_sum_m_ = 0.0;
  bool constraint_mode_ = false;  // collision.mode constraints (and enabled), parsed once
  // mission.max_reference_lead_m > 0: the time the own reference has reached (never back).
  double reference_time_s_ = -std::numeric_limits<double>::infinity();
  double mission_start_s_ = 0.0;  // time origin of mission_path_ (changeMission)
  AgentDesign design_;
  LocalController controller_;
  std::unique_ptr<TrajectoryEncoder> encoder_;
  std::unique_ptr<PlanSigner> signer_;
  std::unique_ptr<PlanVerifier> verifier_;
  // Scratch, sized once.
  StateSamples goal_;
  StateSamples leader_samples_;
  std::vector<NeighbourInput> neighbours_;
  std::optional<std::uint64_t> previous_step_;  // the step index of the last step()
};

}  // namespace dnmpc
