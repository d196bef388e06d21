// A car-like robot as a kinematic bicycle: state (x_m, y_m, theta_rad, v_mps), inputs
// (a_mps2, curvature_1pm), the curvature of the rear axle's path, |kappa| <= tan(max_steer) / L.
//   x' = v cos(theta),  y' = v sin(theta),  theta' = v kappa,  v' = a
// Unlike the unicycle it cannot turn on the spot: its yaw rate is its speed times the
// curvature. (The worked example of docs/extending.md.)
#pragma once

#include <cmath>

#include "common/vehicle/autodiff_vehicle.h"

namespace dnmpc {

struct BicycleDynamics {
  static constexpr int kStates = 4;
  static constexpr int kInputs = 2;
  static constexpr int kPathConstraints = 0;

  template <typename S>
  Eigen::Matrix<S, kStates, 1> derivative(const Eigen::Matrix<S, kStates, 1>& x,
                                          const Eigen::Matrix<S, kInputs, 1>& u) const {
    using std::cos;
    using std::sin;
    Eigen::Matrix<S, kStates, 1> xdot;
    xdot(0) = x(3) * cos(x(2));
    xdot(1) = x(3) * sin(x(2));
    xdot(2) = x(3) * u(1);
    xdot(3) = u(0);
    return xdot;
  }
};

class Bicycle final : public AutodiffVehicle<BicycleDynamics> {
 public:
  static std::vector<ParameterSpec> parameterSpecs();
  static const VehicleDescription& staticDescription();

  Bicycle(const ParameterValues& parameters, double sample_time_s);

  const VehicleDescription& description() const override { return staticDescription(); }
  const ParameterValues& parameters() const override { return parameters_; }
  Vector velocity(ConstRef x) const override {
    return Eigen::Vector2d(x(3) * std::cos(x(2)), x(3) * std::sin(x(2)));
  }
  double heading(ConstRef x) const override { return x(2); }
  const BoxBounds& stateBounds() const override { return state_bounds_; }
  const BoxBounds& inputBounds() const override { return input_bounds_; }
  Cruise cruise(ConstRef position, double heading_rad, double speed_mps) const override {
    Cruise c{Vector::Zero(kStates), Vector::Zero(kInputs)};
    c.state << position(0), position(1), heading_rad, speed_mps;
    return c;
  }

 private:
  ParameterValues parameters_;
  BoxBounds state_bounds_;
  BoxBounds input_bounds_;
};

}  // namespace dnmpc
