#include "examples/driver/vehicle_io.h"

#include <algorithm>
#include <cmath>

namespace dnmpc_driver {
namespace {

// The project's default hovercraft (common/core/vehicle_model.h: VehicleParameters).
constexpr double kMassKg = 1.0;
constexpr double kYawInertiaKgm2 = 0.05;
constexpr double kLinearDampingNspm = 0.3;
constexpr double kYawDampingNmsprad = 0.2;
constexpr double kThrusterArmM = 0.1;

enum : int { kX = 0, kVx = 1, kY = 2, kVy = 3, kTheta = 4, kOmega = 5 };

VehicleStateValues dynamics(const VehicleStateValues& x, double right_n, double left_n) {
  const double thrust = right_n + left_n;
  const double torque = (right_n - left_n) * kThrusterArmM;
  VehicleStateValues xdot;
  xdot[kX] = x[kVx];
  xdot[kVx] = (-kLinearDampingNspm * x[kVx] + thrust * std::cos(x[kTheta])) / kMassKg;
  xdot[kY] = x[kVy];
  xdot[kVy] = (-kLinearDampingNspm * x[kVy] + thrust * std::sin(x[kTheta])) / kMassKg;
  xdot[kTheta] = x[kOmega];
  xdot[kOmega] = (-kYawDampingNmsprad * x[kOmega] + torque) / kYawInertiaKgm2;
  return xdot;
}

// x + a * k, element by element.
VehicleStateValues plus(const VehicleStateValues& x, double a, const VehicleStateValues& k) {
  VehicleStateValues out;
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] + a * k[i];
  return out;
}

VehicleStateValues rk4(const VehicleStateValues& x, double right_n, double left_n, double h) {
  const VehicleStateValues k1 = dynamics(x, right_n, left_n);
  const VehicleStateValues k2 = dynamics(plus(x, 0.5 * h, k1), right_n, left_n);
  const VehicleStateValues k3 = dynamics(plus(x, 0.5 * h, k2), right_n, left_n);
  const VehicleStateValues k4 = dynamics(plus(x, h, k3), right_n, left_n);
  VehicleStateValues out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    out[i] = x[i] + (h / 6.0) * (((k1[i] + 2.0 * k2[i]) + 2.0 * k3[i]) + k4[i]);
  }
  return out;
}

}  // namespace

StandInPlant::StandInPlant(const VehicleStateValues& initial_state, std::int64_t sample_time_ns)
    : state_(initial_state), sample_time_ns_(sample_time_ns) {}

void StandInPlant::advanceTo(std::int64_t t_ns) {
  while (time_ns_ < t_ns) {
    const std::int64_t step_ns = std::min(t_ns - time_ns_, sample_time_ns_);
    state_ = rk4(state_, right_n_, left_n_, static_cast<double>(step_ns) / 1e9);
    time_ns_ += step_ns;
  }
}

VehicleStateValues StandInPlant::readSensors(std::int64_t t_ns) {
  advanceTo(t_ns);
  return state_;
}

void StandInPlant::applyThrust(std::int64_t t_ns, double right_thrust_n, double left_thrust_n) {
  advanceTo(t_ns);
  right_n_ = right_thrust_n;
  left_n_ = left_thrust_n;
}

}  // namespace dnmpc_driver
