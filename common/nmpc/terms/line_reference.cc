#include "common/nmpc/terms/line_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dnmpc {

ModelReference lineReference(const Vehicle& vehicle, const Eigen::VectorXd& from,
                             const Eigen::VectorXd& to, double speed_mps,
                             const Eigen::VectorXd& state, int horizon_steps) {
  int leg = 0;
  return pathReference(vehicle, {from, to}, speed_mps, state, horizon_steps, &leg);
}

ModelReference pathReference(const Vehicle& vehicle, const std::vector<Eigen::VectorXd>& waypoints,
                             double speed_mps, const Eigen::VectorXd& state, int horizon_steps,
                             int* leg) {
  const int d = vehicle.positionDimension();
  bool sound = waypoints.size() >= 2 && speed_mps > 0.0 && leg != nullptr;
  for (const Eigen::VectorXd& w : waypoints) sound = sound && w.size() == d && w.allFinite();
  if (!sound) {
    throw std::invalid_argument(
        "pathReference: at least 2 finite waypoints of the model's dimension and a speed > 0");
  }
  const int legs = static_cast<int>(waypoints.size()) - 1;
  const auto directionOf = [&](int i) {
    const Eigen::VectorXd step = waypoints[i + 1] - waypoints[i];
    const double length = step.norm();
    return length > 1e-12 ? Eigen::VectorXd(step / length) : Eigen::VectorXd::Unit(d, 0);
  };
  const Eigen::VectorXd position = vehicle.position(state);
  const double step_travel = speed_mps * vehicle.sampleTime();
  *leg = std::clamp(*leg, 0, legs - 1);
  double along = 0.0;
  for (;;) {
    const double length = (waypoints[*leg + 1] - waypoints[*leg]).norm();
    along = std::clamp((position - waypoints[*leg]).dot(directionOf(*leg)), 0.0, length);
    if (*leg + 1 >= legs || along < length - step_travel) break;
    ++*leg;
  }
  // Each leg's heading, taken to the turn of the vehicle's own (a heading state accumulates
  // whole turns; the cost must not ask for one back), then leg to leg by the shorter turn.
  double heading = 0.0;
  const auto headingOf = [&](int i, double near) {
    const Eigen::VectorXd direction = directionOf(i);
    const double leg_heading = std::atan2(direction(1), direction(0));
    return leg_heading + 2.0 * M_PI * std::round((near - leg_heading) / (2.0 * M_PI));
  };
  heading = headingOf(*leg, vehicle.heading(state));
  ModelReference reference{Eigen::MatrixXd(vehicle.stateSize(), horizon_steps + 1),
                           Eigen::MatrixXd(vehicle.inputSize(), horizon_steps)};
  int sample_leg = *leg;
  double leg_start = 0.0;  // arc length at the start of sample_leg, from the current leg's start
  for (int k = 0; k <= horizon_steps; ++k) {
    const double s = along + speed_mps * vehicle.sampleTime() * k;
    double length = (waypoints[sample_leg + 1] - waypoints[sample_leg]).norm();
    while (sample_leg + 1 < legs && s - leg_start >= length) {
      leg_start += length;
      ++sample_leg;
      heading = headingOf(sample_leg, heading);
      length = (waypoints[sample_leg + 1] - waypoints[sample_leg]).norm();
    }
    const bool arrived = sample_leg + 1 == legs && s - leg_start >= length;
    const Cruise c = vehicle.cruise(
        waypoints[sample_leg] + std::min(s - leg_start, length) * directionOf(sample_leg), heading,
        arrived ? 0.0 : speed_mps);
    reference.states.col(k) = c.state;
    if (k < horizon_steps) reference.inputs.col(k) = c.input;
  }
  return reference;
}

}  // namespace dnmpc
