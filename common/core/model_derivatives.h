// Second derivatives of the RK4 step, for the exact Hessian handed to the NLP solver.
#pragma once

#include "common/core/types.h"
#include "common/core/vehicle_model.h"

namespace dnmpc {

// Hessian of F(x, u) stacked as z = (x, u) in R^8.
using StateInputHessian = Eigen::Matrix<double, kStateSize + kInputSize, kStateSize + kInputSize>;

// sum_i weights(i) * d^2 F_i / dz^2 for one RK4 step of `model`.
// The hovercraft is nonlinear only through thrust * (cos, sin)(theta), and theta, omega never
// depend on positions or velocities, so only the (theta, omega, u_R, u_L) block (the last four
// entries of z) is nonzero; the rest of `hessian` is set to zero.
//
// Computed in closed form from that structure (model_derivatives.cc): in every RK4 stage s the
// heading theta_s is affine in (theta, omega, u_R, u_L), and the step's outputs are affine in
// the stage terms P_s = T cos(theta_s), Q_s = T sin(theta_s), T = u_R + u_L, with coefficients
// that depend only on the mass, the linear drag and the sample time (the x and y channels
// share them). So the Hessian is sum_s of alpha_s d2 P_s + beta_s d2 Q_s, each of rank two.
// The test against contractedStepHessianByDuals differentiates in those four variables only:
// a model nonlinear in the positions or velocities is caught by the finite-difference test.
void contractedStepHessian(const VehicleModel& model, const State& x, const Input& u,
                           const State& weights, StateInputHessian* hessian);

// The same by forward-mode second-order automatic differentiation through rk4StepT (the code
// that computes the step's values): the reference the closed form is tested against, about
// ten times slower.
void contractedStepHessianByDuals(const VehicleModel& model, const State& x, const Input& u,
                                  const State& weights, StateInputHessian* hessian);

}  // namespace dnmpc
