// Least-squares training of the paper's network by variable projection (Golub and Pereyra).
//
// All 6 inputs carry the same time tau, so W1 acts only through its row sums: hidden neuron j
// is tanh(a_j tau + b_j) with a_j = sum_k W1(j, k). For fixed nonlinear parameters
// theta = (a_0, b_0, a_1, b_1, ...) the rest of the model,
//   state_i(tau) = sum_j W2(i, j) tanh(a_j tau + b_j) + b2_i + trend_i tau,
// is linear, and its best coefficients solve one small (ridge) linear least-squares problem
// shared by all six states. Levenberg-Marquardt then searches only the 2H nonlinear parameters
// of the projected residual, with the exact (Golub-Pereyra) Gauss-Newton matrix: Kaufman's
// approximation drops a term that matters at the large residuals of a cold start, and here the
// full matrix costs little more (derivatives() in the .cc). The ridge
// keeps W2 small (a float32 packet cannot carry huge cancelling weights) and the normal
// equations positive definite.
//
// Model/workspace split: setProblem sizes the workspace; cost, derivatives and minimise then
// allocate nothing.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>

#include "common/core/types.h"

namespace dnmpc {

class TanhProjectionFit {
 public:
  struct Result {
    double cost = 0.0;       // projected cost at the returned theta
    int iterations = 0;      // LM steps tried (each costs one cost evaluation)
    bool converged = false;  // stopped on a negligible decrease rather than the iteration cap
  };

  // ridge: weight of |W2|^2 relative to the residual, per sample (scaled by the sample count).
  explicit TanhProjectionFit(int hidden_neurons, double ridge = 1e-8);

  int hiddenNeurons() const { return hidden_neurons_; }
  int nonlinearParameterCount() const { return 2 * hidden_neurons_; }
  // Linear coefficients per state: H hidden weights, the bias and the trend.
  int linearParameterCount() const { return hidden_neurons_ + 2; }

  // tau: sample times (normalised); targets: samples x 6; weights: per-state weight of the
  // squared residual. Allocates only when the sample count changes.
  void setProblem(const Eigen::Ref<const Eigen::VectorXd>& tau,
                  const Eigen::Ref<const Eigen::MatrixXd>& targets, const State& weights);

  // 1/2 (sum_i w_i |y_i - Phi c_i|^2 + ridge terms) at the best linear coefficients; +Inf when
  // the linear system is singular. Leaves the coefficients and residual of theta behind.
  double cost(const Eigen::Ref<const Eigen::VectorXd>& theta);
  // cost(theta) = 1/2 |r(theta)|^2 of the projected residual r, its gradient J' r and the
  // Gauss-Newton matrix J' J, J = dr/dtheta.
  double costAndDerivatives(const Eigen::Ref<const Eigen::VectorXd>& theta,
                            Eigen::Ref<Eigen::VectorXd> gradient,
                            Eigen::Ref<Eigen::MatrixXd> gauss_newton);
  // The projected residual r of the last evaluated theta: for each state i the weighted
  // residual at the samples, then for each state the ridge rows -sqrt(ridge) c_i.
  void stackedResidual(Eigen::VectorXd* residual) const;
  // J = dr/dtheta (rows as in stackedResidual) at the theta of the last costAndDerivatives.
  // For tests and diagnostics: the LM loop never forms J (see derivatives()).
  void jacobian(Eigen::MatrixXd* jacobian) const;

  // Bounds |a_j| (projected LM). A steep neuron is a step between two samples: it fits the
  // samples and is wrong in between, where receivers also sample. Default: unbounded.
  void setSlopeLimit(double max_abs_slope) { max_abs_slope_ = max_abs_slope; }
  double slopeLimit() const { return max_abs_slope_; }
  // Clamps the slopes of theta to the limit.
  void projectSlopes(Eigen::Ref<Eigen::VectorXd> theta) const;

  // Levenberg-Marquardt from *theta (projected onto the slope limit first); on return *theta is
  // the best point found and the coefficients/residual are those of *theta.
  Result minimise(Eigen::Ref<Eigen::VectorXd> theta, int max_iterations);

  // At the last evaluated theta, in state units: linear coefficients (H + 2) x 6 (rows: W2
  // transposed, b2, trend) and residual samples x 6 (target minus model).
  void coefficients(Eigen::MatrixXd* coefficients) const;
  void residual(Eigen::MatrixXd* residual) const;
  // RMS over samples of the Euclidean (x, y) residual at the last evaluated theta.
  double positionRms() const;

 private:
  // Fills basis_ (hidden columns) and derivative_ for theta; returns false on non-finite input.
  bool evaluateBasis(const Eigen::Ref<const Eigen::VectorXd>& theta, bool with_derivative);
  double solveLinear();
  void derivatives(Eigen::Ref<Eigen::VectorXd> gradient, Eigen::Ref<Eigen::MatrixXd> gauss_newton);

  int hidden_neurons_;
  double ridge_per_sample_;
  double max_abs_slope_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd tau_;
  Eigen::MatrixXd weighted_targets_;  // samples x 6, column i scaled by sqrt(w_i)
  State sqrt_weights_ = State::Ones();
  Eigen::VectorXd ridge_;  // per linear coefficient
  // Workspace.
  Eigen::MatrixXd basis_;       // Phi: samples x (H + 2): tanh columns, 1, tau
  Eigen::MatrixXd derivative_;  // samples x 2H: d(column j)/d(a_j), d(column j)/d(b_j)
  Eigen::MatrixXd gram_;        // Phi' Phi + diag(ridge)
  Eigen::LLT<Eigen::MatrixXd> gram_factor_;
  Eigen::MatrixXd weighted_coefficients_;    // (H + 2) x 6
  Eigen::MatrixXd weighted_residual_;        // samples x 6
  Eigen::MatrixXd basis_derivative_;         // (H + 2) x 2H: Phi' D, then G^-1 Phi' D
  Eigen::MatrixXd projected_derivative_;     // samples x 2H: D - Phi G^-1 Phi' D
  Eigen::MatrixXd derivative_residual_;      // 2H x 6: D' R
  Eigen::MatrixXd inverse_gram_columns_;     // (H + 2) x H: G^-1 e_j for the hidden columns
  Eigen::MatrixXd scaled_basis_derivative_;  // diag(ridge) E
  Eigen::VectorXd sqrt_ridge_;
  // LM workspace.
  Eigen::VectorXd gradient_, step_, curvature_step_, trial_;
  Eigen::MatrixXd gauss_newton_, damped_;
  Eigen::LLT<Eigen::MatrixXd> damped_factor_;
};

}  // namespace dnmpc
