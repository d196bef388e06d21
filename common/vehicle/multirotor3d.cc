#include "common/vehicle/multirotor3d.h"

#include <cmath>
#include <limits>

namespace dnmpc {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

std::vector<ParameterSpec> Multirotor3d::parameterSpecs() {
  return {
      {"drag_per_s", "1/s", 0.3, 0.0, false, 10.0, "linear drag per unit mass"},
      {"gravity_mps2", "m/s^2", 9.81, 0.0, true, 30.0, "gravitational acceleration"},
      {"max_tilt_rad", "rad", 0.5, 0.0, true, 1.4, "largest angle of the thrust from vertical"},
      {"min_thrust_mps2", "m/s^2", 2.0, 0.0, false, 100.0, "smallest thrust per mass"},
      {"max_thrust_mps2", "m/s^2", 18.0, 0.0, true, 100.0, "largest thrust per mass"},
      {"max_speed_mps", "m/s", 3.0, 0.0, true, 50.0, "|v|: top speed in any direction"},
  };
}

const VehicleDescription& Multirotor3d::staticDescription() {
  static const VehicleDescription description{
      "multirotor3d",
      "multirotor as a 3D point mass with drag, commanded acceleration, tilt and thrust limits",
      {{"x_m", "m", "position east"},
       {"y_m", "m", "position north"},
       {"z_m", "m", "altitude"},
       {"vx_mps", "m/s", "velocity east"},
       {"vy_mps", "m/s", "velocity north"},
       {"vz_mps", "m/s", "climb rate"}},
      {{"ax_mps2", "m/s^2", "commanded acceleration east"},
       {"ay_mps2", "m/s^2", "commanded acceleration north"},
       {"az_mps2", "m/s^2", "commanded acceleration up (thrust per mass minus gravity)"}},
      {MultirotorDynamics::kX, MultirotorDynamics::kY, MultirotorDynamics::kZ}};
  return description;
}

MultirotorDynamics Multirotor3d::dynamicsOf(const ParameterValues& parameters) {
  MultirotorDynamics d;
  d.drag_per_s = parameters.get("drag_per_s");
  d.gravity_mps2 = parameters.get("gravity_mps2");
  d.tan_tilt = std::tan(parameters.get("max_tilt_rad"));
  return d;
}

Multirotor3d::Multirotor3d(const ParameterValues& parameters, double sample_time_s)
    : AutodiffVehicle<MultirotorDynamics>(dynamicsOf(parameters), sample_time_s),
      parameters_(parameters) {
  const double g = parameters_.get("gravity_mps2");
  const double f_min = parameters_.get("min_thrust_mps2");
  const double f_max = parameters_.get("max_thrust_mps2");
  if (!(f_min < g && g < f_max)) {
    throw VehicleModelError(
        "min_thrust_mps2, max_thrust_mps2: expected min_thrust_mps2 < gravity_mps2 < "
        "max_thrust_mps2 (so that the vehicle can hover), found " +
        std::to_string(f_min) + ", " + std::to_string(f_max) + " with gravity_mps2 " +
        std::to_string(g));
  }
  state_bounds_.lower = Vector::Constant(kStates, -kInf);
  state_bounds_.upper = Vector::Constant(kStates, kInf);
  input_bounds_.lower = Vector(kInputs);
  input_bounds_.upper = Vector(kInputs);
  input_bounds_.lower << -f_max, -f_max, -g;  // f_z >= 0
  input_bounds_.upper << f_max, f_max, f_max - g;
  const double v_max = parameters_.get("max_speed_mps");
  path_bounds_.lower = Vector(kPath);
  path_bounds_.upper = Vector(kPath);
  path_bounds_.lower << -kInf, f_min * f_min, -kInf;
  path_bounds_.upper << 0.0, f_max * f_max, v_max * v_max;
}

double Multirotor3d::heading(ConstRef x) const {
  const double vx = x(MultirotorDynamics::kVx);
  const double vy = x(MultirotorDynamics::kVy);
  if (vx * vx + vy * vy < 1e-6) return 0.0;
  return std::atan2(vy, vx);
}

Cruise Multirotor3d::cruise(ConstRef position, double heading_rad, double speed_mps) const {
  Cruise c{Vector::Zero(kStates), Vector::Zero(kInputs)};
  c.state.head<3>() = position.head<3>();
  c.state(MultirotorDynamics::kVx) = speed_mps * std::cos(heading_rad);
  c.state(MultirotorDynamics::kVy) = speed_mps * std::sin(heading_rad);
  // Level flight: the drag is balanced by the horizontal thrust.
  c.input.head<2>() = dynamics().drag_per_s * c.state.segment<2>(MultirotorDynamics::kVx);
  return c;
}

Vehicle::Vector Multirotor3d::feasibleInput(ConstRef, ConstRef u) const {
  const double g = dynamics().gravity_mps2;
  const double f_min = parameters_.get("min_thrust_mps2");
  const double f_max = parameters_.get("max_thrust_mps2");
  Eigen::Vector3d f(u(0), u(1), std::max(0.0, u(2) + g));
  bool changed = f(2) != u(2) + g;
  const double horizontal = f.head<2>().norm();
  const double cone = dynamics().tan_tilt * f(2);
  if (horizontal > cone) {
    f.head<2>() *= horizontal > 0.0 ? cone / horizontal : 0.0;
    changed = true;
  }
  const double norm = f.norm();
  if (norm > f_max) {
    f *= f_max / norm;
    changed = true;
  } else if (norm < f_min) {
    f = norm > 0.0 ? Eigen::Vector3d(f * (f_min / norm)) : Eigen::Vector3d(0.0, 0.0, f_min);
    changed = true;
  }
  if (!changed) return u;  // feasible as asked: applied unchanged, bit for bit
  f(2) -= g;
  return f;
}

}  // namespace dnmpc
