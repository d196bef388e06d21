// The terminal ingredients of the NMPC (Algorithm 1, line 2): the local law u = u0 + K e about
// steady cruise, the terminal weight Q_f with
//   A_c' Q_f A_c - Q_f + Q + K' R K + S_sum <= 0   (with slack, see TerminalDesignSettings)
// and the level a of X_f = {e : e' Q_f e <= a} on which the law respects |u| <= u_max and
// |omega| <= omega_max and the nonlinear terminal condition holds. Offline, once per agent.
//   lqr: K, P from the DARE with weights (Q + S_sum, R); Q_f = (1 + delta) P.
//   lmi: the largest-volume set under Q_f <= kappa P (lmi_terminal_design.h).
// Both: linear_level in closed form (terminal_set.h), then level = the largest value <=
// linear_level passing the sampled nonlinear check (nonlinear_terminal_check.h).
#pragma once

#include "common/core/types.h"
#include "common/core/vehicle_model.h"
#include "common/settings/scenario_settings.h"  // TerminalMethod
#include "common/terminal/cruise_linearization.h"
#include "common/terminal/terminal_design_settings.h"

namespace dnmpc {

struct TerminalIngredients {
  GainMatrix gain = GainMatrix::Zero();               // K: u = u0 + K e (reference frame)
  StateMatrix terminal_weight = StateMatrix::Zero();  // Q_f
  double level = 0.0;                                 // a, nonlinearly checked: use this one
  double linear_level = 0.0;           // the closed-form level of the constraints alone (>= level)
  Input cruise_input = Input::Zero();  // u0
  double cruise_speed_mps = 0.0;       // v0
  // ln of the volume of X_f (mixed units: compare, don't read), for level and linear_level.
  double log_volume = 0.0;
  double linear_log_volume = 0.0;
  double volume = 0.0;                   // exp(log_volume)
  double lyapunov_max_eigenvalue = 0.0;  // of the residual above (<= -delta min eig(Q + S_sum))
  StateMatrix closed_loop = StateMatrix::Zero();  // A + B K of the linearisation
  TerminalMethod method = TerminalMethod::kLqr;
};

// Throws std::invalid_argument for v0 <= 0, an uncontrollable
// linearisation, weights that are not symmetric (semi)definite (Q, S_sum psd with Q + S_sum
// pd; R pd), a cruise input at or above max_thrust_n, or bad settings; std::runtime_error if a
// design fails its own checks.
TerminalIngredients designTerminalIngredients(
    const VehicleModel& model, double cruise_speed_mps, const StateMatrix& Q, const InputWeight& R,
    const StateMatrix& S_sum, double max_thrust_n, double max_yaw_rate_radps, TerminalMethod method,
    const TerminalDesignSettings& settings = TerminalDesignSettings());

}  // namespace dnmpc
