// The ellipsoidal terminal set X_f = {e : e' Q_f e <= a} of the terminal law u = u0 + K e and
// the checks both designs share.
#pragma once

#include "common/core/types.h"

namespace dnmpc {

// Largest level a with |u0_i + K_i e| <= max_thrust_n (both thrusters) and
// |omega| = |e_omega| <= max_yaw_rate_radps on the whole ellipsoid. The support function of
// {e' Q_f e <= a} in direction c is sqrt(a c' Q_f^-1 c), so with b_i the symmetric margin
// (u_max - |u0_i| for the thrusters, omega_max for the yaw rate)
//   a = min_i b_i^2 / (c_i' Q_f^-1 c_i).
// Throws std::invalid_argument if a margin is not positive (cruise input at or above the
// thrust limit, or a non-positive yaw-rate bound).
double terminalLevel(const GainMatrix& K, const StateMatrix& terminal_weight,
                     const Input& cruise_input, double max_thrust_n, double max_yaw_rate_radps);

// The largest values of |u0_i + K_i e| (i = right, left) and |e_omega| on {e' Q_f e <= a}.
Eigen::Vector3d terminalSetSupport(const GainMatrix& K, const StateMatrix& terminal_weight,
                                   double level, const Input& cruise_input);

// A_c' Q_f A_c - Q_f + Q + K' R K + S_sum with A_c = A + B K: negative semidefinite when h_f is
// a Lyapunov function of the terminal law that pays for the stage and neighbour costs.
StateMatrix terminalLyapunovResidual(const StateMatrix& A, const InputMatrix& B,
                                     const GainMatrix& K, const StateMatrix& terminal_weight,
                                     const StateMatrix& Q, const InputWeight& R,
                                     const StateMatrix& S_sum);

// Natural logarithm of the volume of {e' Q_f e <= a} in R^6 (mixed units):
// log(pi^3 / 6) + (6 log a - log det Q_f) / 2.
double ellipsoidLogVolume(const StateMatrix& terminal_weight, double level);

}  // namespace dnmpc
