// A differential-drive ground robot as a unicycle: state (x_m, y_m, theta_rad, v_mps), inputs
// (a_mps2, omega_radps), with the limits of a small lab robot. The velocity is always along
// the heading: no sideways motion, in the plan and in the plant.
//   x' = v cos(theta),  y' = v sin(theta),  theta' = omega,  v' = a
#pragma once

#include <cmath>

#include "common/vehicle/autodiff_vehicle.h"

namespace dnmpc {

struct UnicycleDynamics {
  static constexpr int kStates = 4;
  static constexpr int kInputs = 2;
  static constexpr int kPathConstraints = 0;
  enum State : int { kX = 0, kY = 1, kTheta = 2, kSpeed = 3 };
  enum Input : int { kAcceleration = 0, kYawRate = 1 };

  template <typename S>
  Eigen::Matrix<S, kStates, 1> derivative(const Eigen::Matrix<S, kStates, 1>& x,
                                          const Eigen::Matrix<S, kInputs, 1>& u) const {
    using std::cos;
    using std::sin;
    Eigen::Matrix<S, kStates, 1> xdot;
    xdot(kX) = x(kSpeed) * cos(x(kTheta));
    xdot(kY) = x(kSpeed) * sin(x(kTheta));
    xdot(kTheta) = u(kYawRate);
    xdot(kSpeed) = u(kAcceleration);
    return xdot;
  }
};

class Unicycle final : public AutodiffVehicle<UnicycleDynamics> {
 public:
  // The model's parameter table (keys, units, defaults, ranges).
  static std::vector<ParameterSpec> parameterSpecs();
  static const VehicleDescription& staticDescription();

  Unicycle(const ParameterValues& parameters, double sample_time_s);

  const VehicleDescription& description() const override { return staticDescription(); }
  const ParameterValues& parameters() const override { return parameters_; }
  Vector velocity(ConstRef x) const override;
  double heading(ConstRef x) const override { return x(UnicycleDynamics::kTheta); }
  const BoxBounds& stateBounds() const override { return state_bounds_; }
  const BoxBounds& inputBounds() const override { return input_bounds_; }
  Cruise cruise(ConstRef position, double heading_rad, double speed_mps) const override;

 private:
  ParameterValues parameters_;
  BoxBounds state_bounds_;
  BoxBounds input_bounds_;
};

}  // namespace dnmpc
