// The reference along a straight leg for any model: from the point of the leg nearest to the
// vehicle, at cruise speed towards the leg's end, then holding there (the model's cruise at
// speed 0). Generated crossings and the model benchmark fly it.
#pragma once

#include <vector>

#include "common/nmpc/terms/model_controller.h"

namespace dnmpc {

// Reference states and inputs of N steps for a vehicle at `state` flying from `from` to `to`
// (positions, the model's dimension) at speed_mps > 0.
ModelReference lineReference(const Vehicle& vehicle, const Eigen::VectorXd& from,
                             const Eigen::VectorXd& to, double speed_mps,
                             const Eigen::VectorXd& state, int horizon_steps);

// The same along a polyline of waypoints (at least 2, the model's dimension): from the point of
// the current leg nearest to the vehicle, at cruise speed along the legs, each sample with its
// leg's heading, holding at the last waypoint. *leg is the current leg (0 at the start); it
// moves on when the vehicle's projection comes within one step's travel of the leg's end and
// never back. A 2-point path gives lineReference's reference exactly.
ModelReference pathReference(const Vehicle& vehicle, const std::vector<Eigen::VectorXd>& waypoints,
                             double speed_mps, const Eigen::VectorXd& state, int horizon_steps,
                             int* leg);

}  // namespace dnmpc
