#include "common/vehicle/bicycle.h"

#include <limits>

namespace dnmpc {

std::vector<ParameterSpec> Bicycle::parameterSpecs() {
  return {
      {"wheelbase_m", "m", 0.3, 0.0, true, 10.0, "L, axle to axle"},
      {"max_steer_rad", "rad", 0.5, 0.0, true, 1.2, "largest steering angle"},
      {"max_speed_mps", "m/s", 1.0, 0.0, true, 30.0, "top forward speed"},
      {"max_acceleration_mps2", "m/s^2", 1.0, 0.0, true, 20.0, "|a|"},
  };
}

const VehicleDescription& Bicycle::staticDescription() {
  static const VehicleDescription description{
      "bicycle",
      "car-like robot (kinematic bicycle, curvature input, cannot turn on the spot)",
      {{"x_m", "m", "rear axle east"},
       {"y_m", "m", "rear axle north"},
       {"theta_rad", "rad", "heading, counter-clockwise from x"},
       {"v_mps", "m/s", "forward speed"}},
      {{"a_mps2", "m/s^2", "forward acceleration"},
       {"curvature_1pm", "1/m", "curvature of the path, tan(steer) / wheelbase"}},
      {0, 1}};
  return description;
}

Bicycle::Bicycle(const ParameterValues& parameters, double sample_time_s)
    : AutodiffVehicle<BicycleDynamics>(BicycleDynamics{}, sample_time_s), parameters_(parameters) {
  const double inf = std::numeric_limits<double>::infinity();
  state_bounds_.lower = Vector::Constant(kStates, -inf);
  state_bounds_.upper = Vector::Constant(kStates, inf);
  state_bounds_.lower(3) = 0.0;  // forward only
  state_bounds_.upper(3) = parameters_.get("max_speed_mps");
  const double a = parameters_.get("max_acceleration_mps2");
  const double kappa = std::tan(parameters_.get("max_steer_rad")) / parameters_.get("wheelbase_m");
  input_bounds_.lower = Vector(kInputs);
  input_bounds_.upper = Vector(kInputs);
  input_bounds_.lower << -a, -kappa;
  input_bounds_.upper << a, kappa;
}

}  // namespace dnmpc
