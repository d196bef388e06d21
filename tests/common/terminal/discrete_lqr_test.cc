#include "common/terminal/discrete_lqr.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "common/terminal/cruise_linearization.h"

namespace dnmpc {
namespace {

StateMatrix sectionFiveQ() {
  return (Eigen::Matrix<double, 6, 1>() << 0.1, 0.1, 1.0, 0.1, 1.0, 0.1).finished().asDiagonal();
}

TEST(DiscreteLqr, SolvesTheRiccatiEquationOfTheCruiseLinearisation) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  for (double speed_mps : {1.0, 3.0, 10.0}) {
    const CruiseLinearization cruise = linearizeAtCruise(model, speed_mps);
    const StateMatrix M = 1.5 * sectionFiveQ();
    const InputWeight R = 0.01 * InputWeight::Identity();
    const DiscreteLqrSolution lqr = solveDiscreteLqr(cruise.A, cruise.B, M, R);
    EXPECT_LT(lqr.relative_residual, 1e-10);
    EXPECT_LT(lqr.spectral_radius, 1.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<StateMatrix>(lqr.cost_to_go).eigenvalues().minCoeff(),
              0.0);
    // Independent check: the finite-horizon Riccati recursion converges to the same P.
    StateMatrix P = M;
    for (int k = 0; k < 20000; ++k) {
      const InputWeight curvature = R + cruise.B.transpose() * P * cruise.B;
      P = cruise.A.transpose() * P * cruise.A + M -
          cruise.A.transpose() * P * cruise.B *
              curvature.ldlt().solve(cruise.B.transpose() * P * cruise.A);
    }
    EXPECT_LT((P - lqr.cost_to_go).norm(), 1e-7 * P.norm()) << "v0 " << speed_mps;
    // The gain is the minimiser of the one-step Bellman problem.
    const GainMatrix K = -(R + cruise.B.transpose() * P * cruise.B)
                              .ldlt()
                              .solve(cruise.B.transpose() * P * cruise.A);
    EXPECT_LT((K - lqr.gain).norm(), 1e-6 * K.norm());
  }
}

TEST(DiscreteLqr, LyapunovSolverSatisfiesItsEquation) {
  StateMatrix closed_loop = 0.3 * StateMatrix::Random();
  closed_loop.diagonal().array() += 0.5;
  ASSERT_LT(Eigen::EigenSolver<StateMatrix>(closed_loop).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  const StateMatrix M = sectionFiveQ();
  const StateMatrix X = solveDiscreteLyapunov(closed_loop, M);
  EXPECT_LT((closed_loop.transpose() * X * closed_loop - X + M).norm(), 1e-11 * X.norm());
}

TEST(DiscreteLqr, RejectsIndefiniteWeights) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  const CruiseLinearization cruise = linearizeAtCruise(model, 3.0);
  StateMatrix bad_q = sectionFiveQ();
  bad_q(0, 0) = -1.0;
  EXPECT_THROW(solveDiscreteLqr(cruise.A, cruise.B, bad_q, InputWeight::Identity()),
               std::invalid_argument);
  EXPECT_THROW(solveDiscreteLqr(cruise.A, cruise.B, sectionFiveQ(), InputWeight::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
