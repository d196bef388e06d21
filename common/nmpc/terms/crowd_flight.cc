#include "common/nmpc/terms/crowd_flight.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "common/nmpc/terms/line_reference.h"

namespace dnmpc {
namespace {

// How far u lies outside the model's input boxes and path rows at x.
double inputViolation(const Vehicle& vehicle, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const BoxBounds& box = vehicle.inputBounds();
  double worst = std::max((box.lower - u).maxCoeff(), (u - box.upper).maxCoeff());
  if (vehicle.pathConstraintCount() > 0) {
    Eigen::MatrixXd jacobian;
    const Eigen::VectorXd c = vehicle.pathConstraints(x, u, &jacobian);
    const BoxBounds& rows = vehicle.pathConstraintBounds();
    for (int i = 0; i < c.size(); ++i) {
      if (jacobian.row(i).tail(vehicle.inputSize()).isZero(0.0)) continue;  // state rows
      const double scale = 1.0 + std::max(std::abs(rows.lower(i)) < 1e19 ? std::abs(rows.lower(i)) : 0.0,
                                           std::abs(rows.upper(i)) < 1e19 ? std::abs(rows.upper(i)) : 0.0);
      worst = std::max(worst, (rows.lower(i) - c(i)) / scale);
      worst = std::max(worst, (c(i) - rows.upper(i)) / scale);
    }
  }
  return std::max(0.0, worst);
}

}  // namespace

CrowdResult flyCrowd(const Vehicle& vehicle, const std::vector<CrowdAgent>& agents,
                     const CrowdSettings& settings, const SolverFactory& make_solver) {
  const int count = static_cast<int>(agents.size());
  const int n = settings.controller.horizon_steps;
  std::vector<const Vehicle*> models;
  for (const CrowdAgent& a : agents) {
    const Vehicle* model = a.vehicle != nullptr ? a.vehicle : &vehicle;
    if (model->positionDimension() != vehicle.positionDimension() ||
        model->sampleTime() != vehicle.sampleTime()) {
      throw std::invalid_argument("flyCrowd: every model must share the position's dimension (" +
                                  std::to_string(vehicle.positionDimension()) +
                                  ") and the sample time");
    }
    models.push_back(model);
  }
  std::vector<std::unique_ptr<NlpSolver>> solvers;
  std::vector<std::unique_ptr<ModelController>> controllers;
  std::vector<Eigen::VectorXd> states, froms;
  std::vector<Eigen::MatrixXd> plans(count);  // planned positions, d x (N + 1)
  CrowdResult result;
  for (int i = 0; i < count; ++i) {
    const CrowdAgent& a = agents[static_cast<std::size_t>(i)];
    solvers.push_back(make_solver());
    controllers.push_back(
        std::make_unique<ModelController>(*models[i], settings.controller, *solvers.back()));
    states.push_back(a.start);
    froms.push_back(models[i]->position(a.start));
    result.trajectories.push_back(a.start);
  }
  const int d = vehicle.positionDimension();
  const auto positionsOf = [&](int i, const Eigen::MatrixXd& planned_states) {
    Eigen::MatrixXd p(d, planned_states.cols());
    for (Eigen::Index k = 0; k < planned_states.cols(); ++k) {
      p.col(k) = models[i]->position(planned_states.col(k));
    }
    return p;
  };
  for (int i = 0; i < count; ++i) {  // before the first plans: each stays where it is
    plans[i] = models[i]->position(states[i]).replicate(1, n + 1);
  }
  const auto separation = [&]() {
    double closest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i)
      for (int j = i + 1; j < count; ++j)
        closest = std::min(closest,
                           (models[i]->position(states[i]) - models[j]->position(states[j])).norm());
    return closest;
  };
  result.min_separation_m = separation();
  result.steps = static_cast<int>(std::lround(settings.duration_s / vehicle.sampleTime()));
  for (int step = 0; step < result.steps; ++step) {
    std::vector<Eigen::MatrixXd> next_plans(count);
    std::vector<Eigen::VectorXd> inputs(count);
    for (int i = 0; i < count; ++i) {
      // The neighbours' plans of the step before, at this step's times: shifted by one.
      std::vector<Eigen::MatrixXd> neighbours;
      for (int j = 0; j < count; ++j) {
        if (j == i) continue;
        Eigen::MatrixXd q(d, n + 1);
        q.leftCols(n) = plans[j].rightCols(n);
        q.col(n) = plans[j].col(n);
        neighbours.push_back(q);
      }
      const double speed = agents[i].cruise_speed_mps > 0.0 ? agents[i].cruise_speed_mps
                                                            : settings.cruise_speed_mps;
      const ModelReference reference =
          lineReference(*models[i], froms[i], agents[i].goal, speed, states[i], n);
      const ModelStep s = controllers[i]->step(states[i], reference, neighbours);
      result.solve_times_s.push_back(s.result.solve_time_s);
      if (s.fallback) ++result.fallbacks;
      result.max_input_violation = std::max(result.max_input_violation,
                                            inputViolation(*models[i], states[i], s.inputs.col(0)));
      next_plans[i] = positionsOf(i, s.states);
      inputs[i] = s.input;
    }
    for (int i = 0; i < count; ++i) {
      const Vehicle& model = *models[i];
      Eigen::VectorXd next = model.step(states[i], inputs[i]);
      // The plant's own state limits (a wheel's top speed): what a real robot would do.
      next = next.cwiseMax(model.stateBounds().lower).cwiseMin(model.stateBounds().upper);
      states[i] = next;
      Eigen::MatrixXd& t = result.trajectories[i];
      t.conservativeResize(Eigen::NoChange, t.cols() + 1);
      t.col(t.cols() - 1) = next;
    }
    plans = next_plans;
    result.min_separation_m = std::min(result.min_separation_m, separation());
  }
  for (int i = 0; i < count; ++i) {
    if ((models[i]->position(states[i]) - agents[i].goal).norm() <= settings.goal_tolerance_m) {
      ++result.arrived;
    }
  }
  return result;
}

std::vector<CrowdAgent> randomCrossing(const Vehicle& vehicle, int count, double radius_m,
                                       double spacing_m, unsigned seed) {
  const int d = vehicle.positionDimension();
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<Eigen::VectorXd> places;
  Eigen::VectorXd centre = Eigen::VectorXd::Zero(d);
  if (d == 3) centre(2) = radius_m + 1.0;  // the sphere stays above the ground
  for (int attempt = 0; static_cast<int>(places.size()) < count; ++attempt) {
    if (attempt > 100000) {
      throw std::invalid_argument("randomCrossing: cannot place " + std::to_string(count) +
                                  " agents " + std::to_string(spacing_m) + " m apart on radius " +
                                  std::to_string(radius_m) + " m");
    }
    Eigen::VectorXd direction(d);
    if (d == 2) {
      const double a = angle(rng);
      direction << std::cos(a), std::sin(a);
    } else {
      for (int i = 0; i < d; ++i) direction(i) = normal(rng);
      direction.normalize();
    }
    const Eigen::VectorXd p = centre + radius_m * direction;
    const Eigen::VectorXd goal = centre - radius_m * direction;
    bool free = true;
    for (const Eigen::VectorXd& q : places) {
      // Starts apart, and goals apart (the goals are the starts mirrored).
      free = free && (p - q).norm() >= spacing_m && (goal - q).norm() >= spacing_m;
    }
    if (free) places.push_back(p);
  }
  std::vector<CrowdAgent> agents;
  for (const Eigen::VectorXd& p : places) {
    const Eigen::VectorXd goal = 2.0 * centre - p;
    const Eigen::VectorXd towards = goal - p;
    const double heading = std::atan2(towards(1), towards(0));
    agents.push_back({vehicle.cruise(p, heading, 0.0).state, goal});
  }
  return agents;
}

}  // namespace dnmpc
