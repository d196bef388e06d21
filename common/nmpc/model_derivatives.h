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
void contractedStepHessian(const VehicleModel& model, const State& x, const Input& u,
                           const State& weights, StateInputHessian* hessian);

}  // namespace dnmpc
