// A multirotor as a 3D point mass with linear drag: state (x_m, y_m, z_m, vx_mps, vy_mps,
// vz_mps), input the commanded acceleration a = f - g e_z (ax, ay, az), f the thrust per mass:
//   p' = v,  v' = a - drag v.
// The thrust f = a + g e_z is limited by a tilt cone (angle from vertical <= max_tilt_rad) and
// a range min_thrust <= |f| <= max_thrust; the speed |v| <= max_speed_mps. These are path
// constraints (quadratic, smooth); f_z >= 0 is a box on a_z.
#pragma once

#include "common/vehicle/autodiff_vehicle.h"

namespace dnmpc {

struct MultirotorDynamics {
  static constexpr int kStates = 6;
  static constexpr int kInputs = 3;
  static constexpr int kPathConstraints = 3;
  enum State : int { kX = 0, kY = 1, kZ = 2, kVx = 3, kVy = 4, kVz = 5 };
  enum Path : int { kTiltCone = 0, kThrustSquared = 1, kSpeedSquared = 2 };

  double drag_per_s = 0.3;
  double gravity_mps2 = 9.81;
  double tan_tilt = 0.5;

  template <typename S>
  Eigen::Matrix<S, kStates, 1> derivative(const Eigen::Matrix<S, kStates, 1>& x,
                                          const Eigen::Matrix<S, kInputs, 1>& u) const {
    Eigen::Matrix<S, kStates, 1> xdot;
    for (int i = 0; i < 3; ++i) {
      xdot(kX + i) = x(kVx + i);
      xdot(kVx + i) = u(i) - drag_per_s * x(kVx + i);
    }
    return xdot;
  }

  // (f_x^2 + f_y^2 - tan^2(tilt) f_z^2, |f|^2, |v|^2) with f = u + g e_z.
  template <typename S>
  Eigen::Matrix<S, kPathConstraints, 1> path(const Eigen::Matrix<S, kStates, 1>& x,
                                             const Eigen::Matrix<S, kInputs, 1>& u) const {
    const S fz = u(2) + gravity_mps2;
    const S horizontal = u(0) * u(0) + u(1) * u(1);
    Eigen::Matrix<S, kPathConstraints, 1> c;
    c(kTiltCone) = horizontal - (tan_tilt * tan_tilt) * (fz * fz);
    c(kThrustSquared) = horizontal + fz * fz;
    c(kSpeedSquared) = x(kVx) * x(kVx) + x(kVy) * x(kVy) + x(kVz) * x(kVz);
    return c;
  }
};

class Multirotor3d final : public AutodiffVehicle<MultirotorDynamics> {
 public:
  static std::vector<ParameterSpec> parameterSpecs();
  static const VehicleDescription& staticDescription();

  // Throws VehicleModelError unless hovering is feasible (min_thrust < gravity < max_thrust).
  Multirotor3d(const ParameterValues& parameters, double sample_time_s);

  const VehicleDescription& description() const override { return staticDescription(); }
  const ParameterValues& parameters() const override { return parameters_; }
  Vector velocity(ConstRef x) const override { return x.segment<3>(MultirotorDynamics::kVx); }
  // The direction of horizontal travel; 0 while (nearly) hovering.
  double heading(ConstRef x) const override;
  const BoxBounds& stateBounds() const override { return state_bounds_; }
  const BoxBounds& inputBounds() const override { return input_bounds_; }
  const BoxBounds& pathConstraintBounds() const override { return path_bounds_; }
  Cruise cruise(ConstRef position, double heading_rad, double speed_mps) const override;
  // Keeps f_z >= 0, pulls the thrust into the tilt cone (horizontal part scaled down) and then
  // its magnitude into [min_thrust, max_thrust] (scaled along f).
  Vector feasibleInput(ConstRef x, ConstRef u) const override;

 private:
  static MultirotorDynamics dynamicsOf(const ParameterValues& parameters);

  ParameterValues parameters_;
  BoxBounds state_bounds_;
  BoxBounds input_bounds_;
  BoxBounds path_bounds_;
};

}  // namespace dnmpc
