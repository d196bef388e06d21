#include "common/nmpc/terms/model_controller.h"

#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

Eigen::VectorXd defaultStateWeight(const Vehicle& vehicle) {
  Eigen::VectorXd q = Eigen::VectorXd::Constant(vehicle.stateSize(), 0.1);
  for (int index : vehicle.description().position_indices) q(index) = 1.0;
  return q;
}

Eigen::VectorXd orDefault(const Eigen::VectorXd& given, const Eigen::VectorXd& fallback,
                          const char* what) {
  if (given.size() == 0) return fallback;
  if (given.size() != fallback.size() || !given.allFinite() || (given.array() < 0.0).any()) {
    throw std::invalid_argument(std::string("ModelController: ") + what + " must have " +
                                std::to_string(fallback.size()) + " finite entries >= 0");
  }
  return given;
}

ModelControllerConfig completed(const Vehicle& vehicle, ModelControllerConfig c) {
  const Eigen::VectorXd q = defaultStateWeight(vehicle);
  c.state_weight = orDefault(c.state_weight, q, "state_weight");
  c.input_weight =
      orDefault(c.input_weight, Eigen::VectorXd::Constant(vehicle.inputSize(), 0.1), "input_weight");
  c.terminal_weight = orDefault(c.terminal_weight, 10.0 * q, "terminal_weight");
  if (c.horizon_steps < 1) throw std::invalid_argument("ModelController: horizon_steps must be >= 1");
  for (std::size_t i = 0; i < c.obstacles.size(); ++i) {
    const std::string problem = obstacleProblem(c.obstacles[i]);
    if (!problem.empty()) {
      throw std::invalid_argument("ModelController: obstacle " + std::to_string(i) + ": " + problem);
    }
  }
  const std::string area = areaProblem(c.area);
  if (!area.empty()) throw std::invalid_argument("ModelController: " + area);
  if (!(c.obstacle_margin_m >= 0.0) || !(c.obstacle_horizon_m > 0.0)) {
    throw std::invalid_argument(
        "ModelController: obstacle_margin_m must be >= 0 and obstacle_horizon_m > 0");
  }
  return c;
}

}  // namespace

ModelController::ModelController(const Vehicle& vehicle, const ModelControllerConfig& config,
                                 NlpSolver& solver)
    : vehicle_(vehicle),
      config_(completed(vehicle, config)),
      solver_(solver),
      layout_(vehicle.stateSize(), vehicle.inputSize(), config_.horizon_steps),
      dynamics_(vehicle, layout_),
      tracking_("tracking", layout_, 1, std::max(1, layout_.horizon - 1),
                layout_.horizon > 1 ? Eigen::MatrixXd(config_.state_weight.asDiagonal())
                                    : Eigen::MatrixXd::Zero(vehicle.stateSize(), vehicle.stateSize())),
      input_cost_(layout_, config_.input_weight.asDiagonal()),
      terminal_("terminal", layout_, layout_.horizon, layout_.horizon,
                config_.terminal_weight.asDiagonal()),
      boxes_(vehicle, layout_),
      path_(vehicle, layout_),
      separation_(layout_, vehicle.description().position_indices, config_.separation_penalty,
                  config_.separation_penalty_ratio),
      world_(layout_, vehicle.description().position_indices, config_.separation_penalty,
             config_.separation_penalty_ratio, "world"),
      potential_(layout_, vehicle.description().position_indices,
                 {&tracking_, &input_cost_, &terminal_}, config_.potential_cost_floor,
                 config_.distance_smoothing_m),
      program_(layout_) {}

Eigen::VectorXd ModelController::plannedPosition(const Eigen::VectorXd& stages, int k) const {
  if (k == 0) return vehicle_.position(initial_state_);
  const std::vector<int>& position = vehicle_.description().position_indices;
  Eigen::VectorXd p(static_cast<Eigen::Index>(position.size()));
  for (std::size_t i = 0; i < position.size(); ++i) {
    p(static_cast<Eigen::Index>(i)) = stages(layout_.stateOffset(k) + position[i]);
  }
  return p;
}

std::vector<PotentialNeighbour> ModelController::potentialNeighbours(
    const Eigen::VectorXd& stages, const std::vector<Eigen::MatrixXd>& neighbours) const {
  std::vector<PotentialNeighbour> result;
  const double radius = config_.potential_safety_radius_m;
  if (!(radius > 0.0)) return result;
  const int n = layout_.horizon;
  Eigen::VectorXd distances(n + 1);
  for (const Eigen::MatrixXd& q : neighbours) {
    for (int k = 0; k <= n; ++k) distances(k) = (plannedPosition(stages, k) - q.col(k)).norm();
    if (!onCollisionCourse(distances, radius)) continue;
    PotentialNeighbour term;
    term.positions_m = q;
    term.weights.resize(n + 1);
    computeFilterWeights(config_.filter, distances, term.weights);
    term.coefficient = term.weights.sum() * radius;  // c_j = lambda_bar_j R_min
    result.push_back(term);
  }
  return result;
}

Eigen::VectorXd ModelController::warmStart(const Eigen::VectorXd& x0,
                                           const ModelReference& reference) const {
  Eigen::VectorXd stages(layout_.stageVariables());
  Eigen::VectorXd x = x0;
  for (int k = 0; k < layout_.horizon; ++k) {
    Eigen::VectorXd u;
    if (has_plan_) {
      u = plan_inputs_.col(std::min(k + 1, layout_.horizon - 1));
    } else {
      u = reference.inputs.col(k);
    }
    u = vehicle_.feasibleInput(x, u);
    stages.segment(layout_.inputOffset(k), layout_.inputs) = u;
    x = vehicle_.step(x, u);
    const BoxBounds& box = vehicle_.stateBounds();
    x = x.cwiseMax(box.lower).cwiseMin(box.upper);
    stages.segment(layout_.stateOffset(k + 1), layout_.states) = x;
  }
  return stages;
}

std::vector<HalfSpaces> ModelController::halfSpaces(
    const Eigen::VectorXd& stages, const std::vector<Eigen::MatrixXd>& neighbours) const {
  std::vector<HalfSpaces> result;
  if (!(config_.separation_radius_m > 0.0)) return result;
  const int d = vehicle_.positionDimension();
  const int n = layout_.horizon;
  for (const Eigen::MatrixXd& q : neighbours) {
    HalfSpaces h{Eigen::MatrixXd::Zero(d, n + 1), Eigen::VectorXd::Zero(n + 1)};
    bool near = false;
    const auto ownPosition = [&](int k) { return plannedPosition(stages, k); };
    for (int k = 1; k <= n; ++k) {
      const Eigen::VectorXd p = ownPosition(k);
      Eigen::VectorXd away = p - q.col(k);
      const double distance = away.norm();
      near = near || distance < config_.separation_horizon_m;
      // The relative velocity's right in the horizontal plane.
      const Eigen::VectorXd relative_motion = (p - ownPosition(k - 1)) - (q.col(k) - q.col(k - 1));
      const double motion = relative_motion.head<2>().norm();
      if (motion > 1e-9) {
        away(0) += config_.passing_offset_m * relative_motion(1) / motion;
        away(1) -= config_.passing_offset_m * relative_motion(0) / motion;
      }
      const double shifted = away.norm();
      if (shifted > 1e-9) {
        away /= shifted;
      } else {
        away.setZero();
        away(0) = 1.0;  // on top of each other: any unit normal keeps the disc out
      }
      h.normals.col(k) = away;
      h.lower_m(k) = away.dot(q.col(k)) + config_.separation_radius_m;
    }
    if (near) result.push_back(h);
  }
  return result;
}

std::vector<HalfSpaces> ModelController::worldHalfSpaces(const Eigen::VectorXd& stages) const {
  std::vector<HalfSpaces> result;
  if (config_.obstacles.empty() && !config_.area.bounded()) return result;
  const int d = vehicle_.positionDimension();
  const int n = layout_.horizon;
  std::vector<Eigen::VectorXd> positions;
  for (int k = 0; k <= n; ++k) positions.push_back(plannedPosition(stages, k));
  for (const Obstacle& obstacle : config_.obstacles) {
    bool near = false;
    for (const Eigen::VectorXd& p : positions) {
      near = near || signedDistance(obstacle, p) < config_.obstacle_horizon_m;
    }
    if (!near) continue;
    HalfSpaces h{Eigen::MatrixXd::Zero(d, n + 1), Eigen::VectorXd::Zero(n + 1)};
    for (int k = 1; k <= n; ++k) {
      const WorldHalfSpace w = obstacleHalfSpace(obstacle, positions[k], config_.obstacle_margin_m);
      h.normals.col(k) = w.normal;
      h.lower_m(k) = w.lower;
    }
    result.push_back(h);
  }
  for (const WorldHalfSpace& face : areaHalfSpaces(config_.area, d, config_.obstacle_margin_m)) {
    bool near = false;
    for (const Eigen::VectorXd& p : positions) {
      near = near || face.normal.dot(p) - face.lower < config_.obstacle_horizon_m;
    }
    if (!near) continue;
    HalfSpaces h{face.normal.replicate(1, n + 1), Eigen::VectorXd::Constant(n + 1, face.lower)};
    result.push_back(h);
  }
  return result;
}

ModelStep ModelController::step(const Eigen::VectorXd& measured_state,
                                const ModelReference& reference,
                                const std::vector<Eigen::MatrixXd>& neighbours) {
  const int n = layout_.horizon;
  if (measured_state.size() != layout_.states || !measured_state.allFinite() ||
      reference.states.rows() != layout_.states || reference.states.cols() != n + 1 ||
      reference.inputs.rows() != layout_.inputs || reference.inputs.cols() != n) {
    throw std::invalid_argument("ModelController::step: expected a finite state of " +
                                std::to_string(layout_.states) +
                                " and a reference of nx x (N + 1) states, nu x N inputs");
  }
  for (const Eigen::MatrixXd& q : neighbours) {
    if (q.rows() != vehicle_.positionDimension() || q.cols() != n + 1 || !q.allFinite()) {
      throw std::invalid_argument("ModelController: a neighbour's prediction must be finite, " +
                                  std::to_string(vehicle_.positionDimension()) + " x (N + 1)");
    }
  }
  tracking_.setTargets(reference.states);
  terminal_.setTargets(reference.states);
  input_cost_.setReference(reference.inputs);
  const Eigen::VectorXd stages = warmStart(measured_state, reference);
  initial_state_ = measured_state;
  separation_.setConstraints(halfSpaces(stages, neighbours));
  world_.setConstraints(worldHalfSpaces(stages));
  potential_.setNeighbours(potentialNeighbours(stages, neighbours));
  if (separation_.neighbourCount() != separation_shape_ ||
      potential_.neighbourCount() != potential_shape_ || world_.neighbourCount() != world_shape_) {
    std::vector<NlpTerm*> terms{&dynamics_};
    if (potential_.neighbourCount() > 0) {
      terms.push_back(&potential_);  // the costs inside its product
    } else {
      terms.insert(terms.end(), {&tracking_, &input_cost_, &terminal_});
    }
    terms.push_back(&boxes_);
    if (path_.rowCount() > 0) terms.push_back(&path_);
    if (separation_.neighbourCount() > 0) terms.push_back(&separation_);
    if (world_.neighbourCount() > 0) terms.push_back(&world_);
    program_.setTerms(terms);
    separation_shape_ = separation_.neighbourCount();
    world_shape_ = world_.neighbourCount();
    potential_shape_ = potential_.neighbourCount();
  }
  program_.setStart(measured_state, stages);

  ModelStep out;
  out.result = solver_.solve(program_, &solution_);
  out.states.resize(layout_.states, n + 1);
  out.inputs.resize(layout_.inputs, n);
  const bool usable = isConverged(out.result.status) ||
                      (out.result.status == SolveStatus::kMaxIterations && solution_.allFinite());
  const Eigen::VectorXd& z = usable ? solution_ : Eigen::VectorXd(stages);
  out.fallback = !usable;
  out.states.col(0) = measured_state;
  for (int k = 0; k < n; ++k) {
    out.inputs.col(k) = z.segment(layout_.inputOffset(k), layout_.inputs);
    out.states.col(k + 1) = z.segment(layout_.stateOffset(k + 1), layout_.states);
  }
  if (usable) {
    for (int j = 0; j < separation_.neighbourCount(); ++j)
      for (int k = 1; k <= n; ++k)
        out.separation_slack_m = std::max(out.separation_slack_m, z(separation_.slackIndex(j, k)));
    for (int j = 0; j < world_.neighbourCount(); ++j)
      for (int k = 1; k <= n; ++k)
        out.world_slack_m = std::max(out.world_slack_m, z(world_.slackIndex(j, k)));
  }
  out.world_rows = world_.neighbourCount();
  out.collision_terms = potential_.neighbourCount();
  out.input = vehicle_.feasibleInput(measured_state, out.inputs.col(0));
  plan_states_ = out.states;
  plan_inputs_ = out.inputs;
  has_plan_ = true;
  return out;
}

}  // namespace dnmpc
