#include "common/nmpc/local_problem.h"

#include "common/potential/smooth_distance.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

constexpr double kInfinity = 1e20;
constexpr int kZ = kStateSize + kInputSize;

// The smoothed distance of the potential module, with its derivatives in the own position.
struct SmoothDistance {
  double value;
  Vector2 gradient;
  Eigen::Matrix2d hessian;
};

SmoothDistance smoothDistanceWithDerivatives(const Vector2& p, const Vector2& q, double eps) {
  return {smoothDistance(p, q, eps), smoothDistanceGradient(p, q, eps),
          smoothDistanceHessian(p, q, eps)};
}

Vector2 positionOf(const State& x) { return Vector2(x(kX), x(kY)); }

void requireShape(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                  Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols) {
    throw std::invalid_argument(std::string("LocalProblem: ") + what + " must be " +
                                std::to_string(want_rows) + " x " + std::to_string(want_cols) +
                                ", got " + std::to_string(rows) + " x " + std::to_string(cols));
  }
}

}  // namespace

const char* toString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal: return "optimal";
    case SolveStatus::kAcceptable: return "acceptable";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kFailed: return "failed";
  }
  return "unknown";
}

LocalProblem::LocalProblem(const VehicleModel& model, const LocalProblemConfig& config)
    : model_(model), config_(config) {
  reshape(0, 0);  // checks the horizons
  tail_gain_.assign(layout_.horizon + 1, GainMatrix::Zero());
  positions_.resize(2, layout_.horizon + 1);
}

void LocalProblem::reshape(int collision_count, int separation_count) {
  if (collision_count == layout_.collision_count &&
      separation_count == layout_.separation_count) {
    return;
  }
  layout_ = NlpLayout(config_.prediction_steps, config_.control_steps,
                      config_.soft_tail_constraints, collision_count, separation_count);
  const int lifted = layout_.lifted ? collision_count + 1 : 0;
  lifted_block_.setZero(lifted, lifted);
  start_.setZero(layout_.dimensions.variables);
}

StateMatrix headingFrame(double heading_rad) {
  const double psi = heading_rad;
  const double c = std::cos(psi);
  const double s = std::sin(psi);
  StateMatrix t = StateMatrix::Identity();
  t(kX, kX) = c;
  t(kX, kY) = s;
  t(kY, kX) = -s;
  t(kY, kY) = c;
  t(kVx, kVx) = c;
  t(kVx, kVy) = s;
  t(kVy, kVx) = -s;
  t(kVy, kVy) = c;
  return t;
}

void LocalProblem::setData(const LocalProblemData& data, const LocalPlan& warm_start) {
  requireShape("goal", data.goal.rows(), data.goal.cols(), kStateSize, layout_.horizon + 1);
  requireShape("reference_input", data.reference_input.rows(), data.reference_input.cols(),
               kInputSize, layout_.horizon);
  for (const NeighbourTerm& n : data.neighbours) {
    requireShape("neighbour target", n.target.rows(), n.target.cols(), kStateSize,
                 layout_.horizon + 1);
  }
  for (const NeighbourPotentialTerm& c : data.collisions) {
    requireShape("collision positions", c.positions_m.rows(), c.positions_m.cols(), 2,
                 layout_.horizon + 1);
    requireShape("collision weights", c.weights.rows(), c.weights.cols(), layout_.horizon + 1, 1);
  }
  for (const SeparationConstraint& c : data.separations) {
    requireShape("separation normals", c.normals.rows(), c.normals.cols(), 2, layout_.horizon + 1);
    requireShape("separation bounds", c.lower_m.rows(), c.lower_m.cols(), layout_.horizon + 1, 1);
    if (c.distance_form) {
      requireShape("separation centres", c.centres.rows(), c.centres.cols(), 2,
                   layout_.horizon + 1);
    }
    if (!c.normals.allFinite() || !c.lower_m.allFinite() ||
        (c.distance_form && !c.centres.allFinite())) {
      throw std::invalid_argument("LocalProblem: separation constraint of neighbour " +
                                  std::to_string(c.neighbour_id) + " is not finite");
    }
  }
  if (!(data.separation_penalty > 0.0) || !(data.separation_penalty_ratio >= 1.0)) {
    throw std::invalid_argument(
        "LocalProblem: separation_penalty must be > 0 and separation_penalty_ratio >= 1");
  }
  requireShape("warm-start states", warm_start.states.rows(), warm_start.states.cols(), kStateSize,
               layout_.horizon + 1);
  requireShape("warm-start inputs", warm_start.inputs.rows(), warm_start.inputs.cols(), kInputSize,
               layout_.horizon);
  data_ = data;
  reshape(static_cast<int>(data.collisions.size()), static_cast<int>(data.separations.size()));

  for (int k = layout_.control; k <= layout_.horizon; ++k) {
    tail_gain_[k].noalias() = config_.terminal_gain * headingFrame(data_.goal(kTheta, k));
  }
  const StateMatrix frame = headingFrame(data_.goal(kTheta, layout_.horizon));
  terminal_weight_world_.noalias() = frame.transpose() * config_.terminal_weight * frame;
  // Stage weights in the reference's frame T_k (along-track, cross-track): T_k' Q T_k, and
  // likewise each S_ij; at heading 0 they are the paper's Q and S_ij.
  const int neighbour_count = static_cast<int>(data_.neighbours.size());
  stage_state_weight_.resize(layout_.horizon);
  neighbour_weight_.resize(static_cast<std::size_t>(neighbour_count) * layout_.horizon);
  stage_state_hessian_.resize(layout_.horizon);
  for (int k = 0; k < layout_.horizon; ++k) {
    const StateMatrix t =
        config_.reference_frame_cost ? headingFrame(data_.goal(kTheta, k)) : StateMatrix::Identity();
    stage_state_weight_[k].noalias() = t.transpose() * config_.state_weight * t;
    StateMatrix stage = stage_state_weight_[k];
    for (int j = 0; j < neighbour_count; ++j) {
      StateMatrix& w = neighbour_weight_[static_cast<std::size_t>(j) * layout_.horizon + k];
      w.noalias() = t.transpose() * data_.neighbours[j].weight * t;
      stage += w;
    }
    stage_state_hessian_[k] = 2.0 * stage;
  }

  // Starting point: the warm start, with the lifted variables consistent with it.
  toVector(warm_start, start_);
  LocalPlan start;
  fromVector(start_, &start);  // x_0 measured, tail inputs from the law
  // Start with the slack that makes the soft constraints hold, so the warm start is feasible
  // for them and Ipopt does not spend iterations restoring them.
  double slack = 0.0;
  const int tail_end = layout_.control + layout_.tail;
  for (int k = layout_.control; k < tail_end; ++k) {
    slack = std::max(slack, start.inputs.col(k).cwiseAbs().maxCoeff() - config_.max_thrust_n);
  }
  for (int k = layout_.control + 1; k <= tail_end; ++k) {
    slack = std::max(slack, std::abs(start.states(kOmega, k)) - config_.max_yaw_rate_radps);
  }
  const State terminal_error = start.states.col(layout_.horizon) - data_.goal.col(layout_.horizon);
  slack = std::max(slack, terminal_error.dot(terminal_weight_world_ * terminal_error) -
                              config_.terminal_level);
  start_(layout_.slack_index) = slack + 1e-6;
  // Separation slacks that make the warm start feasible for the half-planes.
  for (int j = 0; j < layout_.separation_count; ++j) {
    const SeparationConstraint& c = data_.separations[j];
    for (int k = 1; k <= layout_.horizon; ++k) {
      const double need = c.lower_m(k) - separationValue(c, k, positionOf(start.states.col(k)));
      start_(separationSlackIndex(j, k)) = std::max(0.0, need) + 1e-6;
    }
  }
  if (!layout_.lifted) return;
  start_(layout_.cost_index) = cost(start);
  for (int j = 0; j < layout_.collision_count; ++j) {
    const NeighbourPotentialTerm& c = data_.collisions[j];
    planarPositions(start.states, positions_);
    start_(distanceIndex(j)) =
        weightedDistance(positions_, c.positions_m, c.weights, config_.distance_smoothing_m);
  }
}

State LocalProblem::stateAt(const Eigen::Ref<const Eigen::VectorXd>& z, int k) const {
  if (k == 0) return data_.initial_state;
  return z.segment<kStateSize>(stateOffset(k));
}

Input LocalProblem::auxiliaryInput(int k, const State& x) const {
  Input u = data_.reference_input.col(std::min(k, layout_.horizon - 1));
  u.noalias() += tail_gain_[k] * (x - data_.goal.col(k));
  return u;
}

Input LocalProblem::inputAt(const Eigen::Ref<const Eigen::VectorXd>& z, int k) const {
  if (k < layout_.control) return z.segment<kInputSize>(inputOffset(k));
  return auxiliaryInput(k, stateAt(z, k));
}

void LocalProblem::toVector(const LocalPlan& plan, Eigen::Ref<Eigen::VectorXd> z) const {
  for (int k = 1; k <= layout_.horizon; ++k)
    z.segment<kStateSize>(stateOffset(k)) = plan.states.col(k);
  for (int k = 0; k < layout_.control; ++k)
    z.segment<kInputSize>(inputOffset(k)) = plan.inputs.col(k);
}

void LocalProblem::fromVector(const Eigen::Ref<const Eigen::VectorXd>& z, LocalPlan* plan) const {
  plan->states.resize(kStateSize, layout_.horizon + 1);
  plan->inputs.resize(kInputSize, layout_.horizon);
  for (int k = 0; k <= layout_.horizon; ++k) plan->states.col(k) = stateAt(z, k);
  for (int k = 0; k < layout_.horizon; ++k) plan->inputs.col(k) = inputAt(z, k);
  plan->slack = z(layout_.slack_index);
  plan->separation_slack_m = 0.0;
  for (int j = 0; j < layout_.separation_count; ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      plan->separation_slack_m = std::max(plan->separation_slack_m, z(separationSlackIndex(j, k)));
    }
  }
}

double LocalProblem::stageCost(int k, const State& x, const Input& u) const {
  const State error = x - data_.goal.col(k);
  const Input input_error = u - data_.reference_input.col(k);
  double j = error.dot(stage_state_weight_[k] * error) +
             input_error.dot(config_.input_weight * input_error);
  for (std::size_t n = 0; n < data_.neighbours.size(); ++n) {
    const State e = x - data_.neighbours[n].target.col(k);
    j += e.dot(neighbourWeight(static_cast<int>(n), k) * e);
  }
  return j;
}

double LocalProblem::cost(const LocalPlan& plan) const {
  double j = 0.0;
  for (int k = 0; k < layout_.horizon; ++k)
    j += stageCost(k, plan.states.col(k), plan.inputs.col(k));
  const State terminal_error = plan.states.col(layout_.horizon) - data_.goal.col(layout_.horizon);
  return j + terminal_error.dot(terminal_weight_world_ * terminal_error);
}

double LocalProblem::costOf(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  double j = 0.0;
  for (int k = 0; k < layout_.horizon; ++k) j += stageCost(k, stateAt(z, k), inputAt(z, k));
  const State terminal_error = stateAt(z, layout_.horizon) - data_.goal.col(layout_.horizon);
  return j + terminal_error.dot(terminal_weight_world_ * terminal_error);
}

double LocalProblem::separationValue(const SeparationConstraint& c, int k,
                                     const Vector2& position) const {
  if (c.distance_form) {
    return smoothDistance(position, c.centres.col(k), config_.distance_smoothing_m);
  }
  return c.normals.col(k).dot(position);
}

double LocalProblem::separationPenalty(int k) const {
  const double weight =
      layout_.horizon > 1 ? static_cast<double>(layout_.horizon - k) / (layout_.horizon - 1) : 1.0;
  return data_.separation_penalty * (1.0 + (data_.separation_penalty_ratio - 1.0) * weight);
}

double LocalProblem::potential(const LocalPlan& plan) const {
  double phi = 0.0;
  planarPositions(plan.states, positions_);
  for (const NeighbourPotentialTerm& c : data_.collisions) {
    phi += c.coefficient /
           weightedDistance(positions_, c.positions_m, c.weights, config_.distance_smoothing_m);
  }
  return phi;
}

void LocalProblem::bounds(Eigen::Ref<Eigen::VectorXd> variable_lower,
                          Eigen::Ref<Eigen::VectorXd> variable_upper,
                          Eigen::Ref<Eigen::VectorXd> constraint_lower,
                          Eigen::Ref<Eigen::VectorXd> constraint_upper) const {
  variable_lower.setConstant(-kInfinity);
  variable_upper.setConstant(kInfinity);
  for (int k = 0; k < layout_.control; ++k) {
    variable_lower.segment<kInputSize>(inputOffset(k)).setConstant(-config_.max_thrust_n);
    variable_upper.segment<kInputSize>(inputOffset(k)).setConstant(config_.max_thrust_n);
  }
  for (int k = 1; k <= layout_.control; ++k) {
    variable_lower(stateOffset(k) + kOmega) = -config_.max_yaw_rate_radps;
    variable_upper(stateOffset(k) + kOmega) = config_.max_yaw_rate_radps;
  }
  variable_lower(layout_.slack_index) = 0.0;
  if (layout_.lifted) variable_lower(layout_.cost_index) = 0.0;
  for (int j = 0; j < layout_.collision_count; ++j) variable_lower(distanceIndex(j)) = 1e-9;
  for (int j = 0; j < layout_.separation_count; ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) variable_lower(separationSlackIndex(j, k)) = 0.0;
  }

  constraint_lower.setZero();
  constraint_upper.setZero();
  const int tail = layout_.tail;
  for (int i = 0; i < tail; ++i) {
    constraint_lower(layout_.yawRow(i)) = -kInfinity;
    constraint_upper(layout_.yawRow(i)) = config_.max_yaw_rate_radps;
    constraint_lower(layout_.yawRow(i) + 1) = -config_.max_yaw_rate_radps;
    constraint_upper(layout_.yawRow(i) + 1) = kInfinity;
    for (int input = 0; input < kInputSize; ++input) {
      const int row = layout_.tailInputRow(i, input);
      constraint_lower(row) = -kInfinity;
      constraint_upper(row) = config_.max_thrust_n;
      constraint_lower(row + 1) = -config_.max_thrust_n;
      constraint_upper(row + 1) = kInfinity;
    }
  }
  constraint_lower(layout_.terminal_row) = -kInfinity;
  constraint_upper(layout_.terminal_row) = config_.terminal_level;
  for (int j = 0; j < layout_.separation_count; ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      constraint_lower(separationRow(j, k)) = data_.separations[j].lower_m(k);
      constraint_upper(separationRow(j, k)) = kInfinity;
    }
  }
}

double LocalProblem::objective(const Eigen::Ref<const Eigen::VectorXd>& z) {
  double separation = 0.0;
  for (int j = 0; j < layout_.separation_count; ++j) {
    for (int k = 1; k <= layout_.horizon; ++k)
      separation += separationPenalty(k) * z(separationSlackIndex(j, k));
  }
  if (!layout_.lifted) {
    return costOf(z) + config_.soft_constraint_penalty * z(layout_.slack_index) + separation;
  }
  double factor = 1.0;
  for (int j = 0; j < layout_.collision_count; ++j) {
    factor += data_.collisions[j].coefficient / z(distanceIndex(j));
  }
  return (z(layout_.cost_index) + config_.potential_cost_floor) * factor +
         config_.soft_constraint_penalty * z(layout_.slack_index) + separation;
}

void LocalProblem::objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                                     Eigen::Ref<Eigen::VectorXd> gradient) {
  gradient.setZero();
  gradient(layout_.slack_index) = config_.soft_constraint_penalty;
  for (int j = 0; j < layout_.separation_count; ++j) {
    for (int k = 1; k <= layout_.horizon; ++k)
      gradient(separationSlackIndex(j, k)) = separationPenalty(k);
  }
  if (!layout_.lifted) {
    for (int k = 0; k < layout_.control; ++k) {
      gradient.segment<kInputSize>(inputOffset(k)) =
          2.0 * config_.input_weight *
          (z.segment<kInputSize>(inputOffset(k)) - data_.reference_input.col(k));
    }
    for (int k = 1; k <= layout_.horizon; ++k) {
      gradient.segment<kStateSize>(stateOffset(k)) = costStateGradient(z, k);
    }
    return;
  }
  double factor = 1.0;
  for (int j = 0; j < layout_.collision_count; ++j) {
    const double c = data_.collisions[j].coefficient;
    const double d = z(distanceIndex(j));
    factor += c / d;
    gradient(distanceIndex(j)) =
        -(z(layout_.cost_index) + config_.potential_cost_floor) * c / (d * d);
  }
  gradient(layout_.cost_index) = factor;
}

State LocalProblem::costStateGradient(const Eigen::Ref<const Eigen::VectorXd>& z, int k) const {
  const State x = stateAt(z, k);
  if (k == layout_.horizon) return 2.0 * terminal_weight_world_ * (x - data_.goal.col(k));
  State gradient = 2.0 * stage_state_weight_[k] * (x - data_.goal.col(k));
  for (std::size_t n = 0; n < data_.neighbours.size(); ++n) {
    gradient.noalias() +=
        2.0 * neighbourWeight(static_cast<int>(n), k) * (x - data_.neighbours[n].target.col(k));
  }
  if (k >= layout_.control) {
    const Input input_error = auxiliaryInput(k, x) - data_.reference_input.col(k);
    gradient.noalias() += 2.0 * tail_gain_[k].transpose() * (config_.input_weight * input_error);
  }
  return gradient;
}

void LocalProblem::constraints(const Eigen::Ref<const Eigen::VectorXd>& z,
                               Eigen::Ref<Eigen::VectorXd> g) {
  const double slack = z(layout_.slack_index);
  for (int k = 0; k < layout_.horizon; ++k) {
    const State x = stateAt(z, k);
    const Input u = inputAt(z, k);
    g.segment<kStateSize>(layout_.dynamicsRow(k)) =
        stateAt(z, k + 1) - model_.step(x, u) - data_.model_offset;
    if (k >= layout_.control && config_.soft_tail_constraints) {
      const int i = k - layout_.control;
      for (int input = 0; input < kInputSize; ++input) {
        const int row = layout_.tailInputRow(i, input);
        g(row) = u(input) - slack;
        g(row + 1) = u(input) + slack;
      }
    }
  }
  for (int k = layout_.control + 1; config_.soft_tail_constraints && k <= layout_.horizon; ++k) {
    const int i = k - layout_.control - 1;
    const double omega = z(stateOffset(k) + kOmega);
    g(layout_.yawRow(i)) = omega - slack;
    g(layout_.yawRow(i) + 1) = omega + slack;
  }
  const State terminal_error = stateAt(z, layout_.horizon) - data_.goal.col(layout_.horizon);
  const double terminal = terminal_error.dot(terminal_weight_world_ * terminal_error);
  g(layout_.terminal_row) = terminal - slack;
  for (int j = 0; j < layout_.separation_count; ++j) {
    const SeparationConstraint& c = data_.separations[j];
    for (int k = 1; k <= layout_.horizon; ++k) {
      g(separationRow(j, k)) =
          separationValue(c, k, positionOf(stateAt(z, k))) + z(separationSlackIndex(j, k));
    }
  }
  if (!layout_.lifted) return;
  g(layout_.cost_row) = z(layout_.cost_index) - costOf(z);
  for (int j = 0; j < layout_.collision_count; ++j) {
    const NeighbourPotentialTerm& c = data_.collisions[j];
    if (j == 0) {
      for (int k = 0; k <= layout_.horizon; ++k) positions_.col(k) = positionOf(stateAt(z, k));
    }
    g(layout_.distance_row + j) =
        z(distanceIndex(j)) -
        weightedDistance(positions_, c.positions_m, c.weights, config_.distance_smoothing_m);
  }
}

void LocalProblem::jacobianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                                     Eigen::Ref<Eigen::VectorXi> columns) const {
  int n = 0;
  const auto add = [&](int row, int column) {
    rows(n) = row;
    columns(n) = column;
    ++n;
  };
  for (int k = 0; k < layout_.horizon; ++k) {
    for (int i = 0; i < kStateSize; ++i) add(layout_.dynamicsRow(k) + i, stateOffset(k + 1) + i);
    if (k >= 1) {
      for (int i = 0; i < kStateSize; ++i)
        for (int c = 0; c < kStateSize; ++c) add(layout_.dynamicsRow(k) + i, stateOffset(k) + c);
    }
    if (k < layout_.control) {
      for (int i = 0; i < kStateSize; ++i)
        for (int c = 0; c < kInputSize; ++c) add(layout_.dynamicsRow(k) + i, inputOffset(k) + c);
    }
  }
  const int tail_end = layout_.control + layout_.tail;
  for (int k = layout_.control + 1; k <= tail_end; ++k) {
    const int row = layout_.yawRow(k - layout_.control - 1);
    add(row, stateOffset(k) + kOmega);
    add(row, layout_.slack_index);
    add(row + 1, stateOffset(k) + kOmega);
    add(row + 1, layout_.slack_index);
  }
  for (int k = layout_.control; k < tail_end; ++k) {
    for (int input = 0; input < kInputSize; ++input) {
      const int row = layout_.tailInputRow(k - layout_.control, input);
      for (int side = 0; side < 2; ++side) {
        for (int c = 0; c < kStateSize; ++c) add(row + side, stateOffset(k) + c);
        add(row + side, layout_.slack_index);
      }
    }
  }
  for (int c = 0; c < kStateSize; ++c) add(layout_.terminal_row, stateOffset(layout_.horizon) + c);
  add(layout_.terminal_row, layout_.slack_index);
  if (layout_.lifted) add(layout_.cost_row, layout_.cost_index);
  for (int k = 0; layout_.lifted && k < layout_.control; ++k)
    for (int c = 0; c < kInputSize; ++c) add(layout_.cost_row, inputOffset(k) + c);
  for (int k = 1; layout_.lifted && k <= layout_.horizon; ++k)
    for (int c = 0; c < kStateSize; ++c) add(layout_.cost_row, stateOffset(k) + c);
  for (int j = 0; j < layout_.collision_count; ++j) {
    add(layout_.distance_row + j, distanceIndex(j));
    for (int k = 1; k <= layout_.horizon; ++k) {
      add(layout_.distance_row + j, stateOffset(k) + kX);
      add(layout_.distance_row + j, stateOffset(k) + kY);
    }
  }
  for (int j = 0; j < layout_.separation_count; ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      add(separationRow(j, k), stateOffset(k) + kX);
      add(separationRow(j, k), stateOffset(k) + kY);
      add(separationRow(j, k), separationSlackIndex(j, k));
    }
  }
  if (n != layout_.dimensions.jacobian_nonzeros) {
    throw std::logic_error("LocalProblem: Jacobian structure count mismatch");
  }
}

void LocalProblem::jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                                  Eigen::Ref<Eigen::VectorXd> values) {
  int n = 0;
  StateMatrix a;
  InputMatrix b;
  for (int k = 0; k < layout_.horizon; ++k) {
    const State x = stateAt(z, k);
    const Input u = inputAt(z, k);
    model_.step(x, u, &a, &b);
    for (int i = 0; i < kStateSize; ++i) values(n++) = 1.0;
    if (k >= 1) {
      StateMatrix total = a;
      if (k >= layout_.control) total.noalias() += b * tail_gain_[k];
      for (int i = 0; i < kStateSize; ++i)
        for (int c = 0; c < kStateSize; ++c) values(n++) = -total(i, c);
    }
    if (k < layout_.control) {
      for (int i = 0; i < kStateSize; ++i)
        for (int c = 0; c < kInputSize; ++c) values(n++) = -b(i, c);
    }
  }
  const int tail_end = layout_.control + layout_.tail;
  for (int k = layout_.control + 1; k <= tail_end; ++k) {
    values(n++) = 1.0;
    values(n++) = -1.0;
    values(n++) = 1.0;
    values(n++) = 1.0;
  }
  for (int k = layout_.control; k < tail_end; ++k) {
    for (int input = 0; input < kInputSize; ++input) {
      for (int side = 0; side < 2; ++side) {
        for (int c = 0; c < kStateSize; ++c) values(n++) = tail_gain_[k](input, c);
        values(n++) = side == 0 ? -1.0 : 1.0;
      }
    }
  }
  const State terminal_gradient = 2.0 * terminal_weight_world_ *
                                  (stateAt(z, layout_.horizon) - data_.goal.col(layout_.horizon));
  for (int c = 0; c < kStateSize; ++c) values(n++) = terminal_gradient(c);
  values(n++) = -1.0;
  if (layout_.lifted) values(n++) = 1.0;
  for (int k = 0; layout_.lifted && k < layout_.control; ++k) {
    const Input gradient = 2.0 * config_.input_weight *
                           (z.segment<kInputSize>(inputOffset(k)) - data_.reference_input.col(k));
    for (int c = 0; c < kInputSize; ++c) values(n++) = -gradient(c);
  }
  for (int k = 1; layout_.lifted && k <= layout_.horizon; ++k) {
    const State gradient = costStateGradient(z, k);
    for (int c = 0; c < kStateSize; ++c) values(n++) = -gradient(c);
  }
  for (int j = 0; j < layout_.collision_count; ++j) {
    const NeighbourPotentialTerm& coll = data_.collisions[j];
    values(n++) = 1.0;
    for (int k = 1; k <= layout_.horizon; ++k) {
      const SmoothDistance d = smoothDistanceWithDerivatives(
          positionOf(stateAt(z, k)), coll.positions_m.col(k), config_.distance_smoothing_m);
      values(n++) = -coll.weights(k) * d.gradient(0);
      values(n++) = -coll.weights(k) * d.gradient(1);
    }
  }
  for (int j = 0; j < layout_.separation_count; ++j) {
    const SeparationConstraint& c = data_.separations[j];
    for (int k = 1; k <= layout_.horizon; ++k) {
      if (c.distance_form) {
        const SmoothDistance d = smoothDistanceWithDerivatives(
            positionOf(stateAt(z, k)), c.centres.col(k), config_.distance_smoothing_m);
        values(n++) = d.gradient(0);
        values(n++) = d.gradient(1);
      } else {
        values(n++) = c.normals(0, k);
        values(n++) = c.normals(1, k);
      }
      values(n++) = 1.0;
    }
  }
}

void LocalProblem::hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                                    Eigen::Ref<Eigen::VectorXi> columns) const {
  int n = 0;
  const auto lowerTriangle = [&](int offset, int size) {
    for (int r = 0; r < size; ++r)
      for (int c = 0; c <= r; ++c) {
        rows(n) = offset + r;
        columns(n) = offset + c;
        ++n;
      }
  };
  lowerTriangle(inputOffset(0), kInputSize);
  for (int k = 1; k <= layout_.horizon; ++k)
    lowerTriangle(stateOffset(k), k < layout_.control ? kZ : kStateSize);
  if (layout_.lifted) lowerTriangle(layout_.cost_index, layout_.collision_count + 1);
  if (n != layout_.dimensions.hessian_nonzeros) {
    throw std::logic_error("LocalProblem: Hessian structure count mismatch");
  }
}

void LocalProblem::hessianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                                 double objective_factor,
                                 const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                 Eigen::Ref<Eigen::VectorXd> values) {
  // J enters through the lifted row s_J - J = 0 (its multiplier) or directly the objective.
  const double cost_scale = layout_.lifted ? -multipliers(layout_.cost_row) : objective_factor;
  const double terminal_multiplier = multipliers(layout_.terminal_row);
  const Eigen::Matrix2d input_hessian = 2.0 * config_.input_weight;
  StageMatrix dynamics;
  int n = 0;
  const auto writeLower = [&](const auto& block) {
    for (int r = 0; r < block.rows(); ++r)
      for (int c = 0; c <= r; ++c) values(n++) = block(r, c);
  };

  for (int k = 0; k <= layout_.horizon; ++k) {
    const State x = stateAt(z, k);
    StageMatrix stage = StageMatrix::Zero();
    if (k < layout_.horizon) {
      // Dynamics row block k is x_{k+1} - F(x_k, u_k): its Hessian is -F''.
      contractedStepHessian(model_, x, inputAt(z, k),
                            multipliers.segment<kStateSize>(layout_.dynamicsRow(k)), &dynamics);
      stage -= dynamics;
      stage.topLeftCorner<kStateSize, kStateSize>() += cost_scale * stage_state_hessian_[k];
      stage.bottomRightCorner<kInputSize, kInputSize>() += cost_scale * input_hessian;
    } else {
      stage.topLeftCorner<kStateSize, kStateSize>() +=
          (terminal_multiplier + cost_scale) * 2.0 * terminal_weight_world_;
    }
    for (int j = 0; j < layout_.collision_count; ++j) {
      const NeighbourPotentialTerm& coll = data_.collisions[j];
      const SmoothDistance d = smoothDistanceWithDerivatives(positionOf(x), coll.positions_m.col(k),
                                                             config_.distance_smoothing_m);
      const double scale = -multipliers(layout_.distance_row + j) * coll.weights(k);
      stage(kX, kX) += scale * d.hessian(0, 0);
      stage(kX, kY) += scale * d.hessian(0, 1);
      stage(kY, kX) += scale * d.hessian(1, 0);
      stage(kY, kY) += scale * d.hessian(1, 1);
    }
    for (int j = 0; k >= 1 && j < layout_.separation_count; ++j) {
      const SeparationConstraint& c = data_.separations[j];
      if (!c.distance_form) continue;  // half-planes are linear
      const SmoothDistance d = smoothDistanceWithDerivatives(positionOf(x), c.centres.col(k),
                                                             config_.distance_smoothing_m);
      const double scale = multipliers(separationRow(j, k));
      stage(kX, kX) += scale * d.hessian(0, 0);
      stage(kX, kY) += scale * d.hessian(0, 1);
      stage(kY, kX) += scale * d.hessian(1, 0);
      stage(kY, kY) += scale * d.hessian(1, 1);
    }
    if (k == 0) {
      writeLower(stage.bottomRightCorner<kInputSize, kInputSize>());
    } else if (k < layout_.control) {
      writeLower(stage);
    } else {
      // u_k = u_ref + L_k (x_k - g_k): fold the input block in through [I; L_k].
      Eigen::Matrix<double, kZ, kStateSize> lift;
      lift.topRows<kStateSize>().setIdentity();
      lift.bottomRows<kInputSize>() = tail_gain_[k];
      const StateMatrix folded = lift.transpose() * stage * lift;
      writeLower(folded);
    }
  }

  if (!layout_.lifted) return;
  // (s_J, D_1..D_m) block of objective_factor * (s_J + J_0)(1 + sum_j c_j / D_j).
  Eigen::MatrixXd& block = lifted_block_;
  block.setZero();
  const double s = z(layout_.cost_index) + config_.potential_cost_floor;
  for (int j = 0; j < layout_.collision_count; ++j) {
    const double c = data_.collisions[j].coefficient;
    const double d = z(distanceIndex(j));
    block(1 + j, 0) = -objective_factor * c / (d * d);
    block(1 + j, 1 + j) = objective_factor * 2.0 * s * c / (d * d * d);
  }
  writeLower(block);
}

}  // namespace dnmpc
