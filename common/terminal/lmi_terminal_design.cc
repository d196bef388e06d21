#include "common/terminal/lmi_terminal_design.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/terminal/log_det_program.h"
#include "common/terminal/terminal_set.h"

namespace dnmpc {
namespace {

constexpr int n = kStateSize;
constexpr int m = kInputSize;
constexpr int kSymmetricCount = n * (n + 1) / 2;      // entries of W
constexpr int kGainOffset = kSymmetricCount;          // then Z, row-major
constexpr int kLevelIndex = kSymmetricCount + m * n;  // then a
constexpr int kVariableCount = kLevelIndex + 1;

// Variable index of W(i, j), i <= j.
int symmetricIndex(int i, int j) {
  if (i > j) std::swap(i, j);
  return i * n - i * (i - 1) / 2 + (j - i);
}

// The symmetric basis matrix of W(i, j).
StateMatrix symmetricBasis(int i, int j) {
  StateMatrix basis = StateMatrix::Zero();
  basis(i, j) = 1.0;
  basis(j, i) = 1.0;
  return basis;
}

StateMatrix symmetricSquareRoot(const StateMatrix& matrix) {
  const Eigen::SelfAdjointEigenSolver<StateMatrix> eigen(0.5 * (matrix + matrix.transpose()));
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         eigen.eigenvectors().transpose();
}

StateMatrix unpackSymmetric(const Eigen::VectorXd& x) {
  StateMatrix W;
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) W(i, j) = W(j, i) = x(symmetricIndex(i, j));
  }
  return W;
}

// Sets block (row, col) and its mirror of an affine coefficient.
void setSymmetricBlock(Eigen::MatrixXd* matrix, int row, int col, const Eigen::MatrixXd& block) {
  matrix->block(row, col, block.rows(), block.cols()) += block;
  if (row != col) matrix->block(col, row, block.cols(), block.rows()) += block.transpose();
}

}  // namespace

LmiTerminalDesign designLmiTerminal(const CruiseLinearization& linearization, const StateMatrix& M,
                                    const InputWeight& R, const DiscreteLqrSolution& lqr,
                                    double max_thrust_n, double max_yaw_rate_radps,
                                    double lyapunov_margin, double terminal_cost_cap) {
  const double margin = lyapunov_margin;
  const double cap = terminal_cost_cap;
  if (!(margin > 0.0) || !(cap > 1.0 + margin) || !std::isfinite(cap)) {
    throw std::invalid_argument(
        "LMI terminal design: expected lyapunov_margin > 0 and a finite terminal_cost_cap > 1 + "
        "margin, got margin " +
        std::to_string(margin) + ", cap " + std::to_string(cap));
  }
  const Input& cruise_input = linearization.cruise_input;
  const double thrust_margin_right = max_thrust_n - std::abs(cruise_input(kRight));
  const double thrust_margin_left = max_thrust_n - std::abs(cruise_input(kLeft));
  const StateMatrix& P = lqr.cost_to_go;
  const GainMatrix& lqr_gain = lqr.gain;

  // Strictly feasible start from the LQR law: Q_f0 = rho P (strict Lyapunov with the margin),
  // half its admissible level, inside the cost cap.
  const double rho = std::min(1.5 * (1.0 + margin), 0.5 * (1.0 + margin + cap));
  const double start_level =
      0.5 * terminalLevel(lqr_gain, rho * P, cruise_input, max_thrust_n, max_yaw_rate_radps);
  const StateMatrix start_ellipsoid = (start_level / rho) * P.inverse();
  // Coordinates e = L e~ with start_ellipsoid = L L': the start is W~ = I.
  const StateMatrix L = start_ellipsoid.llt().matrixL();
  const StateMatrix L_inverse = L.inverse();
  const StateMatrix scaled_a = L_inverse * linearization.A * L;
  const InputMatrix scaled_b = L_inverse * linearization.B;
  const StateMatrix scaled_m_root = symmetricSquareRoot(L.transpose() * ((1.0 + margin) * M) * L);
  const InputWeight r_root =
      Eigen::SelfAdjointEigenSolver<InputWeight>((1.0 + margin) * R).operatorSqrt();
  const StateMatrix scaled_p_inverse = L_inverse * P.inverse() * L_inverse.transpose();
  const Eigen::Matrix<double, n, 1> omega_row = L.transpose().col(kOmega);

  LogDetProgram program;
  program.variable_count = kVariableCount;
  program.linear_cost = Eigen::VectorXd::Zero(kVariableCount);
  program.objective = AffineSymmetricMatrix(n, kVariableCount);
  AffineSymmetricMatrix lyapunov(3 * n + m, kVariableCount);
  AffineSymmetricMatrix right_input(1 + n, kVariableCount);
  AffineSymmetricMatrix left_input(1 + n, kVariableCount);
  AffineSymmetricMatrix yaw_rate(1, kVariableCount);
  AffineSymmetricMatrix cost_cap(n, kVariableCount);
  right_input.constant(0, 0) = thrust_margin_right * thrust_margin_right;
  left_input.constant(0, 0) = thrust_margin_left * thrust_margin_left;
  yaw_rate.constant(0, 0) = max_yaw_rate_radps * max_yaw_rate_radps;

  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      const int index = symmetricIndex(i, j);
      const StateMatrix basis = symmetricBasis(i, j);
      program.objective.coefficients[index] = basis;
      Eigen::MatrixXd& block = lyapunov.coefficients[index];
      setSymmetricBlock(&block, 0, 0, basis);
      setSymmetricBlock(&block, n, n, basis);
      block.block(n, 0, n, n) += scaled_a * basis;  // A W
      block.block(0, n, n, n) += (scaled_a * basis).transpose();
      block.block(2 * n, 0, n, n) += scaled_m_root * basis;  // M^1/2 W
      block.block(0, 2 * n, n, n) += (scaled_m_root * basis).transpose();
      right_input.coefficients[index].block(1, 1, n, n) = basis;
      left_input.coefficients[index].block(1, 1, n, n) = basis;
      yaw_rate.coefficients[index](0, 0) = -omega_row.dot(basis * omega_row);
      cost_cap.coefficients[index] = basis;
    }
  }
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < n; ++c) {
      const int index = kGainOffset + r * n + c;
      Eigen::Matrix<double, m, n> unit = Eigen::Matrix<double, m, n>::Zero();
      unit(r, c) = 1.0;
      Eigen::MatrixXd& block = lyapunov.coefficients[index];
      block.block(n, 0, n, n) += scaled_b * unit;  // B Z
      block.block(0, n, n, n) += (scaled_b * unit).transpose();
      block.block(3 * n, 0, m, n) += r_root * unit;  // R^1/2 Z
      block.block(0, 3 * n, n, m) += (r_root * unit).transpose();
      AffineSymmetricMatrix& input = r == kRight ? right_input : left_input;
      input.coefficients[index](0, 1 + c) = 1.0;
      input.coefficients[index](1 + c, 0) = 1.0;
    }
  }
  lyapunov.coefficients[kLevelIndex].block(2 * n, 2 * n, n + m, n + m).setIdentity();
  cost_cap.coefficients[kLevelIndex] = -scaled_p_inverse / cap;
  program.constraints = {lyapunov, right_input, left_input, yaw_rate, cost_cap};

  Eigen::VectorXd start = Eigen::VectorXd::Zero(kVariableCount);
  for (int i = 0; i < n; ++i) start(symmetricIndex(i, i)) = 1.0;
  const Eigen::Matrix<double, m, n> start_gain = lqr_gain * L;  // Z~ = K L W~ with W~ = I
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < n; ++c) start(kGainOffset + r * n + c) = start_gain(r, c);
  }
  start(kLevelIndex) = start_level;

  const LogDetResult result = solveLogDetProgram(program, start);
  if (!result.converged) {
    throw std::runtime_error("LMI terminal design: the barrier method did not converge (gap " +
                             std::to_string(result.gap_bound) + " after " +
                             std::to_string(result.newton_steps) + " Newton steps)");
  }
  const StateMatrix scaled_w = unpackSymmetric(result.x);
  Eigen::Matrix<double, m, n> scaled_z;
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < n; ++c) scaled_z(r, c) = result.x(kGainOffset + r * n + c);
  }
  const double level = result.x(kLevelIndex);
  // Back to e: W = L W~ L', Z = Z~ L', K = Z W^-1, Q_f = a W^-1.
  const StateMatrix W = L * scaled_w * L.transpose();
  const StateMatrix W_inverse = W.inverse();
  LmiTerminalDesign design;
  design.gain = scaled_z * L.transpose() * W_inverse;
  design.terminal_weight = level * W_inverse;
  design.terminal_weight = 0.5 * (design.terminal_weight + design.terminal_weight.transpose());
  design.level = level;
  design.log_det_ellipsoid = std::log(W.determinant());
  design.newton_steps = result.newton_steps;
  design.gap_bound = result.gap_bound;
  return design;
}

}  // namespace dnmpc
