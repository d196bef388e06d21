#include "common/vehicle/hovercraft.h"

#include <cmath>
#include <limits>

#include "common/core/model_derivatives.h"

namespace dnmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

VehicleParameters physicalParameters(const ParameterValues& p) {
  VehicleParameters v;
  v.mass_kg = p.get("mass_kg");
  v.yaw_inertia_kgm2 = p.get("yaw_inertia_kgm2");
  v.linear_damping_nspm = p.get("linear_damping_nspm");
  v.yaw_damping_nmsprad = p.get("yaw_damping_nmsprad");
  v.thruster_arm_m = p.get("thruster_arm_m");
  return v;
}

}  // namespace

std::vector<ParameterSpec> Hovercraft::parameterSpecs() {
  const VehicleParameters d;
  return {
      {"mass_kg", "kg", d.mass_kg, 0.0, true, kInf, "m"},
      {"yaw_inertia_kgm2", "kg m^2", d.yaw_inertia_kgm2, 0.0, true, kInf, "J"},
      {"linear_damping_nspm", "N s/m", d.linear_damping_nspm, 0.0, false, kInf,
       "mu1, translational drag"},
      {"yaw_damping_nmsprad", "N m s/rad", d.yaw_damping_nmsprad, 0.0, false, kInf,
       "mu2, rotational drag"},
      {"thruster_arm_m", "m", d.thruster_arm_m, 0.0, true, kInf,
       "r_v, lateral offset of each thruster"},
      {"max_thrust_n", "N", 6.0, 0.0, true, kInf, "|u_R|, |u_L|"},
      {"max_yaw_rate_radps", "rad/s", 1.0, 0.0, true, kInf, "|theta_dot|"},
  };
}

const VehicleDescription& Hovercraft::staticDescription() {
  static const VehicleDescription description{
      "hovercraft",
      "the paper's hovercraft in the plane: two thrusters, drag, yaw (section V)",
      {{"x_m", "m", "position east"},
       {"vx_mps", "m/s", "velocity east"},
       {"y_m", "m", "position north"},
       {"vy_mps", "m/s", "velocity north"},
       {"theta_rad", "rad", "heading, counter-clockwise from x"},
       {"omega_radps", "rad/s", "yaw rate"}},
      {{"u_right_n", "N", "right thruster"}, {"u_left_n", "N", "left thruster"}},
      {kX, kY}};
  return description;
}

Hovercraft::Hovercraft(const ParameterValues& parameters, double sample_time_s)
    : Vehicle(sample_time_s),
      parameters_(parameters),
      model_(physicalParameters(parameters), sample_time_s) {
  state_bounds_.lower = Vector::Constant(kStateSize, -kInf);
  state_bounds_.upper = Vector::Constant(kStateSize, kInf);
  const double omega = parameters_.get("max_yaw_rate_radps");
  state_bounds_.lower(kOmega) = -omega;
  state_bounds_.upper(kOmega) = omega;
  const double thrust = parameters_.get("max_thrust_n");
  input_bounds_.lower = Vector::Constant(kInputSize, -thrust);
  input_bounds_.upper = Vector::Constant(kInputSize, thrust);
}

Vehicle::Vector Hovercraft::continuousDynamics(ConstRef x, ConstRef u) const {
  return model_.continuousDynamics(State(x), Input(u));
}

void Hovercraft::integrateInto(ConstRef x, ConstRef u, double h, Eigen::Ref<Vector> next) const {
  next = rk4StepT<double>(model_.parameters(), State(x), Input(u), h);
}

void Hovercraft::stepInto(ConstRef x, ConstRef u, Eigen::Ref<Vector> next, Matrix* dfdx,
                          Matrix* dfdu) const {
  StateMatrix a;
  InputMatrix b;
  next = model_.step(State(x), Input(u), &a, &b);
  *dfdx = a;
  *dfdu = b;
}

void Hovercraft::contractedStepHessian(ConstRef x, ConstRef u, ConstRef weights,
                                       Matrix* hessian) const {
  StateInputHessian h;
  dnmpc::contractedStepHessian(model_, State(x), Input(u), State(weights), &h);
  *hessian = h;
}

Cruise Hovercraft::cruise(ConstRef position, double heading_rad, double speed_mps) const {
  Cruise c{Vector::Zero(kStateSize), Vector::Zero(kInputSize)};
  c.state(kX) = position(0);
  c.state(kY) = position(1);
  c.state(kVx) = speed_mps * std::cos(heading_rad);
  c.state(kVy) = speed_mps * std::sin(heading_rad);
  c.state(kTheta) = heading_rad;
  c.input = model_.cruiseInput(speed_mps);
  return c;
}

}  // namespace dnmpc
