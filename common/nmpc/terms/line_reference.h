// The reference along a straight leg for any model: from the point of the leg nearest to the
// vehicle, at cruise speed towards the leg's end, then holding there (the model's cruise at
// speed 0). Generated crossings and the model benchmark fly it.
#pragma once

#include "common/nmpc/terms/model_controller.h"

namespace dnmpc {

// Reference states and inputs of N steps for a vehicle at `state` flying from `from` to `to`
// (positions, the model's dimension) at speed_mps > 0.
ModelReference lineReference(const Vehicle& vehicle, const Eigen::VectorXd& from,
                             const Eigen::VectorXd& to, double speed_mps,
                             const Eigen::VectorXd& state, int horizon_steps);

}  // namespace dnmpc
