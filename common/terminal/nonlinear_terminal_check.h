// The terminal condition (eq. terminal_constraint_condition) checked on the NONLINEAR model.
// The linear design guarantees, for e+ = A_c e,
//   V(e+) - V(e) <= -(1 + delta) l(e),   V(e) = e' Q_f e,   l(e) = e' (Q + S_sum) e + (K e)' R (K
//   e),
// but the true step e+ = F(x_ref + e, u0 + K e) - F(x_ref, u0) adds a remainder that grows like
// |e|^3 (the thrust-heading coupling (du_R + du_L) sin(e_theta) dominates at low cruise
// speeds, where u0 is small against the admissible du). The level a of X_f is therefore cut to
// the largest value (<= the closed-form level) at which the nonlinear condition
//   V(e+) - V(e) + l(e) <= 0
// holds at every sampled point of X_f: deterministic directions (whitened by Q_f, plus the
// +-axes) on several level shells. A sampled check, not a certificate; the tests simulate the
// nonlinear closed loop from other points to confirm it.
#pragma once

#include "common/core/types.h"
#include "common/core/vehicle_model.h"
#include "common/terminal/cruise_linearization.h"

namespace dnmpc {

// V(e+) - V(e) + l(e) for the nonlinear step from error e (<= 0 wanted).
double nonlinearTerminalResidual(const VehicleModel& model, const CruiseLinearization& cruise,
                                 const GainMatrix& K, const StateMatrix& terminal_weight,
                                 const StateMatrix& stage_weight /* Q + S_sum */,
                                 const InputWeight& R, const State& error);

struct NonlinearLevel {
  double level = 0.0;         // largest accepted a (<= linear_level)
  double worst_residual = 0;  // max of the residual over the samples at level, divided by a
  int samples_per_level = 0;
};

// Bisection for the largest level <= linear_level that passes the sampled check. Throws
// std::runtime_error if even 1e-12 linear_level fails (a broken design).
NonlinearLevel nonlinearTerminalLevel(const VehicleModel& model, const CruiseLinearization& cruise,
                                      const GainMatrix& K, const StateMatrix& terminal_weight,
                                      const StateMatrix& stage_weight, const InputWeight& R,
                                      double linear_level, int direction_count, int shell_count);

}  // namespace dnmpc
