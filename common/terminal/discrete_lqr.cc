#include "common/terminal/discrete_lqr.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

constexpr double kResidualTolerance = 1e-9;
constexpr int kMaxDoublingIterations = 100;
constexpr int kPolishSteps = 3;

double spectralRadius(const StateMatrix& matrix) {
  return Eigen::EigenSolver<StateMatrix>(matrix, false).eigenvalues().cwiseAbs().maxCoeff();
}

GainMatrix gainFor(const StateMatrix& A, const InputMatrix& B, const InputWeight& R,
                   const StateMatrix& P) {
  const InputWeight curvature = R + B.transpose() * P * B;
  return -curvature.ldlt().solve(B.transpose() * P * A);
}

StateMatrix riccatiResidual(const StateMatrix& A, const InputMatrix& B, const StateMatrix& Q,
                            const InputWeight& R, const StateMatrix& P) {
  const GainMatrix K = gainFor(A, B, R, P);
  // A' P A - P + Q + A' P B K, the last term being -A' P B (R + B' P B)^-1 B' P A.
  StateMatrix residual = A.transpose() * P * A - P + Q;
  residual.noalias() += A.transpose() * P * B * K;
  return residual;
}

}  // namespace

StateMatrix solveDiscreteLyapunov(const StateMatrix& closed_loop, const StateMatrix& M) {
  constexpr int n = kStateSize;
  // vec(A' X A) = (A' kron A') vec(X) for column-major vec.
  Eigen::Matrix<double, n * n, n* n> system = Eigen::Matrix<double, n * n, n * n>::Identity();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      system.block<n, n>(i * n, j * n) -= closed_loop(j, i) * closed_loop.transpose();
    }
  }
  const Eigen::Matrix<double, n * n, 1> rhs =
      Eigen::Map<const Eigen::Matrix<double, n * n, 1>>(M.data());
  const Eigen::Matrix<double, n * n, 1> solution = system.partialPivLu().solve(rhs);
  const StateMatrix X = Eigen::Map<const StateMatrix>(solution.data());
  return 0.5 * (X + X.transpose());
}

DiscreteLqrSolution solveDiscreteLqr(const StateMatrix& A, const InputMatrix& B,
                                     const StateMatrix& Q, const InputWeight& R) {
  const double symmetry_tolerance = 1e-12 * (1.0 + Q.norm() + R.norm());
  if ((Q - Q.transpose()).norm() > symmetry_tolerance ||
      Eigen::SelfAdjointEigenSolver<StateMatrix>(Q).eigenvalues().minCoeff() <
          -1e-12 * (1.0 + Q.norm())) {
    throw std::invalid_argument("LQR: the state weight must be symmetric positive semidefinite");
  }
  if ((R - R.transpose()).norm() > symmetry_tolerance ||
      !(Eigen::SelfAdjointEigenSolver<InputWeight>(R).eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument("LQR: the input weight must be symmetric positive definite");
  }
  // Doubling: A_k, G_k (-> controllability Gramian-like), H_k (-> P).
  StateMatrix doubling_a = A;
  StateMatrix doubling_g = B * R.ldlt().solve(B.transpose());
  StateMatrix doubling_h = Q;
  int iterations = 0;
  for (; iterations < kMaxDoublingIterations; ++iterations) {
    const StateMatrix w = StateMatrix::Identity() + doubling_g * doubling_h;
    const Eigen::PartialPivLU<StateMatrix> w_lu(w);
    const StateMatrix w_inv_a = w_lu.solve(doubling_a);
    const StateMatrix w_inv_g = w_lu.solve(doubling_g);
    const StateMatrix next_h = doubling_h + doubling_a.transpose() * doubling_h * w_inv_a;
    const StateMatrix next_g = doubling_g + doubling_a * w_inv_g * doubling_a.transpose();
    doubling_a = doubling_a * w_inv_a;
    const double change = (next_h - doubling_h).norm();
    doubling_h = 0.5 * (next_h + next_h.transpose());
    doubling_g = 0.5 * (next_g + next_g.transpose());
    if (!doubling_h.allFinite()) break;
    if (change <= 1e-15 * doubling_h.norm()) {
      ++iterations;
      break;
    }
  }
  StateMatrix P = doubling_h;
  if (!P.allFinite()) {
    throw std::runtime_error("LQR: the doubling iteration diverged; (A, B) not stabilisable?");
  }
  // Newton-Hewer polish: P <- solution of A_c' P A_c - P + Q + K' R K = 0 for K of P.
  for (int step = 0; step < kPolishSteps; ++step) {
    const GainMatrix K = gainFor(A, B, R, P);
    const StateMatrix closed_loop = A + B * K;
    if (!(spectralRadius(closed_loop) < 1.0)) break;
    P = solveDiscreteLyapunov(closed_loop, Q + K.transpose() * R * K);
  }
  DiscreteLqrSolution solution;
  solution.cost_to_go = P;
  solution.gain = gainFor(A, B, R, P);
  solution.spectral_radius = spectralRadius(A + B * solution.gain);
  solution.relative_residual = riccatiResidual(A, B, Q, R, P).norm() / std::max(Q.norm(), P.norm());
  solution.doubling_iterations = iterations;
  if (!(solution.relative_residual < kResidualTolerance) || !(solution.spectral_radius < 1.0)) {
    throw std::runtime_error("LQR: no stabilising Riccati solution (relative residual " +
                             std::to_string(solution.relative_residual) +
                             ", closed-loop spectral radius " +
                             std::to_string(solution.spectral_radius) + ")");
  }
  return solution;
}

}  // namespace dnmpc
