#include "common/codec/tanh_projection_fit.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace dnmpc {

namespace {

// Regularisation of the bias and trend coefficients: only keeps the system definite.
constexpr double kTinyRidgePerSample = 1e-12;
// LM stops when an accepted step lowers the cost by less than this fraction.
constexpr double kRelativeDecreaseTolerance = 1e-9;
constexpr double kInitialDamping = 1e-3;
constexpr double kMaxDamping = 1e12;

}  // namespace

TanhProjectionFit::TanhProjectionFit(int hidden_neurons, double ridge)
    : hidden_neurons_(hidden_neurons), ridge_per_sample_(ridge) {
  assert(hidden_neurons >= 1);
  const int linear = linearParameterCount();
  const int nonlinear = nonlinearParameterCount();
  gram_.resize(linear, linear);
  gram_factor_ = Eigen::LLT<Eigen::MatrixXd>(linear);
  weighted_coefficients_.resize(linear, kStateSize);
  derivative_residual_.resize(nonlinear, kStateSize);
  basis_derivative_.resize(linear, nonlinear);
  inverse_gram_columns_.resize(linear, hidden_neurons);
  scaled_basis_derivative_.resize(linear, nonlinear);
  gradient_.resize(nonlinear);
  step_.resize(nonlinear);
  curvature_step_.resize(nonlinear);
  trial_.resize(nonlinear);
  gauss_newton_.resize(nonlinear, nonlinear);
  damped_.resize(nonlinear, nonlinear);
  damped_factor_ = Eigen::LLT<Eigen::MatrixXd>(nonlinear);
}

void TanhProjectionFit::setProblem(const Eigen::Ref<const Eigen::VectorXd>& tau,
                                   const Eigen::Ref<const Eigen::MatrixXd>& targets,
                                   const State& weights) {
  assert(targets.rows() == tau.size() && targets.cols() == kStateSize);
  const Eigen::Index samples = tau.size();
  const int hidden = hidden_neurons_;
  if (tau_.size() != samples) {
    tau_.resize(samples);
    weighted_targets_.resize(samples, kStateSize);
    basis_.resize(samples, linearParameterCount());
    derivative_.resize(samples, nonlinearParameterCount());
    weighted_residual_.resize(samples, kStateSize);
    projected_derivative_.resize(samples, nonlinearParameterCount());
  }
  tau_ = tau;
  sqrt_weights_ = weights.cwiseSqrt();
  weighted_targets_.noalias() = targets * sqrt_weights_.asDiagonal();
  basis_.col(hidden).setOnes();
  basis_.col(hidden + 1) = tau_;
  ridge_ = Eigen::VectorXd::Constant(linearParameterCount(),
                                     kTinyRidgePerSample * static_cast<double>(samples));
  ridge_.head(hidden).array() += ridge_per_sample_ * static_cast<double>(samples);
  sqrt_ridge_ = ridge_.cwiseSqrt();
}

bool TanhProjectionFit::evaluateBasis(const Eigen::Ref<const Eigen::VectorXd>& theta,
                                      bool with_derivative) {
  if (!theta.allFinite()) return false;
  for (int j = 0; j < hidden_neurons_; ++j) {
    const double slope = theta(2 * j);
    const double offset = theta(2 * j + 1);
    for (Eigen::Index k = 0; k < tau_.size(); ++k) {
      const double activation = std::tanh(slope * tau_(k) + offset);
      basis_(k, j) = activation;
      if (with_derivative) {
        const double activation_slope = 1.0 - activation * activation;
        derivative_(k, 2 * j) = activation_slope * tau_(k);
        derivative_(k, 2 * j + 1) = activation_slope;
      }
    }
  }
  return true;
}

double TanhProjectionFit::solveLinear() {
  // Products of these small matrices are coefficient-wise (lazyProduct): Eigen's blocked GEMM
  // spends more time packing than multiplying at these sizes.
  gram_.noalias() = basis_.transpose().lazyProduct(basis_);
  gram_.diagonal() += ridge_;
  gram_factor_.compute(gram_);
  if (gram_factor_.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  weighted_coefficients_.noalias() = basis_.transpose().lazyProduct(weighted_targets_);
  gram_factor_.solveInPlace(weighted_coefficients_);
  weighted_residual_ = weighted_targets_;
  weighted_residual_.noalias() -= basis_.lazyProduct(weighted_coefficients_);
  double ridge_term = 0.0;
  for (Eigen::Index p = 0; p < ridge_.size(); ++p) {
    ridge_term += ridge_(p) * weighted_coefficients_.row(p).squaredNorm();
  }
  const double cost = 0.5 * (weighted_residual_.squaredNorm() + ridge_term);
  return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

double TanhProjectionFit::cost(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  assert(theta.size() == nonlinearParameterCount());
  if (!evaluateBasis(theta, false)) return std::numeric_limits<double>::infinity();
  return solveLinear();
}

void TanhProjectionFit::derivatives(Eigen::Ref<Eigen::VectorXd> gradient,
                                    Eigen::Ref<Eigen::MatrixXd> gauss_newton) {
  // Golub-Pereyra. theta_p (p = 2j + a) moves only column j of Phi, by d_p (column p of D).
  // With C = G^-1 Phi' Y, the projected residual r_i (samples, then ridge rows) moves by
  //   J_{p,i} = -(C(j, i) qa_p + S(p, i) ba_j),  S(p, i) = d_p' r_i,
  //   qa_p = [d_p - Phi E_p; -sqrt(ridge) E_p],  E_p = G^-1 Phi' d_p,
  //   ba_j = [Phi G^-1 e_j; sqrt(ridge) G^-1 e_j].
  // qa_p is orthogonal to the augmented basis and ba_j lies in it, and ba_j' ba_k = G^-1(j, k),
  // so J'J = (qa_p' qa_q) (C C')(j, k) + G^-1(j, k) (S S')(p, q): Kaufman's term plus the one
  // it drops, without forming J.
  const int hidden = hidden_neurons_;
  derivative_residual_.noalias() = derivative_.transpose().lazyProduct(weighted_residual_);  // S
  for (int p = 0; p < 2 * hidden; ++p) {
    // Equals J' r: the ba_j terms vanish against a residual orthogonal to the basis.
    gradient(p) = -derivative_residual_.row(p).dot(weighted_coefficients_.row(p / 2));
  }
  basis_derivative_.noalias() = basis_.transpose().lazyProduct(derivative_);
  gram_factor_.solveInPlace(basis_derivative_);  // E
  projected_derivative_ = derivative_;
  projected_derivative_.noalias() -= basis_.lazyProduct(basis_derivative_);  // d_p - Phi E_p
  scaled_basis_derivative_.noalias() = ridge_.asDiagonal() * basis_derivative_;
  inverse_gram_columns_.setZero();
  for (int j = 0; j < hidden; ++j) inverse_gram_columns_(j, j) = 1.0;
  gram_factor_.solveInPlace(inverse_gram_columns_);  // G^-1 e_j
  for (int p = 0; p < 2 * hidden; ++p) {
    const int j = p / 2;
    for (int q = p; q < 2 * hidden; ++q) {
      const int k = q / 2;
      const double projected = projected_derivative_.col(p).dot(projected_derivative_.col(q)) +
                               basis_derivative_.col(p).dot(scaled_basis_derivative_.col(q));
      const double coefficients = weighted_coefficients_.row(j).dot(weighted_coefficients_.row(k));
      const double correlations = derivative_residual_.row(p).dot(derivative_residual_.row(q));
      gauss_newton(p, q) = gauss_newton(q, p) =
          projected * coefficients + inverse_gram_columns_(j, k) * correlations;
    }
  }
}

void TanhProjectionFit::jacobian(Eigen::MatrixXd* jacobian) const {
  // J column by column from the formula in derivatives() (after costAndDerivatives).
  const int hidden = hidden_neurons_;
  const int linear = linearParameterCount();
  const Eigen::Index samples = tau_.size();
  const Eigen::MatrixXd basis_inverse_gram = basis_ * inverse_gram_columns_;
  jacobian->resize(kStateSize * (samples + linear), 2 * hidden);
  for (int p = 0; p < 2 * hidden; ++p) {
    const int j = p / 2;
    for (int i = 0; i < kStateSize; ++i) {
      const double coefficient = weighted_coefficients_(j, i);
      const double correlation = derivative_residual_(p, i);
      jacobian->col(p).segment(i * samples, samples) =
          -coefficient * projected_derivative_.col(p) - correlation * basis_inverse_gram.col(j);
      jacobian->col(p).segment(kStateSize * samples + i * linear, linear) =
          -sqrt_ridge_.cwiseProduct(correlation * inverse_gram_columns_.col(j) -
                                    coefficient * basis_derivative_.col(p));
    }
  }
}

void TanhProjectionFit::stackedResidual(Eigen::VectorXd* residual) const {
  const Eigen::Index samples = tau_.size();
  const int linear = linearParameterCount();
  residual->resize(kStateSize * (samples + linear));
  for (int i = 0; i < kStateSize; ++i) {
    residual->segment(i * samples, samples) = weighted_residual_.col(i);
    residual->segment(kStateSize * samples + i * linear, linear) =
        -sqrt_ridge_.cwiseProduct(weighted_coefficients_.col(i));
  }
}

double TanhProjectionFit::costAndDerivatives(const Eigen::Ref<const Eigen::VectorXd>& theta,
                                             Eigen::Ref<Eigen::VectorXd> gradient,
                                             Eigen::Ref<Eigen::MatrixXd> gauss_newton) {
  assert(theta.size() == nonlinearParameterCount());
  if (!evaluateBasis(theta, true)) return std::numeric_limits<double>::infinity();
  const double value = solveLinear();
  if (!std::isfinite(value)) return value;
  derivatives(gradient, gauss_newton);
  return value;
}

void TanhProjectionFit::projectSlopes(Eigen::Ref<Eigen::VectorXd> theta) const {
  for (int j = 0; j < hidden_neurons_; ++j) {
    theta(2 * j) = std::clamp(theta(2 * j), -max_abs_slope_, max_abs_slope_);
  }
}

TanhProjectionFit::Result TanhProjectionFit::minimise(Eigen::Ref<Eigen::VectorXd> theta,
                                                      int max_iterations) {
  Result result;
  projectSlopes(theta);
  double current = costAndDerivatives(theta, gradient_, gauss_newton_);
  result.cost = current;
  if (!std::isfinite(current)) return result;
  double damping = kInitialDamping;
  double damping_growth = 2.0;
  bool workspace_matches_theta = true;
  while (result.iterations < max_iterations) {
    const double diagonal_floor = 1e-12 * std::max(gauss_newton_.diagonal().maxCoeff(), 1e-300);
    damped_ = gauss_newton_;
    damped_.diagonal().array() += damping * (gauss_newton_.diagonal().array() + diagonal_floor);
    damped_factor_.compute(damped_);
    if (damped_factor_.info() != Eigen::Success) {
      damping *= damping_growth;
      damping_growth *= 2.0;
      if (damping > kMaxDamping) break;
      continue;
    }
    step_ = -gradient_;
    damped_factor_.solveInPlace(step_);
    trial_ = theta + step_;
    projectSlopes(trial_);
    step_ = trial_ - theta;
    ++result.iterations;
    // The trial's basis derivatives come almost free with its tanh values, and an accepted
    // trial then needs only the Jacobian.
    const double trial_cost =
        evaluateBasis(trial_, true) ? solveLinear() : std::numeric_limits<double>::infinity();
    workspace_matches_theta = false;
    curvature_step_.noalias() = gauss_newton_ * step_;
    const double predicted_decrease = -(gradient_.dot(step_) + 0.5 * step_.dot(curvature_step_));
    if (trial_cost < current) {
      const double decrease = current - trial_cost;
      const double ratio = predicted_decrease > 0.0 ? decrease / predicted_decrease : 1.0;
      theta = trial_;
      current = trial_cost;
      derivatives(gradient_, gauss_newton_);
      workspace_matches_theta = true;
      damping *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3));
      damping_growth = 2.0;
      if (decrease <= kRelativeDecreaseTolerance * current) {
        result.converged = true;
        break;
      }
    } else {
      damping *= damping_growth;
      damping_growth *= 2.0;
      if (damping > kMaxDamping) {
        result.converged = true;  // no descent left at any step length we would take
        break;
      }
    }
  }
  if (!workspace_matches_theta) current = cost(theta);
  result.cost = current;
  return result;
}

void TanhProjectionFit::coefficients(Eigen::MatrixXd* coefficients) const {
  *coefficients = weighted_coefficients_ * sqrt_weights_.cwiseInverse().asDiagonal();
}

void TanhProjectionFit::residual(Eigen::MatrixXd* residual) const {
  *residual = weighted_residual_ * sqrt_weights_.cwiseInverse().asDiagonal();
}

double TanhProjectionFit::positionRms() const {
  const double squared_sum =
      weighted_residual_.col(kX).squaredNorm() / (sqrt_weights_(kX) * sqrt_weights_(kX)) +
      weighted_residual_.col(kY).squaredNorm() / (sqrt_weights_(kY) * sqrt_weights_(kY));
  return std::sqrt(squared_sum / static_cast<double>(tau_.size()));
}

}  // namespace dnmpc
