#include "common/terminal/terminal_set.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/core/angles.h"

namespace dnmpc {
namespace {

// The three constrained linear functionals of e: K_right, K_left and e_omega.
Eigen::Matrix<double, 3, kStateSize> constraintRows(const GainMatrix& K) {
  Eigen::Matrix<double, 3, kStateSize> rows = Eigen::Matrix<double, 3, kStateSize>::Zero();
  rows.topRows<kInputSize>() = K;
  rows(2, kOmega) = 1.0;
  return rows;
}

// c' Q_f^-1 c for the three rows.
Eigen::Vector3d inverseWeightQuadratics(const GainMatrix& K, const StateMatrix& terminal_weight) {
  const Eigen::LLT<StateMatrix> cholesky(terminal_weight);
  if (cholesky.info() != Eigen::Success) {
    throw std::invalid_argument("terminal set: the terminal weight must be positive definite");
  }
  const Eigen::Matrix<double, 3, kStateSize> rows = constraintRows(K);
  Eigen::Vector3d quadratics;
  for (int i = 0; i < 3; ++i) {
    quadratics(i) = rows.row(i).dot(cholesky.solve(rows.row(i).transpose()));
  }
  return quadratics;
}

}  // namespace

double terminalLevel(const GainMatrix& K, const StateMatrix& terminal_weight,
                     const Input& cruise_input, double max_thrust_n, double max_yaw_rate_radps) {
  const Eigen::Vector3d margins(max_thrust_n - std::abs(cruise_input(kRight)),
                                max_thrust_n - std::abs(cruise_input(kLeft)), max_yaw_rate_radps);
  if (!(margins.minCoeff() > 0.0)) {
    throw std::invalid_argument(
        "terminal set: expected |cruise input| < max_thrust_n and max_yaw_rate_radps > 0, got "
        "cruise input " +
        std::to_string(cruise_input(kRight)) + " N against max_thrust_n " +
        std::to_string(max_thrust_n) + ", max_yaw_rate_radps " +
        std::to_string(max_yaw_rate_radps));
  }
  const Eigen::Vector3d quadratics = inverseWeightQuadratics(K, terminal_weight);
  double level = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (quadratics(i) > 0.0) level = std::min(level, margins(i) * margins(i) / quadratics(i));
  }
  return level;
}

Eigen::Vector3d terminalSetSupport(const GainMatrix& K, const StateMatrix& terminal_weight,
                                   double level, const Input& cruise_input) {
  const Eigen::Vector3d quadratics = inverseWeightQuadratics(K, terminal_weight);
  Eigen::Vector3d support = (level * quadratics).cwiseSqrt();
  support(0) += std::abs(cruise_input(kRight));
  support(1) += std::abs(cruise_input(kLeft));
  return support;
}

StateMatrix terminalLyapunovResidual(const StateMatrix& A, const InputMatrix& B,
                                     const GainMatrix& K, const StateMatrix& terminal_weight,
                                     const StateMatrix& Q, const InputWeight& R,
                                     const StateMatrix& S_sum) {
  StateMatrix closed_loop = A;
  closed_loop.noalias() += B * K;
  StateMatrix residual = Q + S_sum - terminal_weight;
  residual.noalias() += closed_loop.transpose() * terminal_weight * closed_loop;
  residual.noalias() += K.transpose() * R * K;
  return 0.5 * (residual + residual.transpose());
}

double ellipsoidLogVolume(const StateMatrix& terminal_weight, double level) {
  const Eigen::LLT<StateMatrix> cholesky(terminal_weight);
  if (cholesky.info() != Eigen::Success || !(level > 0.0)) {
    throw std::invalid_argument(
        "terminal set: volume needs a positive definite weight and a positive level");
  }
  const double log_det = 2.0 * cholesky.matrixLLT().diagonal().array().log().sum();
  return std::log(kPi * kPi * kPi / 6.0) + 0.5 * (kStateSize * std::log(level) - log_det);
}

}  // namespace dnmpc
