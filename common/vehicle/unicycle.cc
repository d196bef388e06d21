#include "common/vehicle/unicycle.h"

#include <limits>

namespace dnmpc {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

std::vector<ParameterSpec> Unicycle::parameterSpecs() {
  return {
      {"max_speed_mps", "m/s", 0.5, 0.0, true, 5.0, "top forward speed"},
      {"max_reverse_speed_mps", "m/s", 0.0, 0.0, false, 5.0,
       "top backward speed (0: never reverses)"},
      {"max_acceleration_mps2", "m/s^2", 0.5, 0.0, true, 20.0,
       "|a|: linear acceleration and braking"},
      {"max_yaw_rate_radps", "rad/s", 1.5, 0.0, true, 20.0, "|omega|: turn rate"},
  };
}

const VehicleDescription& Unicycle::staticDescription() {
  static const VehicleDescription description{
      "unicycle",
      "differential-drive ground robot (unicycle kinematics, no sideways motion)",
      {{"x_m", "m", "position east"},
       {"y_m", "m", "position north"},
       {"theta_rad", "rad", "heading, counter-clockwise from x"},
       {"v_mps", "m/s", "forward speed along the heading"}},
      {{"a_mps2", "m/s^2", "forward acceleration"}, {"omega_radps", "rad/s", "yaw rate"}},
      {UnicycleDynamics::kX, UnicycleDynamics::kY}};
  return description;
}

Unicycle::Unicycle(const ParameterValues& parameters, double sample_time_s)
    : AutodiffVehicle<UnicycleDynamics>(UnicycleDynamics{}, sample_time_s),
      parameters_(parameters) {
  state_bounds_.lower = Vector::Constant(kStates, -kInf);
  state_bounds_.upper = Vector::Constant(kStates, kInf);
  state_bounds_.lower(UnicycleDynamics::kSpeed) = -parameters_.get("max_reverse_speed_mps");
  state_bounds_.upper(UnicycleDynamics::kSpeed) = parameters_.get("max_speed_mps");
  const double a = parameters_.get("max_acceleration_mps2");
  const double omega = parameters_.get("max_yaw_rate_radps");
  input_bounds_.lower = Vector(kInputs);
  input_bounds_.upper = Vector(kInputs);
  input_bounds_.lower << -a, -omega;
  input_bounds_.upper << a, omega;
}

Vehicle::Vector Unicycle::velocity(ConstRef x) const {
  const double v = x(UnicycleDynamics::kSpeed);
  const double theta = x(UnicycleDynamics::kTheta);
  return Eigen::Vector2d(v * std::cos(theta), v * std::sin(theta));
}

Cruise Unicycle::cruise(ConstRef position, double heading_rad, double speed_mps) const {
  Cruise c{Vector::Zero(kStates), Vector::Zero(kInputs)};
  c.state << position(0), position(1), heading_rad, speed_mps;
  return c;
}

}  // namespace dnmpc
