// A crowd of one vehicle model flying in one process with the term-list controller: each agent
// re-plans every step and receives its neighbours' plans of the step before (shifted by one
// step, no codec and no network delay). What the model layer and the controller achieve on
// their own, for the model benchmark (dnmpc-bench model-crossing) and its tests.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "common/nmpc/terms/model_controller.h"

namespace dnmpc {

struct CrowdAgent {
  Eigen::VectorXd start;  // state
  Eigen::VectorXd goal;   // position
  const Vehicle* vehicle = nullptr;  // a mixed fleet: this agent's model (null: the crowd's)
  double cruise_speed_mps = 0.0;     // > 0: this agent's (else the settings')
};

struct CrowdSettings {
  double duration_s = 60.0;
  double cruise_speed_mps = 0.4;
  double min_separation_m = 0.4;  // R_min: what the run is judged by
  double goal_tolerance_m = 0.2;  // an agent within this of its goal at the end has arrived
  ModelControllerConfig controller;  // separation_radius_m > 0 for constraint mode
  // With obstacles (controller.obstacles): each agent's reference follows the shortest route
  // round the obstacles' footprints grown by this clearance (common/world/route.h; in 3D in
  // the horizontal plane, the altitude interpolated along the route) instead of the straight
  // line; < 0: the straight line, the MPC alone to find the way.
  double route_clearance_m = 0.3;
};

struct CrowdResult {
  double min_separation_m = 0.0;   // over every pair and step
  int steps = 0;
  int arrived = 0;                 // agents within goal_tolerance_m at the end
  int fallbacks = 0;               // steps whose solve did not converge
  std::vector<double> solve_times_s;
  double max_input_violation = 0.0;  // of the planned u_0 against the boxes and path rows
  // The world (settings.controller.obstacles, .area), over every agent and step: the smallest
  // signed distance from an obstacle (< 0: inside; +inf without obstacles) and the agent-steps
  // inside one; the smallest distance inside the area's boundary (< 0: outside) and the
  // agent-steps outside it.
  double min_obstacle_distance_m = std::numeric_limits<double>::infinity();
  int obstacle_intrusions = 0;
  double min_area_distance_m = std::numeric_limits<double>::infinity();
  int area_exits = 0;
  std::vector<Eigen::MatrixXd> trajectories;  // per agent: nx x (steps + 1)
};

using SolverFactory = std::function<std::unique_ptr<NlpSolver>()>;

// Every agent a `vehicle` unless it names its own; all models must share the position's
// dimension and the sample time (std::invalid_argument otherwise).
CrowdResult flyCrowd(const Vehicle& vehicle, const std::vector<CrowdAgent>& agents,
                     const CrowdSettings& settings, const SolverFactory& make_solver);

// `count` agents on a circle (2D) or a sphere (3D, about altitude `radius_m` + 1 m) of
// radius_m, starting at rest at random places no closer than spacing_m, each bound for the
// antipodal point: a crossing through the centre. Seeded; throws when the places cannot be
// drawn (too many agents for the spacing).
std::vector<CrowdAgent> randomCrossing(const Vehicle& vehicle, int count, double radius_m,
                                       double spacing_m, unsigned seed);

// `count` obstacles within 0.8 radius_m of the crossing's centre (in the plane): discs and convex polygons of 3 to
// 6 corners, radius 0.2-0.5 of radius_m / sqrt(count) (vertical prisms from the ground to a
// ceiling about the crossing's centre altitude for 3D models), each at least `clearance_m`
// from every agent's start and goal and from every other obstacle (so that agents can pass
// between any two). Seeded; throws when they cannot be placed.
std::vector<Obstacle> randomObstacles(const Vehicle& vehicle, const std::vector<CrowdAgent>& agents,
                                      int count, double radius_m, double clearance_m,
                                      unsigned seed);

}  // namespace dnmpc
