#include "agent/agent_core.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/codec/codec_layout.h"
#include "common/codec/codec_size.h"
#include "common/core/time_arithmetic.h"
#include "common/graph/formation.h"
#include "common/core/cpu_time.h"
#include "common/potential/collision_potential.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/setting_names.h"
#include "common/terminal/agent_terminal.h"

namespace dnmpc {
namespace {

const AgentSettings& findAgent(const ScenarioSettings& scenario, int agent_id) {
  for (const AgentSettings& a : scenario.agents) {
    if (a.id == agent_id) return a;
  }
  throw std::invalid_argument("agent id " + std::to_string(agent_id) + " is not in scenario '" +
                              scenario.name + "'");
}

Topology topologyOf(const ScenarioSettings& scenario) {
  std::vector<int> ids;
  std::vector<std::vector<int>> in_neighbours;
  for (const AgentSettings& a : scenario.agents) {
    ids.push_back(a.id);
    in_neighbours.push_back(a.in_neighbours);
  }
  return Topology(ids, in_neighbours);
}

const AgentSettings* leaderOf(const ScenarioSettings& scenario) {
  for (const AgentSettings& a : scenario.agents) {
    if (a.role == AgentRole::kLeader) return &a;
  }
  return nullptr;
}

}  // namespace

AgentDesign designAgent(const ScenarioSettings& scenario, const AgentSettings& agent) {
  AgentDesign design;
  design.state_weight = scenario.weights.state_weight_diag.asDiagonal();
  design.input_weight = scenario.weights.input_weight_diag.asDiagonal();
  design.neighbour_weight_sum = neighbourWeightSum(scenario, agent);
  const TerminalIngredients terminal = designAgentTerminal(scenario, agent);

  LocalControllerConfig& c = design.controller;
  c.problem.prediction_steps = scenario.horizon.prediction_steps;
  c.problem.control_steps = scenario.horizon.control_steps;
  c.problem.state_weight = design.state_weight;
  c.problem.input_weight = design.input_weight;
  c.problem.reference_frame_cost = scenario.weights.cost_frame == CostFrame::kReference;
  c.problem.terminal_gain = terminal.gain;
  c.problem.terminal_weight = terminal.terminal_weight;
  c.problem.terminal_level = terminal.level;
  c.problem.max_thrust_n = scenario.constraints.max_thrust_n;
  c.problem.max_yaw_rate_radps = scenario.constraints.max_yaw_rate_radps;
  c.problem.potential_cost_floor = scenario.collision.potential_cost_floor;
  c.collision = scenario.collision;
  c.disturbance_gain = scenario.estimation.disturbance_gain;
  c.filter_bound =
      spatialFilterBoundTerms(scenario.horizon.prediction_steps, scenario.collision.safety_radius_m,
                              scenario.constraints.max_speed_mps, design.state_weight,
                              design.neighbour_weight_sum, terminal.terminal_weight);
  // |z_o|: the initial error against the agent's reference at t = 0.
  State goal = State::Zero();
  const AgentSettings* leader = leaderOf(scenario);
  if (agent.role == AgentRole::kIndependent) {
    goal = WaypointPath(agent.waypoints_m, scenario.mission.cruise_speed_mps).referenceAt(0.0);
  } else if (leader != nullptr) {
    const State leader_goal =
        WaypointPath(scenario.mission.waypoints_m, scenario.mission.cruise_speed_mps)
            .referenceAt(0.0);
    goal = formationGoalState(leader_goal, agent.formation_offset_m - leader->formation_offset_m);
  }
  State error = agent.initial_state - goal;
  error(kTheta) = std::remainder(error(kTheta), 2.0 * 3.14159265358979323846);
  c.lipschitz_region_norm = std::max(1.0, error.norm());
  return design;
}

AgentCore::AgentCore(const ScenarioSettings& scenario, int agent_id,
                     std::unique_ptr<NlpSolver> solver)
    : scenario_(scenario),
      agent_(findAgent(scenario, agent_id)),
      topology_(topologyOf(scenario)),
      model_(agent_.vehicle, scenario.horizon.sample_time_s),
      design_(designAgent(scenario, agent_)),
      controller_(model_, design_.controller, std::move(solver)),
      encoder_(makeEncoder(scenario.codec)) {
  for (const AgentSettings& a : scenario_.agents) agents_by_id_[a.id] = &a;
  if (const AgentSettings* leader = leaderOf(scenario_)) {
    leader_id_ = leader->id;
    leader_offset_m_ = leader->formation_offset_m;
    mission_path_.emplace(scenario_.mission.waypoints_m, scenario_.mission.cruise_speed_mps);
    for (int out : topology_.outNeighbours(agent_.id)) {
      if (topology_.relayFor(out, *leader_id_) == agent_.id) relay_targets_.push_back(out);
    }
  }
  if (agent_.role == AgentRole::kIndependent) {
    own_path_.emplace(agent_.waypoints_m, scenario_.mission.cruise_speed_mps);
  }
  const int n = scenario_.horizon.prediction_steps;
  if (const int floats = payloadFloats(scenario_.codec, n); floats > kMaxPayloadFloats) {
    throw std::invalid_argument("codec.kind " + settingName(scenario_.codec.kind) +
                                " with horizon.prediction_steps = " + std::to_string(n) +
                                ", codec.chebyshev_coefficients = " +
                                std::to_string(scenario_.codec.chebyshev_coefficients) + " needs " +
                                std::to_string(floats) +
                                " payload floats; a packet carries at most " +
                                std::to_string(kMaxPayloadFloats) + " (idl/dnmpc.idl)");
  }
  constraint_mode_ = constraintMode(scenario_);
  goal_.resize(kStateSize, n + 1);
  leader_samples_.resize(kStateSize, n + 1);
}

bool AgentCore::constraintMode(const ScenarioSettings& scenario) {
  return scenario.collision.enabled && scenario.collision.mode == CollisionMode::kConstraints;
}

bool AgentCore::sensingEnabled(const ScenarioSettings& scenario) {
  return constraintMode(scenario) && scenario.collision.sensing_radius_m > 0.0;
}

void AgentCore::sense(const std::vector<VehicleStateSample>& samples, std::int64_t now_ns) {
  const double window_s = scenario_.delay.loss_threshold_s;
  for (const VehicleStateSample& sample : samples) {
    if (sample.agent_id == agent_.id) continue;  // the own state, echoed by a transport
    // A stamp far from the receiver's clock cannot be genuine; two from the future would
    // otherwise hold both kept slots and hide the agent's real states for ever.
    if (agents_by_id_.count(sample.agent_id) == 0 || !sample.state.allFinite() ||
        std::abs(elapsed_s(sample.stamp_ns, now_ns)) > window_s) {
      ++sensing_drops_;
      continue;
    }
    auto found = sensed_.find(sample.agent_id);
    if (found == sensed_.end()) {
      VehicleStateSample none;
      none.stamp_ns = std::numeric_limits<std::int64_t>::min();
      none.agent_id = sample.agent_id;
      found = sensed_.emplace(sample.agent_id, std::array<VehicleStateSample, 2>{none, none}).first;
    }
    std::array<VehicleStateSample, 2>& kept = found->second;
    if (sample.stamp_ns == kept[0].stamp_ns || sample.stamp_ns == kept[1].stamp_ns) continue;
    if (sample.stamp_ns > kept[0].stamp_ns) {
      kept[1] = kept[0];
      kept[0] = sample;
    } else if (sample.stamp_ns > kept[1].stamp_ns) {
      kept[1] = sample;
    } else {
      ++sensing_drops_;  // older than both kept samples
    }
  }
}

std::string AgentCore::validate(const TrajectoryPacket& packet, std::int64_t now_ns) const {
  if (agents_by_id_.count(packet.origin_id) == 0) return "unknown_origin";
  // A relay forwards the leader's plan to all its out-neighbours, the leader among them.
  if (packet.origin_id == agent_.id) return "own_plan";
  const std::vector<int>& in = topology_.inNeighbours(agent_.id);
  if (std::find(in.begin(), in.end(), packet.sender_id) == in.end()) return "not_in_neighbour";
  if (packet.hop_count < 0 || packet.hop_count >= topology_.size()) return "bad_hop";
  const bool direct = packet.hop_count == 0 && packet.sender_id == packet.origin_id;
  const bool relayed_leader = packet.hop_count > 0 && leader_id_ && packet.origin_id == *leader_id_;
  if (!direct && !relayed_leader) return "bad_hop";
  if (packet.trajectory.stamp_ns > now_ns || packet.sent_ns > now_ns ||
      packet.sent_ns < packet.trajectory.stamp_ns) {
    return "malformed: stamp or send time in the future";
  }
  // The inbox releases nothing older than the loss threshold; twice that cannot be genuine.
  if (elapsed_s(now_ns, packet.trajectory.stamp_ns) > 2.0 * scenario_.delay.loss_threshold_s) {
    return "bad_stamp";
  }
  const auto known = known_.find(packet.origin_id);
  if (known != known_.end()) {
    if (packet.sequence == known->second.sequence) return "duplicate";
    if (packet.sequence < known->second.sequence) return "stale";
  }
  // Last: the one check that costs (an ECDSA verification).
  if (verifier_ && !verifier_->verify(packet)) return "bad_signature";
  return "";
}

void AgentCore::setPlanSignatures(std::unique_ptr<PlanSigner> signer,
                                  std::unique_ptr<PlanVerifier> verifier) {
  signer_ = std::move(signer);
  verifier_ = std::move(verifier);
}

std::string AgentCore::implausibility(int origin_id, const DecodedTrajectory& plan) const {
  const double max_speed_mps = kPlausibleSpeedFactor * scenario_.constraints.max_speed_mps;
  for (int k = 0; k <= plan.horizonSteps(); ++k) {
    const State x = plan.sample(plan.startTime_s() + k * plan.sampleTime_s());
    if (!x.allFinite()) return "a state that is not finite";
    if (std::hypot(x(kX), x(kY)) > kPlausibleRange_m) return "a position farther than 1e6 m";
    if (std::hypot(x(kVx), x(kVy)) > max_speed_mps) {
      return "a speed above 1.5 x constraints.max_speed_mps";
    }
  }
  // The new plan starts where the vehicle is; the last accepted one predicted that place. The
  // first plan of an origin is held against the scenario's initial state at time 0, so that a
  // forgery heard first cannot lock the genuine plans out as implausible.
  const double t = plan.startTime_s();
  const State now = plan.sample(t);
  const auto known = known_.find(origin_id);
  State before;
  double since_s = 0.0;
  if (known != known_.end()) {
    before = known->second.trajectory.sample(t);
    since_s = std::abs(t - known->second.trajectory.startTime_s());
  } else {
    const auto origin = std::find_if(scenario_.agents.begin(), scenario_.agents.end(),
                                     [&](const AgentSettings& a) { return a.id == origin_id; });
    if (origin == scenario_.agents.end()) return "";  // unknown origins are dropped before
    before = origin->initial_state;
    since_s = std::abs(t);
  }
  const double jump_m = std::hypot(now(kX) - before(kX), now(kY) - before(kY));
  const double allowed_m = kPlausibleJump_m + max_speed_mps * since_s;
  if (jump_m > allowed_m) {
    return "starts " + std::to_string(jump_m) + " m from where " +
           (known != known_.end() ? "the last accepted plan put it"
                                  : "its initial state and the time since allow");
  }
  return "";
}

void AgentCore::receive(const std::vector<TrajectoryPacket>& packets, std::int64_t now_ns,
                        AgentStepOutput* out) {
  for (const TrajectoryPacket& packet : packets) {
    PacketEvent event;
    event.time_ns = now_ns;
    event.agent_id = agent_.id;
    event.origin_id = packet.origin_id;
    event.sender_id = packet.sender_id;
    event.sequence = packet.sequence;
    event.hop_count = packet.hop_count;
    event.age_s = elapsed_s(now_ns, packet.trajectory.stamp_ns);
    event.wire_bytes = wireBytes(packet.trajectory);
    event.reason = validate(packet, now_ns);
    if (event.reason.empty()) {
      DecodeResult decoded = decodeTrajectory(packet.trajectory);
      if (!decoded.trajectory) {
        event.reason = "malformed: " + decoded.error;
      } else if (std::string why = implausibility(packet.origin_id, *decoded.trajectory);
                 !why.empty()) {
        event.reason = "implausible: " + why;
      } else {
        known_.insert_or_assign(packet.origin_id,
                                KnownPlan{std::move(*decoded.trajectory), packet.sequence});
      }
    }
    event.kind = event.reason.empty() ? PacketEventKind::kAccepted : PacketEventKind::kDropped;
    const bool accepted = event.kind == PacketEventKind::kAccepted;
    out->events.push_back(std::move(event));
    if (accepted && leader_id_ && packet.origin_id == *leader_id_ && !relay_targets_.empty()) {
      TrajectoryPacket relay = packet;
      relay.sender_id = agent_.id;
      relay.hop_count = packet.hop_count + 1;
      relay.sent_ns = now_ns;
      PacketEvent relayed = out->events.back();
      relayed.kind = PacketEventKind::kRelayed;
      relayed.sender_id = agent_.id;
      relayed.hop_count = relay.hop_count;
      out->events.push_back(std::move(relayed));
      out->outgoing.push_back(std::move(relay));
    }
  }
}

void AgentCore::buildGoal(double time_s, const State& state) {
  const double t_s = scenario_.horizon.sample_time_s;
  const int n = scenario_.horizon.prediction_steps;
  if (agent_.role == AgentRole::kIndependent || agent_.role == AgentRole::kLeader) {
    const WaypointPath& path = agent_.role == AgentRole::kLeader ? *mission_path_ : *own_path_;
    const double path_start_s = agent_.role == AgentRole::kLeader ? mission_start_s_ : 0.0;
    double reference_time_s = time_s - path_start_s;
    const double lead_m = scenario_.mission.max_reference_lead_m;
    if (lead_m > 0.0) {
      // Held at most lead_m ahead of the vehicle's progress along its path, never back.
      const double progress_s = path.progressTime(Vector2(state(kX), state(kY)));
      reference_time_s = std::min(time_s - path_start_s, progress_s + lead_m / path.cruiseSpeed());
      reference_time_s = std::max(reference_time_s, reference_time_s_);
      reference_time_s_ = reference_time_s;
    }
    path.fillReference(reference_time_s, t_s, goal_);
    return;
  }
  // Follower: the leader's decoded plan (directly or relayed), else its mission reference
  // until the first packet arrives; then the formation offset in the leader's body frame.
  const auto leader_plan = known_.find(*leader_id_);
  if (leader_plan != known_.end()) {
    resample(leader_plan->second.trajectory, time_s, t_s, n, &leader_samples_);
  } else {
    mission_path_->fillReference(time_s - mission_start_s_, t_s, leader_samples_);
  }
  formationGoalSamples(leader_samples_, agent_.formation_offset_m - leader_offset_m_, goal_);
}

void AgentCore::changeMission(const std::vector<Vector2>& waypoints_m,
                              const std::map<int, Vector2>& offsets_m, double start_s) {
  if (!leader_id_) throw std::invalid_argument("a mission change needs a leader");
  for (const auto& [id, offset] : offsets_m) {
    if (!offset.allFinite()) {
      throw std::invalid_argument("formation offset of agent " + std::to_string(id) +
                                  " is not finite");
    }
  }
  WaypointPath path(waypoints_m, scenario_.mission.cruise_speed_mps);  // may throw
  mission_path_.emplace(std::move(path));
  mission_start_s_ = start_s;
  reference_time_s_ = -std::numeric_limits<double>::infinity();
  for (AgentSettings& a : scenario_.agents) {
    const auto offset = offsets_m.find(a.id);
    if (offset != offsets_m.end()) a.formation_offset_m = offset->second;
  }
  const auto own = offsets_m.find(agent_.id);
  if (own != offsets_m.end()) agent_.formation_offset_m = own->second;
  const auto leader = offsets_m.find(*leader_id_);
  if (leader != offsets_m.end()) leader_offset_m_ = leader->second;
}

const VehicleStateSample* AgentCore::newestSensedBefore(int id, std::int64_t now_ns) const {
  const auto found = sensed_.find(id);
  if (found == sensed_.end()) return nullptr;
  for (const VehicleStateSample& candidate : found->second) {  // newest first
    if (candidate.stamp_ns < now_ns &&
        candidate.stamp_ns != std::numeric_limits<std::int64_t>::min()) {
      return &candidate;
    }
  }
  return nullptr;
}

void AgentCore::correctBySensing(int id, const DecodedTrajectory& trajectory, std::int64_t now_ns,
                                 const State& own_state, StateSamples* plan) {
  const VehicleStateSample* sample = newestSensedBefore(id, now_ns);
  if (sample == nullptr) return;
  const double stamp_s = static_cast<double>(sample->stamp_ns) * 1e-9;
  if (stamp_s < trajectory.startTime_s()) return;  // the plan is newer than what was sensed
  const State& x = sample->state;
  if ((Vector2(x(kX), x(kY)) - Vector2(own_state(kX), own_state(kY))).norm() >
      scenario_.collision.sensing_radius_m) {
    return;
  }
  const State planned = trajectory.sample(stamp_s);
  const double dx = x(kX) - planned(kX);
  const double dy = x(kY) - planned(kY);
  plan->row(kX).array() += dx;
  plan->row(kY).array() += dy;
  ++sensed_corrections_;
  sensed_correction_sum_m_ += std::hypot(dx, dy);
}

void AgentCore::buildNeighbours(std::int64_t now_ns, const State& state) {
  const CollisionSettings& collision = scenario_.collision;
  const double time_s = static_cast<double>(now_ns) * 1e-9;
  const double t_s = scenario_.horizon.sample_time_s;
  const int n = scenario_.horizon.prediction_steps;
  const std::vector<int>& in = topology_.inNeighbours(agent_.id);
  neighbours_.resize(in.size());
  std::size_t used = 0;
  for (int j : in) {
    const auto plan = known_.find(j);
    if (plan == known_.end()) continue;  // nothing heard yet
    const AgentSettings& other = *agents_by_id_.at(j);
    NeighbourInput& input = neighbours_[used++];
    input.id = j;
    input.plan_stamp_s = plan->second.trajectory.startTime_s();
    resample(plan->second.trajectory, time_s, t_s, n, &input.plan);
    input.weight = interactionWeight(scenario_, agent_, other);
    input.alignment_m.resize(2, n + 1);
    const bool formation =
        agent_.role != AgentRole::kIndependent && other.role != AgentRole::kIndependent;
    for (int k = 0; k <= n; ++k) {
      input.alignment_m.col(k) = formation
                                     ? relativeAlignment(agent_.formation_offset_m,
                                                         other.formation_offset_m, goal_(kTheta, k))
                                     : Vector2::Zero();
    }
    if (constraint_mode_) {
      // The plan is as good as the codec's bound, and the neighbour has re-planned for as
      // long as the packet travelled (docs/design/separation-constraints.md, "Margins").
      const double age_s = std::max(0.0, time_s - plan->second.trajectory.startTime_s());
      const double drift = collision.plan_age_margin_mps * age_s +
                           0.5 * collision.plan_age_margin_mps2 * age_s * age_s;
      const double margin = collision.clearance_m + plan->second.trajectory.errorBound_m() +
                            std::min(collision.max_margin_m, drift);
      input.margin_m.setConstant(n + 1, margin);
      if (collision.sensed_plan_correction) {
        correctBySensing(j, plan->second.trajectory, now_ns, state, &input.plan);
      }
    } else {
      input.margin_m.resize(0);
    }
  }
  neighbours_.resize(used);
  if (!constraint_mode_ || collision.sensing_radius_m <= 0.0) return;

  // Every other agent within the sensing radius counts, link or not: predicted at constant
  // velocity from its newest sensed state before now, with a margin growing with the
  // prediction time.
  const Vector2 own(state(kX), state(kY));
  for (const auto& [id, kept] : sensed_) {
    if (std::find(in.begin(), in.end(), id) != in.end() && known_.count(id) != 0) continue;
    const VehicleStateSample* sample = newestSensedBefore(id, now_ns);
    if (sample == nullptr) continue;
    const State& x = sample->state;
    if ((Vector2(x(kX), x(kY)) - own).norm() > collision.sensing_radius_m) continue;
    NeighbourInput input;
    input.id = id;
    input.plan.resize(kStateSize, n + 1);
    input.alignment_m.setZero(2, n + 1);
    input.margin_m.resize(n + 1);
    const double stamp_s = static_cast<double>(sample->stamp_ns) * 1e-9;
    for (int k = 0; k <= n; ++k) {
      const double ahead_s = time_s + k * t_s - stamp_s;
      State predicted = x;
      predicted(kX) += x(kVx) * ahead_s;
      predicted(kY) += x(kVy) * ahead_s;
      predicted(kOmega) = 0.0;
      input.plan.col(k) = predicted;
      input.margin_m(k) =
          collision.clearance_m +
          std::min(collision.max_margin_m, collision.prediction_margin_mps * ahead_s);
    }
    input.plan_stamp_s = std::numeric_limits<double>::quiet_NaN();
    neighbours_.push_back(std::move(input));
  }
}

void AgentCore::neighbourPlanBeliefs(std::vector<NeighbourPlanBelief>* out) const {
  out->resize(neighbours_.size());
  for (std::size_t i = 0; i < neighbours_.size(); ++i) {
    const NeighbourInput& input = neighbours_[i];
    NeighbourPlanBelief& belief = (*out)[i];
    belief.neighbour_id = input.id;
    belief.plan_stamp_s = input.plan_stamp_s;
    belief.positions_m.resize(2 * static_cast<std::size_t>(input.plan.cols()));
    planarPositions(input.plan,
                    Eigen::Map<PlanarSamples>(belief.positions_m.data(), 2, input.plan.cols()));
  }
}

void AgentCore::step(std::uint64_t step_index, std::int64_t now_ns, const State& state,
                     AgentStepOutput* out) {
  const double cpu_start = threadCpuTime_s();
  const double time_s = static_cast<double>(now_ns) * 1e-9;
  buildGoal(time_s, state);
  buildNeighbours(now_ns, state);
  // Real time may skip late steps (agent_daemon.cc): the controller hears how far it jumped.
  const int steps_since_previous =
      previous_step_ && step_index > *previous_step_
          ? static_cast<int>(std::min<std::uint64_t>(step_index - *previous_step_,
                                                     std::numeric_limits<int>::max()))
          : 1;
  previous_step_ = step_index;
  out->control = controller_.step(state, goal_, neighbours_, steps_since_previous);
  out->input = out->control.applied_input;

  out->plan.stamp_ns = now_ns;
  out->plan.sample_time_s = scenario_.horizon.sample_time_s;
  out->plan.states = out->control.plan.states;
  EncodeStats stats;
  TrajectoryPacket packet;
  packet.origin_id = packet.sender_id = agent_.id;
  packet.hop_count = 0;
  packet.sequence = step_index;
  packet.sent_ns = now_ns;
  packet.trajectory = encoder_->encode(out->plan, &stats);
  if (signer_) packet.signature = signer_->sign(packet);

  PacketEvent sent;
  sent.kind = PacketEventKind::kSent;
  sent.time_ns = now_ns;
  sent.agent_id = sent.origin_id = sent.sender_id = agent_.id;
  sent.sequence = step_index;
  sent.wire_bytes = wireBytes(packet.trajectory);
  out->events.push_back(sent);
  out->outgoing.push_back(std::move(packet));

  AgentStepReport& r = out->report;
  const ControlStep& c = out->control;
  out->own_state.agent_id = agent_.id;
  out->own_state.stamp_ns = now_ns;
  out->own_state.state = state;
  r.agent_id = agent_.id;
  r.stamp_ns = now_ns;
  r.state = state;
  r.input = out->input;
  r.cost = c.cost;
  r.potential = c.potential;
  r.solver_status = static_cast<std::int32_t>(c.solve.status);
  r.iterations = c.solve.iterations;
  r.solve_time_s = c.solve.solve_time_s;
  r.fallback = c.fallback != FallbackReason::kNone;
  r.fallback_reason = static_cast<std::int32_t>(c.fallback);
  r.fallback_plan = static_cast<std::int32_t>(c.fallback_plan);
  r.solves = c.solves;
  r.solver_retries = c.solve.retries;
  r.collision_terms = c.collision_terms;
  r.plan_slack = c.plan.slack;
  r.separation_slack_m = c.plan.separation_slack_m;
  r.filter_bound_met = c.filter_design.bound_met;
  r.codec_max_error_m = stats.max_position_error_m;
  r.codec_rms_m = stats.position_rms_m;
  r.codec_fit_time_s = stats.fit_time_s;
  r.payload_floats = stats.payload_floats;
  r.overhead_floats = stats.overhead_floats;
  r.wire_bytes = sent.wire_bytes;
  r.step_cpu_time_s = threadCpuTime_s() - cpu_start;
}

}  // namespace dnmpc
