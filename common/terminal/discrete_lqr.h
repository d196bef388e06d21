// Infinite-horizon discrete LQR: the stabilising solution P of the Riccati equation
//   P = A' P A - A' P B (R + B' P B)^-1 B' P A + Q
// and the gain K = -(R + B' P B)^-1 B' P A, so that u = K e and A_c = A + B K.
// Solved by the structure-preserving doubling algorithm (quadratic convergence, no eigenvalue
// problem), then polished by Newton-Hewer steps (a Lyapunov solve each); the residual is checked.
#pragma once

#include "common/core/types.h"

namespace dnmpc {

struct DiscreteLqrSolution {
  GainMatrix gain;           // K
  StateMatrix cost_to_go;    // P (symmetric positive definite)
  double relative_residual;  // |Riccati residual|_F / max(|Q|_F, |P|_F)
  double spectral_radius;    // of A + B K (< 1)
  int doubling_iterations;
};

// Throws std::invalid_argument if Q is not symmetric positive semidefinite or R not positive
// definite, and std::runtime_error if no stabilising solution is found to 1e-9.
DiscreteLqrSolution solveDiscreteLqr(const StateMatrix& A, const InputMatrix& B,
                                     const StateMatrix& Q, const InputWeight& R);

// Solves the discrete Lyapunov equation A_c' X A_c - X + M = 0 (A_c Schur stable) exactly
// through its 36 x 36 Kronecker form.
StateMatrix solveDiscreteLyapunov(const StateMatrix& closed_loop, const StateMatrix& M);

}  // namespace dnmpc
