// The paper's hovercraft (core/vehicle_model.h, section V) behind the Vehicle interface, with
// its closed-form Jacobians (VehicleModel::step) and step Hessian (core/model_derivatives.h):
// the same arithmetic the agents' NMPC uses. The thrust and yaw-rate limits of the paper
// (|u| <= 6 N, |theta_dot| <= 1 rad/s) are its bounds.
#pragma once

#include "common/core/vehicle_model.h"
#include "common/vehicle/vehicle.h"

namespace dnmpc {

class Hovercraft final : public Vehicle {
 public:
  static std::vector<ParameterSpec> parameterSpecs();
  static const VehicleDescription& staticDescription();

  Hovercraft(const ParameterValues& parameters, double sample_time_s);

  const VehicleModel& model() const { return model_; }

  const VehicleDescription& description() const override { return staticDescription(); }
  const ParameterValues& parameters() const override { return parameters_; }
  Vector velocity(ConstRef x) const override { return Eigen::Vector2d(x(kVx), x(kVy)); }
  double heading(ConstRef x) const override { return x(kTheta); }
  Vector continuousDynamics(ConstRef x, ConstRef u) const override;
  void integrateInto(ConstRef x, ConstRef u, double h, Eigen::Ref<Vector> next) const override;
  void stepInto(ConstRef x, ConstRef u, Eigen::Ref<Vector> next, Matrix* dfdx,
                Matrix* dfdu) const override;
  void contractedStepHessian(ConstRef x, ConstRef u, ConstRef weights,
                             Matrix* hessian) const override;
  const BoxBounds& stateBounds() const override { return state_bounds_; }
  const BoxBounds& inputBounds() const override { return input_bounds_; }
  Cruise cruise(ConstRef position, double heading_rad, double speed_mps) const override;

 private:
  ParameterValues parameters_;
  VehicleModel model_;
  BoxBounds state_bounds_;
  BoxBounds input_bounds_;
};

}  // namespace dnmpc
