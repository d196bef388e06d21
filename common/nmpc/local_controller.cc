#include "common/nmpc/local_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/core/angles.h"

namespace dnmpc {

const char* toString(FallbackReason reason) {
  switch (reason) {
    case FallbackReason::kNone: return "none";
    case FallbackReason::kNotConverged: return "not_converged";
    case FallbackReason::kNonFinite: return "non_finite";
  }
  return "unknown";
}

const char* toString(FallbackPlan plan) {
  switch (plan) {
    case FallbackPlan::kNone: return "none";
    case FallbackPlan::kShiftedPreviousPlan: return "shifted_previous_plan";
    case FallbackPlan::kAuxiliaryLaw: return "auxiliary_law";
  }
  return "unknown";
}

LocalController::LocalController(const VehicleModel& model, const LocalControllerConfig& config,
                                 std::unique_ptr<NlpSolver> solver)
    : model_(model),
      config_(config),
      solver_(std::move(solver)),
      problem_(model, config.problem) {
  if (!solver_) throw std::invalid_argument("LocalController: a solver is required");
  const int n = config_.problem.prediction_steps;
  data_.goal.resize(kStateSize, n + 1);
  data_.reference_input.resize(kInputSize, n);
  own_positions_.resize(2, n + 1);
  neighbour_positions_.resize(2, n + 1);
  filter_ = filterParameters(config_.collision, SpatialFilterDesign{0.0, config_.collision.min_weight_ratio,
                                                                    0.0, false, true});
  State spinning = State::Zero();
  spinning(kOmega) = 1.0;
  yaw_decay_ = model_.step(spinning, Input::Zero())(kOmega);
  yaw_gain_ = model_.step(State::Zero(), Input(0.5, -0.5))(kOmega);
  constraint_mode_ =
      config_.collision.enabled && config_.collision.mode == CollisionMode::kConstraints;
  distance_form_ = config_.collision.constraint_form == ConstraintForm::kDistance;
  data_.separation_penalty = config_.collision.constraint_penalty;
  data_.separation_penalty_ratio = config_.collision.constraint_penalty_ratio;
}

Input LocalController::governYawRate(const Input& u, double yaw_rate_radps) const {
  // The yaw channel is linear and decoupled: omega+ = a omega + b (u_R - u_L).
  const double bound = config_.problem.max_yaw_rate_radps;
  const double common = 0.5 * (u(kRight) + u(kLeft));
  double differential = u(kRight) - u(kLeft);
  const double next = yaw_decay_ * yaw_rate_radps + yaw_gain_ * differential;
  if (next > bound) differential = (bound - yaw_decay_ * yaw_rate_radps) / yaw_gain_;
  if (next < -bound) differential = (-bound - yaw_decay_ * yaw_rate_radps) / yaw_gain_;
  const double thrust = config_.problem.max_thrust_n;
  differential = std::clamp(differential, -2.0 * thrust, 2.0 * thrust);
  // Keep the differential (the yaw bound) and give up common thrust if both do not fit.
  const double room = thrust - 0.5 * std::abs(differential);
  const double c = std::clamp(common, -room, room);
  return Input(c + 0.5 * differential, c - 0.5 * differential);
}

Input LocalController::saturate(const Input& u) const {
  const double bound = config_.problem.max_thrust_n;
  Input s = u.cwiseMax(-bound).cwiseMin(bound);
  for (int i = 0; i < kInputSize; ++i) {
    if (!std::isfinite(s(i))) s(i) = 0.0;
  }
  return s;
}

void LocalController::buildData(const State& state, const StateSamples& goal,
                                const std::vector<NeighbourInput>& neighbours) {
  const int n = config_.problem.prediction_steps;
  if (goal.rows() != kStateSize || goal.cols() != n + 1) {
    throw std::invalid_argument("LocalController: goal must be 6 x (N_p + 1)");
  }
  data_.initial_state = state;
  data_.goal = goal;
  // Heading error wrapped to (-pi, pi] at k = 0, and the goal heading kept continuous along
  // the horizon, so the cost stays smooth inside one solve.
  data_.goal(kTheta, 0) = state(kTheta) + wrapAngle(goal(kTheta, 0) - state(kTheta));
  for (int k = 1; k <= n; ++k) {
    data_.goal(kTheta, k) =
        data_.goal(kTheta, k - 1) + wrapAngle(goal(kTheta, k) - data_.goal(kTheta, k - 1));
  }
  // Reference input: the thrust that holds the goal's speed and yaw rate in steady state,
  // against the estimated disturbance's push along the goal's heading too (offset-free MPC's
  // target: the goal with that input is then a fixed point of the offset model; a push across
  // the heading no thrust can cancel directly).
  data_.model_offset = disturbance_;
  const VehicleParameters& p = model_.parameters();
  // Over one step the damping lets the speed relax by (1 - exp(-mu T / m)) towards
  // thrust / mu: holding v against a push of dv per step takes thrust mu (v - dv / that).
  const double relaxation =
      1.0 - std::exp(-p.linear_damping_nspm * model_.sampleTime() / p.mass_kg);
  for (int k = 0; k < n; ++k) {
    const double speed = std::hypot(data_.goal(kVx, k), data_.goal(kVy, k));
    const double heading = data_.goal(kTheta, k);
    const double push_mps =
        disturbance_(kVx) * std::cos(heading) + disturbance_(kVy) * std::sin(heading);
    const double thrust = p.linear_damping_nspm * (speed - push_mps / relaxation);
    const double differential = p.yaw_damping_nmsprad * data_.goal(kOmega, k) / p.thruster_arm_m;
    data_.reference_input.col(k) =
        saturate(Input(0.5 * (thrust + differential), 0.5 * (thrust - differential)));
  }
  data_.neighbours.clear();
  for (const NeighbourInput& neighbour : neighbours) {
    if (neighbour.plan.cols() != n + 1 || neighbour.alignment_m.cols() != n + 1) {
      throw std::invalid_argument("LocalController: neighbour plans must have N_p + 1 samples");
    }
    if (neighbour.weight.isZero(0.0)) continue;
    NeighbourTerm term;
    term.weight = neighbour.weight;
    term.target = neighbour.plan;
    // |x - w_j + a_ij|: the target is the neighbour's state minus the alignment vector.
    term.target.row(kX) -= neighbour.alignment_m.row(0);
    term.target.row(kY) -= neighbour.alignment_m.row(1);
    for (int k = 0; k <= n; ++k) {
      term.target(kTheta, k) =
          data_.goal(kTheta, k) + wrapAngle(term.target(kTheta, k) - data_.goal(kTheta, k));
    }
    data_.neighbours.push_back(std::move(term));
  }
}

void LocalController::rollOut(const State& state, bool feedback, LocalPlan* plan) const {
  const int n = config_.problem.prediction_steps;
  plan->states.resize(kStateSize, n + 1);
  plan->inputs.resize(kInputSize, n);
  plan->slack = 0.0;
  plan->states.col(0) = state;
  for (int k = 0; k < n; ++k) {
    const State x = plan->states.col(k);
    Input u = data_.reference_input.col(k);
    if (feedback) {
      // Saturated, with the heading error wrapped: far from cruise the linear law would
      // otherwise chase a multiple of 2 pi.
      State error = headingFrame(data_.goal(kTheta, k)) * (x - data_.goal.col(k));
      error(kTheta) = wrapAngle(error(kTheta));
      u += config_.problem.terminal_gain * error;
    }
    u = governYawRate(saturate(u), x(kOmega));
    plan->inputs.col(k) = u;
    plan->states.col(k + 1) = model_.step(x, u) + data_.model_offset;
  }
}

void LocalController::shiftPlan(const LocalPlan& previous, const State& state, int steps,
                                LocalPlan* shifted) const {
  const int n = config_.problem.prediction_steps;
  const int s = std::clamp(steps, 1, n);
  shifted->states.resize(kStateSize, n + 1);
  shifted->inputs.resize(kInputSize, n);
  shifted->states.leftCols(n + 1 - s) = previous.states.rightCols(n + 1 - s);
  shifted->inputs.leftCols(n - s) = previous.inputs.rightCols(n - s);
  // The tail the shift opens is the auxiliary law rolled on from the previous plan's end.
  const StateMatrix goal_frame = headingFrame(data_.goal(kTheta, n));
  for (int k = n - s; k < n; ++k) {
    const State last = shifted->states.col(k);
    const Input u =
        saturate(data_.reference_input.col(n - 1) +
                 config_.problem.terminal_gain * (goal_frame * (last - data_.goal.col(n))));
    shifted->inputs.col(k) = u;
    shifted->states.col(k + 1) = model_.step(last, u) + data_.model_offset;
  }
  shifted->states.col(0) = state;
  shifted->slack = previous.slack;
}

double LocalController::marginAt(const NeighbourInput& neighbour, int k) const {
  return neighbour.margin_m.size() > k ? neighbour.margin_m(k) : 0.0;
}

double LocalController::clearance(const LocalPlan& plan, const NeighbourInput& neighbour) const {
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 1; k < plan.states.cols(); ++k) {
    const double distance = std::hypot(plan.states(kX, k) - neighbour.plan(kX, k),
                                       plan.states(kY, k) - neighbour.plan(kY, k));
    worst = std::min(worst, distance - config_.collision.safety_radius_m - marginAt(neighbour, k));
  }
  return worst;
}

int LocalController::scheduleSeparations(const LocalPlan& reference,
                                         const std::vector<NeighbourInput>& neighbours,
                                         const std::vector<bool>& force_on) {
  data_.separations.clear();
  separated_.assign(neighbours.size(), false);
  const int n = config_.problem.prediction_steps;
  const double radius = config_.collision.safety_radius_m;
  // The pass-on-the-right offset fades in with the relative speed (no preference between
  // vehicles that move together); at 0.5 m/s it has half its size.
  constexpr double kHalfOffsetSpeed = 0.5;
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    const NeighbourInput& other = neighbours[j];
    if (!force_on[j] && clearance(reference, other) > config_.collision.activation_distance_m) {
      continue;
    }
    SeparationConstraint c;
    c.neighbour_id = other.id;
    c.normals.resize(2, n + 1);
    c.lower_m.resize(n + 1);
    const Vector2 initial(reference.states(kX, 0) - other.plan(kX, 0),
                          reference.states(kY, 0) - other.plan(kY, 0));
    for (int k = 0; k <= n; ++k) {
      const Vector2 q(other.plan(kX, k), other.plan(kY, k));
      Vector2 d = Vector2(reference.states(kX, k), reference.states(kY, k)) - q;
      const Vector2 relative_velocity(reference.states(kVx, k) - other.plan(kVx, k),
                                      reference.states(kVy, k) - other.plan(kVy, k));
      const double speed = relative_velocity.norm();
      if (speed > 1e-9) {
        const Vector2 right(relative_velocity.y() / speed, -relative_velocity.x() / speed);
        d += config_.collision.passing_offset_m * speed / (speed + kHalfOffsetSpeed) * right;
      }
      if (d.norm() < 1e-6) d = initial;
      if (d.norm() < 1e-6) d = Vector2(1.0, 0.0);  // coincident: any side, deterministically
      c.normals.col(k) = d.normalized();
      c.lower_m(k) = c.normals.col(k).dot(q) + radius + marginAt(other, k);
    }
    if (distance_form_) {
      // The exact row |p_k - q_k| >= R_min + margin_k (smoothed; local_problem.h).
      const double eps = config_.problem.distance_smoothing_m;
      c.distance_form = true;
      c.centres.resize(2, n + 1);
      for (int k = 0; k <= n; ++k) {
        c.centres.col(k) = Vector2(other.plan(kX, k), other.plan(kY, k));
        const double r = radius + marginAt(other, k);
        c.lower_m(k) = std::sqrt(r * r + eps * eps);
      }
    }
    data_.separations.push_back(std::move(c));
    separated_[j] = true;
  }
  return static_cast<int>(data_.separations.size());
}

int LocalController::scheduleCollisions(const LocalPlan& reference,
                                        const std::vector<NeighbourInput>& neighbours,
                                        const std::vector<bool>& force_on) {
  data_.collisions.clear();
  if (constraint_mode_) return scheduleSeparations(reference, neighbours, force_on);
  if (!config_.collision.enabled) return 0;
  planarPositions(reference.states, own_positions_);
  scheduled_.resize(neighbours.size());
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    planarPositions(neighbours[j].plan, neighbour_positions_);
    NeighbourPotentialTerm& term = scheduled_[j];
    scheduleNeighbourTerm(filter_, config_.collision.safety_radius_m, own_positions_,
                          neighbour_positions_, &term);
    if (!term.on_collision_course && force_on[j]) {
      term.on_collision_course = true;
      term.coefficient = term.weights.sum() * config_.collision.safety_radius_m;
    }
    if (term.on_collision_course) data_.collisions.push_back(term);
  }
  return static_cast<int>(data_.collisions.size());
}

ControlStep LocalController::step(const State& state, const StateSamples& goal,
                                  const std::vector<NeighbourInput>& neighbours,
                                  int steps_since_previous) {
  if (steps_since_previous < 1) {
    throw std::invalid_argument("LocalController::step: steps_since_previous " +
                                std::to_string(steps_since_previous) + "; expected >= 1");
  }
  ControlStep out;
  // Offset-free MPC: what the model missed over the last step, smoothed, is assumed to persist
  // (buildData puts it into the prediction and the reference input).
  // Only the velocities: a force (wind) acts on them; the position and heading errors it
  // leaves within one step are second order, and what the model misses there otherwise
  // (turns, input-dependent errors) must not feed back through the prediction.
  // A gap longer than the horizon is too long to tell a disturbance from the model's drift.
  if (config_.disturbance_gain > 0.0 && has_last_ &&
      steps_since_previous <= config_.problem.prediction_steps) {
    State predicted = last_state_;
    for (int k = 0; k < steps_since_previous; ++k) predicted = model_.step(predicted, last_input_);
    const State missed = state - predicted;
    if (missed.allFinite()) {
      for (int i : {kVx, kVy}) {
        disturbance_(i) += config_.disturbance_gain * (missed(i) - disturbance_(i));
      }
    }
  }
  buildData(state, goal, neighbours);
  out.disturbance = disturbance_;

  // Filter design of Corollary 1 from the current error (heading wrapped).
  State error = state - data_.goal.col(0);
  out.filter_design = designSpatialFilter(config_.filter_bound, error.norm(),
                                          config_.lipschitz_region_norm,
                                          config_.collision.design_margin,
                                          config_.collision.min_weight_ratio);
  filter_ = filterParameters(config_.collision, out.filter_design);

  LocalPlan warm;
  if (has_previous_plan_) {
    // Skipped steps: shifted by every sample period that passed (at most a whole horizon).
    shiftPlan(previous_plan_, state, steps_since_previous, &warm);
  } else {
    // First step: the reference input open loop, a smooth guess whatever the initial error
    // (the high-gain law, saturated, can swing the heading around far from cruise).
    rollOut(state, /*feedback=*/false, &warm);
  }
  std::vector<bool> force_on(neighbours.size(), false);
  out.collision_terms = scheduleCollisions(warm, neighbours, force_on);
  problem_.setData(data_, warm);
  out.solve = solver_->solve(problem_, &solution_);
  out.solves = 1;
  problem_.fromVector(solution_, &out.plan);

  // The schedule came from the warm start; if the solution itself enters R_min of a
  // neighbour that was off, switch that neighbour on and solve once more from the solution.
  if (config_.collision.enabled && isConverged(out.solve.status)) {
    bool again = false;
    planarPositions(out.plan.states, own_positions_);
    for (std::size_t j = 0; j < neighbours.size(); ++j) {
      if (constraint_mode_) {
        // A neighbour left out came inside R_min + margin: constrain it too (the others'
        // rows stay, re-linearised at the solution).
        force_on[j] = separated_[j];
        if (!separated_[j] && clearance(out.plan, neighbours[j]) < 0.0) force_on[j] = again = true;
        continue;
      }
      planarPositions(neighbours[j].plan, neighbour_positions_);
      const double closest = (own_positions_ - neighbour_positions_).colwise().norm().minCoeff();
      const bool active = scheduled_.size() > j && scheduled_[j].on_collision_course;
      if (!active && closest < config_.collision.safety_radius_m) force_on[j] = again = true;
    }
    if (again) {
      const LocalPlan first = out.plan;
      out.collision_terms = scheduleCollisions(first, neighbours, force_on);
      problem_.setData(data_, first);
      const SolveResult second = solver_->solve(problem_, &solution_);
      out.solve.iterations += second.iterations;
      out.solve.retries += second.retries;
      out.solve.solve_time_s += second.solve_time_s;
      out.solve.status = second.status;
      out.solve.message = second.message;
      out.solve.objective = second.objective;
      out.solves = 2;
      problem_.fromVector(solution_, &out.plan);
    }
  }

  const bool finite = out.plan.states.allFinite() && out.plan.inputs.allFinite();
  if (!isConverged(out.solve.status) || !finite) {
    out.fallback = finite ? FallbackReason::kNotConverged : FallbackReason::kNonFinite;
    if (has_previous_plan_) {
      out.plan = warm;  // the shifted previous plan
      out.fallback_plan = FallbackPlan::kShiftedPreviousPlan;
    } else {
      rollOut(state, /*feedback=*/true, &out.plan);
      out.fallback_plan = FallbackPlan::kAuxiliaryLaw;
    }
  }
  out.applied_input = saturate(out.plan.inputs.col(0));
  if (out.fallback != FallbackReason::kNone) {
    // A fallback plan was made for another state: never let it break the yaw-rate bound.
    out.applied_input = governYawRate(out.applied_input, state(kOmega));
  }
  out.plan.inputs.col(0) = out.applied_input;
  out.cost = problem_.cost(out.plan);
  out.potential = problem_.potential(out.plan);
  previous_plan_ = out.plan;
  has_previous_plan_ = true;
  last_state_ = state;
  last_input_ = out.applied_input;
  has_last_ = true;
  return out;
}

}  // namespace dnmpc
