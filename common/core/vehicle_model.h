// The paper's hovercraft (section V), with the errata of DESIGN.md resolved:
//   m  x'' = -mu1 x' + (uR + uL) cos(theta)
//   m  y'' = -mu1 y' + (uR + uL) sin(theta)
//   J  theta'' = -mu2 theta' + (uR - uL) r_v      (the paper prints uR + uL and mu1)
// State (x, vx, y, vy, theta, omega), input (uR, uL); see types.h.
// Discretised with one classical RK4 step of length sample_time_s (zero-order hold on u).
#pragma once

#include <cmath>

#include "common/core/types.h"

namespace dnmpc {

// Physical parameters of one vehicle. The paper cites them (Franco et al. 2008) without
// publishing them; these defaults make its constraints meaningful: top speed
// (2 * 6 N) / mu1 = 40 m/s = v_max, and the top yaw rate 12 N * r_v / mu2 = 6 rad/s lies
// above the 1 rad/s yaw-rate bound, so that bound is active in sharp turns.
struct VehicleParameters {
  double mass_kg = 1.0;                // m
  double yaw_inertia_kgm2 = 0.05;      // J
  double linear_damping_nspm = 0.3;    // mu1, translational drag [N s/m]
  double yaw_damping_nmsprad = 0.2;    // mu2, rotational drag [N m s/rad]
  double thruster_arm_m = 0.1;         // r_v, lateral offset of each thruster
};

// Continuous dynamics xdot = f(x, u), templated on the scalar so that automatic
// differentiation can take second derivatives through the same code.
template <typename Scalar>
Eigen::Matrix<Scalar, kStateSize, 1> continuousDynamicsT(
    const VehicleParameters& p, const Eigen::Matrix<Scalar, kStateSize, 1>& x,
    const Eigen::Matrix<Scalar, kInputSize, 1>& u) {
  using std::cos;
  using std::sin;
  const Scalar thrust = u(kRight) + u(kLeft);
  const Scalar torque = (u(kRight) - u(kLeft)) * p.thruster_arm_m;
  Eigen::Matrix<Scalar, kStateSize, 1> xdot;
  xdot(kX) = x(kVx);
  xdot(kVx) = (-p.linear_damping_nspm * x(kVx) + thrust * cos(x(kTheta))) / p.mass_kg;
  xdot(kY) = x(kVy);
  xdot(kVy) = (-p.linear_damping_nspm * x(kVy) + thrust * sin(x(kTheta))) / p.mass_kg;
  xdot(kTheta) = x(kOmega);
  xdot(kOmega) = (-p.yaw_damping_nmsprad * x(kOmega) + torque) / p.yaw_inertia_kgm2;
  return xdot;
}

// One RK4 step, templated like continuousDynamicsT.
template <typename Scalar>
Eigen::Matrix<Scalar, kStateSize, 1> rk4StepT(const VehicleParameters& p,
                                              const Eigen::Matrix<Scalar, kStateSize, 1>& x,
                                              const Eigen::Matrix<Scalar, kInputSize, 1>& u,
                                              double h) {
  const auto k1 = continuousDynamicsT<Scalar>(p, x, u);
  const Eigen::Matrix<Scalar, kStateSize, 1> x2 = x + (0.5 * h) * k1;
  const auto k2 = continuousDynamicsT<Scalar>(p, x2, u);
  const Eigen::Matrix<Scalar, kStateSize, 1> x3 = x + (0.5 * h) * k2;
  const auto k3 = continuousDynamicsT<Scalar>(p, x3, u);
  const Eigen::Matrix<Scalar, kStateSize, 1> x4 = x + h * k3;
  const auto k4 = continuousDynamicsT<Scalar>(p, x4, u);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Discrete model x+ = F(x, u) with analytic Jacobians (chain rule through the RK4 stages).
class VehicleModel {
 public:
  VehicleModel(const VehicleParameters& parameters, double sample_time_s);

  const VehicleParameters& parameters() const { return parameters_; }
  double sampleTime() const { return sample_time_s_; }

  State continuousDynamics(const State& x, const Input& u) const;
  // Jacobians of the continuous dynamics.
  void continuousJacobians(const State& x, const Input& u, StateMatrix* dfdx,
                           InputMatrix* dfdu) const;

  State step(const State& x, const Input& u) const;
  // The state duration_s (>= 0, any length) after x with u held: RK4 in equal pieces no longer
  // than T. Latency compensation predicts a measurement forward with it.
  State predict(const State& x, const Input& u, double duration_s) const;
  // x+ and its Jacobians A = dF/dx, B = dF/du.
  State step(const State& x, const Input& u, StateMatrix* dFdx, InputMatrix* dFdu) const;

  // Input that holds steady straight motion at speed_mps (both thrusters equal).
  Input cruiseInput(double speed_mps) const;
  // Steady speed reached with both thrusters at thrust_n each.
  double steadySpeed(double thrust_per_thruster_n) const;

 private:
  VehicleParameters parameters_;
  double sample_time_s_;
};

}  // namespace dnmpc
