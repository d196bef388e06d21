// Knobs of the terminal design (terminal_ingredients.h); defaults documented with their reason.
#pragma once

namespace dnmpc {

struct TerminalDesignSettings {
  // delta: Q_f satisfies A_c' Q_f A_c - Q_f + (1 + delta)(Q + S_sum + K' R K) <= 0. The slack
  // delta (Q + S_sum + K' R K) absorbs the nonlinear remainder of the true step, which decides
  // how large a level the nonlinear check accepts. For the LQR design Q_f = (1 + delta) P and
  // the set {e' Q_f e <= a} is the same for every delta (a scales with Q_f); only the terminal
  // cost overestimates the LQR cost-to-go by 1 + delta. Measured with section V's weights
  // (LQR, S_sum = 0.5 Q): the nonlinear check keeps 0.02 / 0.09 / 0.54 of the closed-form
  // level at v0 = 1 / 3 / 10 m/s with delta = 1, 0.0007 / 0.003 / 0.02 with delta = 0.1 and
  // 0.04 / 0.20 / 1 with delta = 3.
  double lyapunov_margin = 1.0;
  // kappa (LMI only): Q_f <= kappa P, P the LQR cost-to-go; fixes the scale the LMI leaves free
  // (lmi_terminal_design.h). Must exceed 1 + lyapunov_margin. Larger kappa: larger linear set,
  // gentler K, but a smaller nonlinearly checked one (see the report in the tests).
  double terminal_cost_cap = 5.0;
  // The nonlinear check (nonlinear_terminal_check.h): sampled directions and level shells.
  int nonlinear_check_directions = 1000;
  int nonlinear_check_shells = 8;
};

}  // namespace dnmpc
