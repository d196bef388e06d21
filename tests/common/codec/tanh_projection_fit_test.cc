#include "common/codec/tanh_projection_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "common/codec/tanh_network.h"
#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

constexpr int kSamples = 51;

Eigen::VectorXd sampleTimes() { return Eigen::VectorXd::LinSpaced(kSamples, -1.0, 1.0); }

// Smooth targets that no 6-neuron network fits exactly.
Eigen::MatrixXd smoothTargets(const Eigen::VectorXd& tau) {
  Eigen::MatrixXd targets(tau.size(), kStateSize);
  for (Eigen::Index k = 0; k < tau.size(); ++k) {
    const double t = tau(k);
    targets.row(k) << 10.0 * std::sin(2.5 * t), 3.0 * std::cos(2.5 * t),
        8.0 * (1.0 - std::cos(2.5 * t)), 2.0 * std::sin(2.5 * t) + t, 2.5 * t + 0.2 * t * t,
        1.0 - 0.3 * t * t * t;
  }
  return targets;
}

Eigen::VectorXd startingTheta(int hidden) {
  Eigen::VectorXd theta(2 * hidden);
  for (int j = 0; j < hidden; ++j) {
    theta(2 * j) = 2.0 + 0.3 * j;
    theta(2 * j + 1) = -1.0 + 2.0 * (j + 0.5) / hidden;
  }
  return theta;
}

const State kWeights = (State() << 1.0, 0.1, 1.0, 0.1, 1.0, 0.1).finished();

TEST(TanhProjectionFitTest, GradientOfProjectedCostMatchesFiniteDifferences) {
  for (int hidden : {1, 3, 6}) {
    TanhProjectionFit fit(hidden, 1e-6);
    const Eigen::VectorXd tau = sampleTimes();
    fit.setProblem(tau, smoothTargets(tau), kWeights);
    const Eigen::VectorXd theta = startingTheta(hidden);
    Eigen::VectorXd gradient(2 * hidden);
    Eigen::MatrixXd gauss_newton(2 * hidden, 2 * hidden);
    fit.costAndDerivatives(theta, gradient, gauss_newton);
    const Eigen::VectorXd numeric =
        testing::numericalGradient([&](const Eigen::VectorXd& t) { return fit.cost(t); }, theta);
    EXPECT_LT((numeric - gradient).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + gradient.norm()))
        << "hidden " << hidden << "\nanalytic " << gradient.transpose() << "\nnumeric "
        << numeric.transpose();
  }
}

TEST(TanhProjectionFitTest, JacobianOfProjectedResidualMatchesFiniteDifferences) {
  for (double ridge : {0.0, 1e-4}) {
    const int hidden = 4;
    TanhProjectionFit fit(hidden, ridge);
    const Eigen::VectorXd tau = sampleTimes();
    fit.setProblem(tau, smoothTargets(tau), kWeights);
    const Eigen::VectorXd theta = startingTheta(hidden);
    Eigen::VectorXd gradient(2 * hidden);
    Eigen::MatrixXd gauss_newton(2 * hidden, 2 * hidden);
    const double cost = fit.costAndDerivatives(theta, gradient, gauss_newton);
    Eigen::MatrixXd jacobian;
    fit.jacobian(&jacobian);
    Eigen::VectorXd residual;
    fit.stackedResidual(&residual);
    EXPECT_NEAR(cost, 0.5 * residual.squaredNorm(), 1e-12 * cost);
    const Eigen::MatrixXd numeric = testing::numericalJacobian(
        [&](const Eigen::VectorXd& t) -> Eigen::VectorXd {
          fit.cost(t);
          Eigen::VectorXd r;
          fit.stackedResidual(&r);
          return r;
        },
        theta);
    EXPECT_LT((numeric - jacobian).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + jacobian.norm()))
        << "ridge " << ridge;
    EXPECT_LT((jacobian.transpose() * residual - gradient).cwiseAbs().maxCoeff(),
              1e-9 * (1.0 + gradient.norm()));
    EXPECT_LT((jacobian.transpose() * jacobian - gauss_newton).cwiseAbs().maxCoeff(),
              1e-9 * (1.0 + gauss_newton.norm()));
  }
}

TEST(TanhProjectionFitTest, GaussNewtonMatrixIsSymmetricPositiveSemidefinite) {
  const int hidden = 6;
  TanhProjectionFit fit(hidden, 1e-8);
  const Eigen::VectorXd tau = sampleTimes();
  fit.setProblem(tau, smoothTargets(tau), kWeights);
  Eigen::VectorXd gradient(2 * hidden);
  Eigen::MatrixXd gauss_newton(2 * hidden, 2 * hidden);
  fit.costAndDerivatives(startingTheta(hidden), gradient, gauss_newton);
  EXPECT_LT((gauss_newton - gauss_newton.transpose()).cwiseAbs().maxCoeff(),
            1e-10 * gauss_newton.cwiseAbs().maxCoeff());
  const Eigen::VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gauss_newton).eigenvalues();
  EXPECT_GE(eigenvalues.minCoeff(), -1e-9 * eigenvalues.maxCoeff());
  // Gauss-Newton's curvature along the gradient must agree in sign with descent.
  EXPECT_GT(gradient.dot(gauss_newton * gradient), 0.0);
}

TEST(TanhProjectionFitTest, LinearCoefficientsAreLeastSquaresOptimal) {
  const int hidden = 4;
  TanhProjectionFit fit(hidden, 0.0);
  const Eigen::VectorXd tau = sampleTimes();
  const Eigen::MatrixXd targets = smoothTargets(tau);
  fit.setProblem(tau, targets, State::Ones());
  const Eigen::VectorXd theta = startingTheta(hidden);
  const double cost = fit.cost(theta);
  Eigen::MatrixXd coefficients, residual;
  fit.coefficients(&coefficients);
  fit.residual(&residual);
  // Rebuild the model from the coefficients: it reproduces the residual ...
  Eigen::MatrixXd basis(kSamples, hidden + 2);
  for (int j = 0; j < hidden; ++j) {
    basis.col(j) = (theta(2 * j) * tau.array() + theta(2 * j + 1)).tanh().matrix();
  }
  basis.col(hidden).setOnes();
  basis.col(hidden + 1) = tau;
  EXPECT_LT((targets - basis * coefficients - residual).cwiseAbs().maxCoeff(), 1e-9);
  // ... which is orthogonal to the basis (normal equations), and the cost is half its norm.
  EXPECT_LT((basis.transpose() * residual).cwiseAbs().maxCoeff(), 1e-6);
  // (plus a negligible ridge that only keeps the normal equations definite).
  EXPECT_NEAR(cost, 0.5 * residual.squaredNorm(), 1e-6 * (1.0 + cost));
}

TEST(TanhProjectionFitTest, RecoversARepresentableTrajectory) {
  // Targets made by a network plus trend: from a perturbed start the fit must drive the
  // residual to ~0 (LM converges locally; global search is the encoder's cold starts).
  const int hidden = 3;
  const Eigen::VectorXd tau = sampleTimes();
  Eigen::VectorXd generating(2 * hidden);
  generating << 3.0, -1.5, 4.0, 0.0, 3.5, 2.0;  // distinct neurons: a well-posed fit
  Eigen::MatrixXd targets(kSamples, kStateSize);
  for (Eigen::Index k = 0; k < kSamples; ++k) {
    for (int i = 0; i < kStateSize; ++i) {
      double value = 0.5 * i + (i - 2.0) * tau(k);
      for (int j = 0; j < hidden; ++j) {
        value += (1.0 + i + j) * std::tanh(generating(2 * j) * tau(k) + generating(2 * j + 1));
      }
      targets(k, i) = value;
    }
  }
  TanhProjectionFit fit(hidden, 0.0);
  fit.setProblem(tau, targets, State::Ones());
  Eigen::VectorXd theta = generating;
  theta << 3.3, -1.35, 3.6, 0.1, 3.85, 2.2;
  const double initial = fit.cost(theta);
  const TanhProjectionFit::Result result = fit.minimise(theta, 200);
  EXPECT_TRUE(result.converged);
  // (the floor is the tiny ridge on the bias and trend coefficients)
  EXPECT_LT(result.cost, 1e-6 * initial);
  EXPECT_LT(fit.positionRms(), 1e-4);
  EXPECT_GT(result.iterations, 0);
}

TEST(TanhProjectionFitTest, SlopeLimitHoldsDuringMinimisation) {
  // Unbounded, this start lets a neuron escape into a step between samples (slope ~ 760).
  const int hidden = 3;
  const Eigen::VectorXd tau = sampleTimes();
  TanhProjectionFit fit(hidden, 0.0);
  fit.setProblem(tau, smoothTargets(tau), State::Ones());
  fit.setSlopeLimit(25.0);
  Eigen::VectorXd theta = startingTheta(hidden);
  theta(0) = 40.0;  // starts beyond the limit: projected first
  fit.minimise(theta, 200);
  for (int j = 0; j < hidden; ++j) EXPECT_LE(std::abs(theta(2 * j)), 25.0);
}

TEST(TanhProjectionFitTest, MinimiseNeverIncreasesTheCost) {
  const int hidden = 6;
  TanhProjectionFit fit(hidden);
  const Eigen::VectorXd tau = sampleTimes();
  fit.setProblem(tau, smoothTargets(tau), kWeights);
  Eigen::VectorXd theta = startingTheta(hidden);
  double previous = fit.cost(theta);
  for (int round = 0; round < 5; ++round) {
    const TanhProjectionFit::Result result = fit.minimise(theta, 5);
    EXPECT_LE(result.cost, previous);
    EXPECT_NEAR(result.cost, fit.cost(theta), 1e-12 * (1.0 + result.cost));
    previous = result.cost;
  }
}

}  // namespace
}  // namespace dnmpc
