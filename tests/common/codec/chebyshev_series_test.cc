#include "common/codec/chebyshev_series.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dnmpc {
namespace {

TEST(ChebyshevSeriesTest, ClenshawMatchesTheTrigonometricDefinition) {
  std::srand(5);
  const StateCoefficients coefficients = StateCoefficients::Random(kStateSize, 14);
  for (double tau : {-1.0, -0.77, -0.1, 0.0, 0.33, 0.9, 1.0}) {
    State expected = State::Zero();
    for (int m = 0; m < coefficients.cols(); ++m) {
      expected += coefficients.col(m) * std::cos(m * std::acos(tau));  // T_m(cos t) = cos(m t)
    }
    EXPECT_LT((evaluateChebyshevSeries(coefficients, tau) - expected).cwiseAbs().maxCoeff(), 1e-12)
        << tau;
  }
}

TEST(ChebyshevSeriesTest, BasisMatchesTheSeries) {
  const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(9, -1.0, 1.0);
  for (int count : {1, 2, 5}) {
    Eigen::MatrixXd basis;
    chebyshevBasis(tau, count, &basis);
    ASSERT_EQ(basis.rows(), tau.size());
    ASSERT_EQ(basis.cols(), count);
    for (int m = 0; m < count; ++m) {
      StateCoefficients unit = StateCoefficients::Zero(kStateSize, count);
      unit(0, m) = 1.0;
      for (Eigen::Index k = 0; k < tau.size(); ++k) {
        EXPECT_NEAR(basis(k, m), evaluateChebyshevSeries(unit, tau(k))(0), 1e-14);
      }
    }
  }
}

}  // namespace
}  // namespace dnmpc
