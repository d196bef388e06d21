#include "common/nmpc/terms/crowd_flight.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "common/nmpc/terms/line_reference.h"
#include "common/world/route.h"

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

// The agent's waypoints from `from` to `goal`: the straight line, or the route round the
// obstacles (in the horizontal plane; a 3D route's altitude goes linearly with its length).
std::vector<Eigen::VectorXd> route(const Eigen::VectorXd& from, const Eigen::VectorXd& goal,
                                   const CrowdSettings& settings) {
  if (settings.controller.obstacles.empty() || settings.route_clearance_m < 0.0) return {from, goal};
  const std::vector<Eigen::Vector2d> planar = routeAround(
      settings.controller.obstacles, from.head<2>(), goal.head<2>(), settings.route_clearance_m);
  double total = 0.0;
  for (std::size_t i = 1; i < planar.size(); ++i) total += (planar[i] - planar[i - 1]).norm();
  std::vector<Eigen::VectorXd> waypoints;
  double so_far = 0.0;
  for (std::size_t i = 0; i < planar.size(); ++i) {
    if (i > 0) so_far += (planar[i] - planar[i - 1]).norm();
    Eigen::VectorXd w = from;
    w.head<2>() = planar[i];
    if (from.size() == 3) {
      const double t = total > 1e-12 ? so_far / total : 1.0;
      w(2) = from(2) + t * (goal(2) - from(2));
    }
    waypoints.push_back(w);
  }
  waypoints.front() = from;
  waypoints.back() = goal;
  return waypoints;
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
  std::vector<std::vector<Eigen::VectorXd>> routes;  // each agent's waypoints
  std::vector<int> legs(static_cast<std::size_t>(count), 0);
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
    routes.push_back(route(froms.back(), a.goal, settings));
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
  const auto judgeWorld = [&]() {
    for (int i = 0; i < count; ++i) {
      const Eigen::VectorXd p = models[i]->position(states[i]);
      for (const Obstacle& o : settings.controller.obstacles) {
        const double d = signedDistance(o, p);
        result.min_obstacle_distance_m = std::min(result.min_obstacle_distance_m, d);
        if (d < 0.0) ++result.obstacle_intrusions;
      }
      if (settings.controller.area.bounded()) {
        const double d = areaDistance(settings.controller.area, p);
        result.min_area_distance_m = std::min(result.min_area_distance_m, d);
        if (d < 0.0) ++result.area_exits;
      }
    }
  };
  result.min_separation_m = separation();
  judgeWorld();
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
          pathReference(*models[i], routes[i], speed, states[i], n, &legs[i]);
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
    judgeWorld();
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

std::vector<Obstacle> randomObstacles(const Vehicle& vehicle, const std::vector<CrowdAgent>& agents,
                                      int count, double radius_m, double clearance_m,
                                      unsigned seed) {
  std::vector<Obstacle> obstacles;
  if (count <= 0) return obstacles;
  const bool three_d = vehicle.positionDimension() == 3;
  const double centre_z = three_d ? radius_m + 1.0 : 0.0;
  std::mt19937 rng(seed ^ 0x5bd1e995u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double size_scale = radius_m / std::sqrt(static_cast<double>(count));
  const auto clearOfAgents = [&](const Obstacle& o) {
    for (const CrowdAgent& a : agents) {
      if (signedDistance(o, vehicle.position(a.start)) < clearance_m ||
          signedDistance(o, a.goal) < clearance_m) {
        return false;
      }
    }
    return true;
  };
  // The gap between two footprints: overlapping (an edge of one's polygon through the other's,
  // discs as their circumscribed polygons) is -1; else the smallest distance of a corner of
  // one from the other, which for two convex polygons is their distance (a closest pair always
  // has a corner) and for discs is within the circumscribed polygon's 2 % of the radius.
  const auto gapBetween = [](const Obstacle& a, const Obstacle& b) {
    const std::vector<Eigen::Vector2d> pa = inflatedFootprint(a, 0.0);
    const std::vector<Eigen::Vector2d> pb = inflatedFootprint(b, 0.0);
    for (std::size_t i = 0; i < pa.size(); ++i) {
      if (segmentEntersPolygon(pa[i], pa[(i + 1) % pa.size()], pb)) return -1.0;
    }
    for (std::size_t i = 0; i < pb.size(); ++i) {
      if (segmentEntersPolygon(pb[i], pb[(i + 1) % pb.size()], pa)) return -1.0;
    }
    double gap = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : pa) gap = std::min(gap, signedDistance(b, Eigen::VectorXd(p)));
    for (const Eigen::Vector2d& p : pb) gap = std::min(gap, signedDistance(a, Eigen::VectorXd(p)));
    return gap;
  };
  for (int attempt = 0; static_cast<int>(obstacles.size()) < count; ++attempt) {
    if (attempt > 100000) {
      throw std::invalid_argument("randomObstacles: cannot place " + std::to_string(count) +
                                  " obstacles " + std::to_string(clearance_m) +
                                  " m clear of the agents and of each other in radius " +
                                  std::to_string(radius_m) + " m");
    }
    const double place_angle = 2.0 * M_PI * unit(rng);
    const double place_radius = 0.8 * radius_m * std::sqrt(unit(rng));
    const Eigen::Vector2d centre(place_radius * std::cos(place_angle),
                                 place_radius * std::sin(place_angle));
    const double size = size_scale * (0.2 + 0.3 * unit(rng));
    Obstacle o;
    if (obstacles.size() % 2 == 0) {
      o = Obstacle::disc(centre, size);
    } else {
      const int corners = 3 + static_cast<int>(unit(rng) * 4.0);
      const double turn = 2.0 * M_PI * unit(rng);
      std::vector<Eigen::Vector2d> points;
      for (int c = 0; c < corners; ++c) {
        const double a = turn + 2.0 * M_PI * (c + 0.3 * unit(rng)) / corners;
        points.push_back(centre + size * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
      o = Obstacle::polygon(points);
      if (!obstacleProblem(o).empty()) continue;
    }
    if (three_d) {
      o.floor_m = 0.0;
      o.ceiling_m = centre_z + radius_m * (unit(rng) - 0.3);
    }
    if (!clearOfAgents(o)) continue;
    bool apart = true;
    for (const Obstacle& other : obstacles) apart = apart && gapBetween(o, other) >= clearance_m;
    if (apart) obstacles.push_back(o);
  }
  return obstacles;
}

}  // namespace dnmpc
