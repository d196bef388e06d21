#include "common/terminal/terminal_ingredients.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include "common/core/angles.h"
#include "common/settings/setting_names.h"
#include "common/terminal/discrete_lqr.h"
#include "common/terminal/nonlinear_terminal_check.h"
#include "common/terminal/terminal_set.h"

namespace dnmpc {
namespace {

constexpr double kMaxThrustN = 6.0;
constexpr double kMaxYawRateRadps = 1.0;

const VehicleModel& model() {
  static const VehicleModel instance(VehicleParameters{}, 0.1);
  return instance;
}

// Section V: Q = 0.1 diag(1,1,10,1,10,1), R = 0.01 I, a follower with two follower
// neighbours: S_sum = 2 * 0.25 Q.
StateMatrix stateWeight() {
  return (Eigen::Matrix<double, 6, 1>() << 0.1, 0.1, 1.0, 0.1, 1.0, 0.1).finished().asDiagonal();
}
InputWeight inputWeight() { return 0.01 * InputWeight::Identity(); }
StateMatrix neighbourWeightSum() { return 0.5 * stateWeight(); }

TerminalIngredients design(TerminalMethod method, double speed_mps) {
  return designTerminalIngredients(model(), speed_mps, stateWeight(), inputWeight(),
                                   neighbourWeightSum(), kMaxThrustN, kMaxYawRateRadps, method);
}

// Points e with e' Q_f e = level, from a fixed seed.
std::vector<State> boundaryPoints(const StateMatrix& terminal_weight, double level, int count,
                                  unsigned seed) {
  const StateMatrix whitening = StateMatrix(terminal_weight.llt().matrixL()).inverse().transpose();
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<State> points;
  for (int i = 0; i < count; ++i) {
    State z;
    for (int j = 0; j < kStateSize; ++j) z(j) = normal(generator);
    points.push_back(std::sqrt(level) * whitening * z.normalized());
  }
  return points;
}

using DesignCase = std::tuple<TerminalMethod, double>;

class TerminalDesignTest : public ::testing::TestWithParam<DesignCase> {
 protected:
  void SetUp() override {
    const auto& [method, speed_mps] = GetParam();
    ingredients_ = design(method, speed_mps);
    cruise_ = linearizeAtCruise(model(), speed_mps);
  }
  TerminalIngredients ingredients_;
  CruiseLinearization cruise_;
};

TEST_P(TerminalDesignTest, LyapunovResidualIsNegativeSemidefinite) {
  const StateMatrix residual = terminalLyapunovResidual(cruise_.A, cruise_.B, ingredients_.gain,
                                                        ingredients_.terminal_weight, stateWeight(),
                                                        inputWeight(), neighbourWeightSum());
  const auto eigenvalues = Eigen::SelfAdjointEigenSolver<StateMatrix>(residual).eigenvalues();
  EXPECT_LE(eigenvalues.maxCoeff(), 0.0);
  // With margin delta the residual is at most -delta (Q + S_sum): here -1 * 0.15.
  EXPECT_LT(eigenvalues.maxCoeff(), -0.99 * TerminalDesignSettings().lyapunov_margin * 0.15);
  EXPECT_DOUBLE_EQ(ingredients_.lyapunov_max_eigenvalue, eigenvalues.maxCoeff());
  EXPECT_LT(
      Eigen::EigenSolver<StateMatrix>(ingredients_.closed_loop).eigenvalues().cwiseAbs().maxCoeff(),
      1.0);
}

TEST_P(TerminalDesignTest, ConstraintsHoldOnTheEllipsoid) {
  ASSERT_GT(ingredients_.level, 0.0);
  ASSERT_LE(ingredients_.level, ingredients_.linear_level);
  // Closed form: the support of each constraint at the closed-form level is within its bound
  // and one of them is active (the level is the largest admissible one).
  const Eigen::Vector3d support =
      terminalSetSupport(ingredients_.gain, ingredients_.terminal_weight, ingredients_.linear_level,
                         ingredients_.cruise_input);
  EXPECT_LE(support(0), kMaxThrustN * (1 + 1e-12));
  EXPECT_LE(support(1), kMaxThrustN * (1 + 1e-12));
  EXPECT_LE(support(2), kMaxYawRateRadps * (1 + 1e-12));
  EXPECT_NEAR(std::max((support.head<2>() / kMaxThrustN).maxCoeff(), support(2) / kMaxYawRateRadps),
              1.0, 1e-9);
  // Sampled boundary points of the closed-form set.
  for (const State& error :
       boundaryPoints(ingredients_.terminal_weight, ingredients_.linear_level, 2000, 11u)) {
    const Input input = ingredients_.cruise_input + ingredients_.gain * error;
    EXPECT_LE(input.cwiseAbs().maxCoeff(), kMaxThrustN * (1 + 1e-12));
    EXPECT_LE(std::abs(error(kOmega)), kMaxYawRateRadps * (1 + 1e-12));
  }
}

// The terminal condition on the nonlinear model at points the design's check never sampled.
TEST_P(TerminalDesignTest, NonlinearTerminalConditionHoldsOnFreshSamples) {
  const StateMatrix stage_weight = stateWeight() + neighbourWeightSum();
  for (double fraction : {1.0, 0.7, 0.3, 0.05}) {
    for (const State& error :
         boundaryPoints(ingredients_.terminal_weight, fraction * ingredients_.level, 500, 23u)) {
      EXPECT_LE(nonlinearTerminalResidual(model(), cruise_, ingredients_.gain,
                                          ingredients_.terminal_weight, stage_weight, inputWeight(),
                                          error),
                1e-12 * ingredients_.level);
    }
  }
}

// The nonlinear model under u = u0 + K e from states inside X_f, in the error coordinates of a
// reference cruising at v0: the error stays in X_f, the constraints hold and it converges.
TEST_P(TerminalDesignTest, NonlinearClosedLoopStaysInTheSetAndConverges) {
  const std::vector<State> starts =
      boundaryPoints(ingredients_.terminal_weight, 0.999 * ingredients_.level, 60, 5u);
  for (const State& start : starts) {
    State reference = cruise_.cruise_state;
    State state = reference + start;
    double previous_value = start.dot(ingredients_.terminal_weight * start);
    for (int k = 0; k < 600; ++k) {
      State error = state - reference;
      error(kTheta) = wrapAngle(error(kTheta));
      const double value = error.dot(ingredients_.terminal_weight * error);
      ASSERT_LE(value, ingredients_.level) << "left X_f at step " << k;
      ASSERT_LE(value, previous_value + 1e-14 * ingredients_.level);  // strictly decreasing
      previous_value = value;
      const Input input = ingredients_.cruise_input + ingredients_.gain * error;
      ASSERT_LE(input.cwiseAbs().maxCoeff(), kMaxThrustN);
      ASSERT_LE(std::abs(state(kOmega)), kMaxYawRateRadps);
      state = model().step(state, input);
      reference = model().step(reference, ingredients_.cruise_input);
    }
    State error = state - reference;
    error(kTheta) = wrapAngle(error(kTheta));
    EXPECT_LT(error.norm(), 1e-6 * std::max(1.0, start.norm()));
  }
}

std::string designCaseName(const ::testing::TestParamInfo<DesignCase>& info) {
  return settingName(std::get<0>(info.param)) + "_v" +
         std::to_string(static_cast<int>(std::get<1>(info.param))) + "mps";
}

INSTANTIATE_TEST_SUITE_P(BothMethods, TerminalDesignTest,
                         ::testing::Combine(::testing::Values(TerminalMethod::kLqr,
                                                              TerminalMethod::kLmi),
                                            ::testing::Values(1.0, 3.0, 10.0)),
                         designCaseName);

// Measured (printed): the LMI gains 2.6 to 3.6 in ln(volume) over the LQR set on the
// constraints alone, and loses after the nonlinear check (its gentler K admits larger heading
// and thrust errors, where the thrust-heading coupling is strongest).
TEST(TerminalIngredients, LmiSetIsAtLeastTheLqrSetOnTheConstraints) {
  for (double speed_mps : {1.0, 3.0, 10.0}) {
    const TerminalIngredients lqr = design(TerminalMethod::kLqr, speed_mps);
    const TerminalIngredients lmi = design(TerminalMethod::kLmi, speed_mps);
    std::printf(
        "v0 %4.1f m/s  ln vol: constraints lqr %.3f lmi %.3f | nonlinear check lqr %.3f "
        "lmi %.3f\n",
        speed_mps, lqr.linear_log_volume, lmi.linear_log_volume, lqr.log_volume, lmi.log_volume);
    EXPECT_GE(lmi.linear_log_volume, lqr.linear_log_volume);
    EXPECT_GT(lmi.linear_log_volume, lqr.linear_log_volume + 1.0);
    EXPECT_NEAR(lmi.volume, std::exp(lmi.log_volume), 1e-12 * lmi.volume);
    // The cap that fixes the LMI's scale: Q_f <= kappa P.
    const DiscreteLqrSolution reference = solveDiscreteLqr(
        linearizeAtCruise(model(), speed_mps).A, linearizeAtCruise(model(), speed_mps).B,
        stateWeight() + neighbourWeightSum(), inputWeight());
    const StateMatrix slack =
        TerminalDesignSettings().terminal_cost_cap * reference.cost_to_go - lmi.terminal_weight;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<StateMatrix>(slack).eigenvalues().minCoeff(),
              -1e-6 * reference.cost_to_go.norm());
  }
}

TEST(TerminalIngredients, LmiWithTheTightestCapIsTheLqrDesign) {
  TerminalDesignSettings settings;
  settings.terminal_cost_cap = (1.0 + settings.lyapunov_margin) * 1.0001;
  const TerminalIngredients lmi =
      designTerminalIngredients(model(), 3.0, stateWeight(), inputWeight(), neighbourWeightSum(),
                                kMaxThrustN, kMaxYawRateRadps, TerminalMethod::kLmi, settings);
  const TerminalIngredients lqr = design(TerminalMethod::kLqr, 3.0);
  EXPECT_NEAR(lmi.linear_log_volume, lqr.linear_log_volume, 1e-2);
  EXPECT_LT((lmi.gain - lqr.gain).norm(), 2e-2 * lqr.gain.norm());
  EXPECT_LT((lmi.terminal_weight - lqr.terminal_weight).norm(), 2e-2 * lqr.terminal_weight.norm());
}

// The law is applied in the reference's frame; the dynamics are rotation equivariant, so the
// error trajectory does not depend on the reference heading.
TEST(TerminalIngredients, LawInTheReferenceFrameIsRotationEquivariant) {
  const TerminalIngredients ingredients = design(TerminalMethod::kLqr, 3.0);
  const auto frame = [](double heading_rad) {
    StateMatrix rotation = StateMatrix::Identity();  // world = rotation * frame
    const double c = std::cos(heading_rad);
    const double s = std::sin(heading_rad);
    for (int pair : {0, 1}) {  // (x, y) and (vx, vy): indices (0, 2) and (1, 3)
      rotation(pair, pair) = c;
      rotation(pair, pair + 2) = -s;
      rotation(pair + 2, pair) = s;
      rotation(pair + 2, pair + 2) = c;
    }
    return rotation;
  };
  State start_error;
  start_error << 0.05, -0.1, 0.03, 0.02, -0.04, 0.05;
  const auto simulate = [&](double heading_rad) {
    const StateMatrix rotation = frame(heading_rad);
    State reference = State::Zero();
    reference(kVx) = 3.0 * std::cos(heading_rad);
    reference(kVy) = 3.0 * std::sin(heading_rad);
    reference(kTheta) = heading_rad;
    State state = reference + rotation * start_error;
    for (int k = 0; k < 40; ++k) {
      State error = rotation.transpose() * (state - reference);
      error(kTheta) = wrapAngle(error(kTheta));
      state = model().step(state, ingredients.cruise_input + ingredients.gain * error);
      reference = model().step(reference, ingredients.cruise_input);
    }
    State error = rotation.transpose() * (state - reference);
    error(kTheta) = wrapAngle(error(kTheta));
    return error;
  };
  const State straight = simulate(0.0);
  for (double heading_rad : {0.7, -2.0, 3.0}) {
    EXPECT_LT((simulate(heading_rad) - straight).norm(), 1e-10);
  }
}

TEST(TerminalIngredients, RejectsBadInput) {
  EXPECT_THROW(design(TerminalMethod::kLqr, 0.0), std::invalid_argument);  // uncontrollable at rest
  EXPECT_THROW(design(TerminalMethod::kLmi, 0.0), std::invalid_argument);
  EXPECT_THROW(design(static_cast<TerminalMethod>(7), 3.0), std::invalid_argument);  // a cast
  // 40 m/s needs 6 N per thruster: no margin left for K e.
  EXPECT_THROW(design(TerminalMethod::kLqr, 40.0), std::invalid_argument);
  TerminalDesignSettings settings;
  settings.terminal_cost_cap = 1.5;  // below 1 + lyapunov_margin
  EXPECT_THROW(
      designTerminalIngredients(model(), 3.0, stateWeight(), inputWeight(), neighbourWeightSum(),
                                kMaxThrustN, kMaxYawRateRadps, TerminalMethod::kLmi, settings),
      std::invalid_argument);
  StateMatrix indefinite = stateWeight();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(
      designTerminalIngredients(model(), 3.0, indefinite, inputWeight(), neighbourWeightSum(),
                                kMaxThrustN, kMaxYawRateRadps, TerminalMethod::kLqr),
      std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
