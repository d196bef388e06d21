#include "common/nmpc/terms/line_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dnmpc {

ModelReference lineReference(const Vehicle& vehicle, const Eigen::VectorXd& from,
                             const Eigen::VectorXd& to, double speed_mps,
                             const Eigen::VectorXd& state, int horizon_steps) {
  const int d = vehicle.positionDimension();
  if (from.size() != d || to.size() != d || !(speed_mps > 0.0)) {
    throw std::invalid_argument("lineReference: positions of the model's dimension and a speed > 0");
  }
  const Eigen::VectorXd leg = to - from;
  const double length = leg.norm();
  const Eigen::VectorXd direction =
      length > 1e-12 ? Eigen::VectorXd(leg / length) : Eigen::VectorXd::Unit(d, 0);
  // The leg's heading, taken to the turn of the vehicle's own (a heading state accumulates
  // whole turns; the cost must not ask for one back).
  const double leg_heading = std::atan2(direction(1), direction(0));
  const double heading =
      leg_heading + 2.0 * M_PI * std::round((vehicle.heading(state) - leg_heading) / (2.0 * M_PI));
  const double along = std::clamp((vehicle.position(state) - from).dot(direction), 0.0, length);
  ModelReference reference{Eigen::MatrixXd(vehicle.stateSize(), horizon_steps + 1),
                           Eigen::MatrixXd(vehicle.inputSize(), horizon_steps)};
  for (int k = 0; k <= horizon_steps; ++k) {
    const double s = along + speed_mps * vehicle.sampleTime() * k;
    const bool arrived = s >= length;
    const Cruise c = vehicle.cruise(from + std::min(s, length) * direction, heading,
                                    arrived ? 0.0 : speed_mps);
    reference.states.col(k) = c.state;
    if (k < horizon_steps) reference.inputs.col(k) = c.input;
  }
  return reference;
}

}  // namespace dnmpc
