// Problem 2 ("Pmb:Terminal_Set_Ctrl_Convex") made meaningful: the largest-volume ellipsoidal
// terminal set with its linear law, as one convex determinant-maximisation problem.
//
// As printed, Problem 2 minimises -log det(a Q_f) subject to the Lyapunov inequality
//   A_c' Q_f A_c - Q_f + M + K' R K <= 0,   M = Q + S_sum ("(N-1) S"),   A_c = A + B K,
// which is unbounded (Q_f = s P satisfies it for every s >= 1). What it means is the largest
// set X_f = {e : e' Q_f e <= a} on which the law is admissible. Derivation, with the ellipsoid
// W = a Q_f^-1 (X_f = {e' W^-1 e <= 1}) and Z = K W:
//  - Lyapunov: congruence with W / a and a Schur complement turn the inequality into
//      [ W            (A W + B Z)'  W M^1/2   Z' R^1/2 ]
//      [ A W + B Z    W             0         0        ]  >= 0,
//      [ M^1/2 W      0             a I       0        ]
//      [ R^1/2 Z      0             0         a I      ]
//    affine in (W, Z, a) jointly: the M and R terms carry the scale a (the inequality is not
//    invariant to scaling Q_f, unlike plain invariance A_c W A_c' <= W).
//  - constraints on the ellipsoid: |u0_i + K_i e| <= u_max iff K_i W K_i' <= b_i^2 with
//    b_i = u_max - |u0_i|, i.e. [b_i^2, Z_i; Z_i', W] >= 0; |omega| <= omega_max iff
//    W_omega,omega <= omega_max^2.
//  - objective: max log det W (volume of X_f ~ sqrt(det W)).
// With a free this is still degenerate: a larger a only relaxes the Lyapunov block, so the
// optimum drives a (and with it Q_f = a W^-1) to infinity while W saturates at the largest
// admissible invariant ellipsoid; the terminal cost would then dwarf the true cost-to-go.
// The scaling is fixed by capping the terminal cost against the LQR cost-to-go P (the smallest
// Q_f any linear law admits): Q_f <= kappa P, i.e. W - (a / kappa) P^-1 >= 0, again affine. So
//      max log det W  over (W, Z, a)  s.t. the blocks above and  W >= (a / kappa) P^-1,
// one convex problem: kappa = 1 (+margin) returns the LQR design, kappa -> infinity the
// saturated set; the LQR design is feasible for every kappa >= 1 + margin, so the LMI set is
// never smaller. M and R enter with a factor (1 + margin) so that the returned pair meets the
// original inequality strictly. Solved in coordinates where a scaled LQR ellipsoid is the unit
// ball (log_det_program.h).
#pragma once

#include "common/core/types.h"
#include "common/terminal/cruise_linearization.h"
#include "common/terminal/discrete_lqr.h"

namespace dnmpc {

struct LmiTerminalDesign {
  GainMatrix gain;                 // K = Z W^-1
  StateMatrix terminal_weight;     // Q_f = a W^-1
  double level = 0.0;              // a of the LMI (the closed-form level of (K, Q_f) is >= a)
  double log_det_ellipsoid = 0.0;  // log det W
  int newton_steps = 0;
  double gap_bound = 0.0;  // on log det W
};

// lqr must be the LQR solution for (A, B, M, R); lyapunov_margin and terminal_cost_cap as in
// TerminalDesignSettings. Throws std::invalid_argument for a cap <= 1 + margin or a
// non-positive margin, std::runtime_error if the solver does not converge.
LmiTerminalDesign designLmiTerminal(const CruiseLinearization& linearization, const StateMatrix& M,
                                    const InputWeight& R, const DiscreteLqrSolution& lqr,
                                    double max_thrust_n, double max_yaw_rate_radps,
                                    double lyapunov_margin, double terminal_cost_cap);

}  // namespace dnmpc
