// Fallback: when the solver fails, the applied input is finite, within the thrust bounds and
// keeps the yaw rate within its bound; the failure is reported, never hidden.
#include "common/nmpc/local_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/ipopt/ipopt_solver.h"
#include "tests/support/straight_line.h"

namespace dnmpc {
namespace {

class FailingSolver final : public NlpSolver {
 public:
  SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) override {
    solution->setConstant(problem.dimensions().variables, std::numeric_limits<double>::quiet_NaN());
    ++calls;
    SolveResult r;
    r.status = SolveStatus::kFailed;
    r.message = "Restoration_Failed";
    return r;
  }
  int calls = 0;
};

// Ends every solve at the iteration limit with the (finite) starting point: not converged.
class StallingSolver final : public NlpSolver {
 public:
  SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) override {
    solution->resize(problem.dimensions().variables);
    problem.startingPoint(*solution);
    SolveResult r;
    r.status = SolveStatus::kMaxIterations;
    r.message = "Maximum_Iterations_Exceeded";
    return r;
  }
};

LocalControllerConfig smallConfig() {
  LocalControllerConfig c = testing::straightLineConfig();
  // A deliberately aggressive law: saturated, it would spin the vehicle without the governor.
  c.problem.terminal_gain(kRight, kY) = 30.0;
  c.problem.terminal_gain(kLeft, kY) = -30.0;
  return c;
}

StateSamples straightGoal(double t0, int n, double y) {
  StateSamples goal = StateSamples::Zero(kStateSize, n + 1);
  for (int k = 0; k <= n; ++k) {
    goal(kX, k) = 3.0 * (t0 + 0.1 * k);
    goal(kVx, k) = 3.0;
    goal(kY, k) = y;
  }
  return goal;
}

TEST(LocalControllerTest, SolverFailuresFallBackToBoundedInputs) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  auto solver = std::make_unique<FailingSolver>();
  FailingSolver* failing = solver.get();
  LocalController controller(model, smallConfig(), std::move(solver));
  State x = State::Zero();
  x(kVx) = 3.0;
  for (int step = 0; step < 30; ++step) {
    const ControlStep out = controller.step(x, straightGoal(0.1 * step, 20, -8.0), {});
    EXPECT_EQ(out.solve.status, SolveStatus::kFailed);
    EXPECT_EQ(out.fallback, FallbackReason::kNonFinite);
    EXPECT_EQ(out.fallback_plan,
              step == 0 ? FallbackPlan::kAuxiliaryLaw : FallbackPlan::kShiftedPreviousPlan);
    ASSERT_TRUE(out.applied_input.allFinite());
    EXPECT_LE(out.applied_input.cwiseAbs().maxCoeff(), 6.0 + 1e-12);
    x = model.step(x, out.applied_input);
    EXPECT_LE(std::abs(x(kOmega)), 1.0 + 1e-9) << "step " << step;
    EXPECT_TRUE(out.plan.states.allFinite());
  }
  EXPECT_EQ(failing->calls, 30);
}

// A finite solve that did not converge (kNotConverged): the shifted previous plan is applied,
// after the auxiliary law at the first step.
TEST(LocalControllerTest, UnconvergedSolvesApplyTheShiftedPreviousPlan) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  LocalController controller(model, smallConfig(), std::make_unique<StallingSolver>());
  State x = State::Zero();
  x(kVx) = 3.0;
  ControlStep previous;
  for (int step = 0; step < 5; ++step) {
    const ControlStep out = controller.step(x, straightGoal(0.1 * step, 20, -2.0), {});
    EXPECT_EQ(out.solve.status, SolveStatus::kMaxIterations);
    EXPECT_EQ(out.fallback, FallbackReason::kNotConverged);
    EXPECT_EQ(out.fallback_plan,
              step == 0 ? FallbackPlan::kAuxiliaryLaw : FallbackPlan::kShiftedPreviousPlan);
    EXPECT_LE(out.applied_input.cwiseAbs().maxCoeff(), 6.0 + 1e-12);
    if (step > 0) {
      for (int k = 1; k + 1 < previous.plan.inputs.cols(); ++k) {
        EXPECT_EQ(out.plan.inputs.col(k), previous.plan.inputs.col(k + 1)) << "k = " << k;
      }
    }
    previous = out;
    x = model.step(x, out.applied_input);
  }
}

TEST(LocalControllerTest, IpoptTracksAStraightReferenceWithinBounds) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  LocalControllerConfig config = smallConfig();
  config.problem.terminal_gain.setZero();
  LocalController controller(model, config, std::make_unique<IpoptSolver>());
  State x = State::Zero();
  x(kVx) = 3.0;
  x(kY) = 2.0;
  for (int step = 0; step < 60; ++step) {
    const ControlStep out = controller.step(x, straightGoal(0.1 * step, 20, 0.0), {});
    EXPECT_TRUE(isConverged(out.solve.status)) << out.solve.message;
    EXPECT_EQ(out.fallback, FallbackReason::kNone);
    EXPECT_EQ(out.fallback_plan, FallbackPlan::kNone);
    EXPECT_LE(out.applied_input.cwiseAbs().maxCoeff(), 6.0 + 1e-6);
    x = model.step(x, out.applied_input);
    EXPECT_LE(std::abs(x(kOmega)), 1.0 + 1e-6);
  }
  EXPECT_LT(std::abs(x(kY)), 0.2) << "converged onto the reference";
}

// A constant disturbance in the plant (every step adds the same velocity, roughly as a steady
// wind does): the nominal controller keeps a steady offset from its reference. Offset-free MPC
// (the model's one-step error, smoothed, added to the prediction and to the reference input's
// thrust) estimates the disturbance exactly and, along the track, brings the vehicle back to
// its reference up to the shape of the push: a jump in speed at each step's end cannot keep
// both the sampled speed and the distance per step of the reference, so about a millimetre is
// left where the nominal controller lags by centimetres. Across the track the vehicle can only
// crab, which the heading weight resists: the offset shrinks, it does not vanish.
TEST(LocalControllerTest, OffsetFreeMpcRemovesTheOffsetOfAConstantDisturbance) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  // Returns the final along-track and cross-track errors.
  const auto errorsAfter = [&](double gain, const State& push) {
    LocalControllerConfig config = smallConfig();
    config.problem.terminal_gain.setZero();
    config.disturbance_gain = gain;
    LocalController controller(model, config, std::make_unique<IpoptSolver>());
    State x = State::Zero();
    x(kVx) = 3.0;
    State estimate = State::Zero();
    constexpr int kSteps = 300;
    for (int step = 0; step < kSteps; ++step) {
      const ControlStep out = controller.step(x, straightGoal(0.1 * step, 20, 0.0), {});
      EXPECT_TRUE(isConverged(out.solve.status)) << out.solve.message;
      estimate = out.disturbance;
      x = model.step(x, out.applied_input) + push;
    }
    if (gain > 0.0) {
      EXPECT_LT((estimate - push).norm(), 1e-3 * push.norm());
    }
    return Vector2(x(kX) - 3.0 * 0.1 * kSteps, x(kY));
  };
  State headwind = State::Zero();
  headwind(kVx) = -0.03;  // m/s per step: 0.3 N against a 1 kg vehicle
  State crosswind = State::Zero();
  crosswind(kVy) = 0.03;
  const double along_nominal = std::abs(errorsAfter(0.0, headwind)(0));
  const double along_offset_free = std::abs(errorsAfter(0.5, headwind)(0));
  EXPECT_GT(along_nominal, 0.05) << "the headwind leaves an offset without the estimate";
  EXPECT_LT(along_offset_free, 0.1 * along_nominal);
  const double across_nominal = std::abs(errorsAfter(0.0, crosswind)(1));
  const double across_offset_free = std::abs(errorsAfter(0.5, crosswind)(1));
  EXPECT_LT(across_offset_free, across_nominal);
  RecordProperty("along_track_nominal_m", std::to_string(along_nominal));
  RecordProperty("along_track_offset_free_m", std::to_string(along_offset_free));
  RecordProperty("cross_track_nominal_m", std::to_string(across_nominal));
  RecordProperty("cross_track_offset_free_m", std::to_string(across_offset_free));
}

// A real-time agent that skipped late steps (the vehicle held its last input meanwhile) tells
// the controller how many periods passed: the disturbance estimate compares with the model run
// that long under the held input, so an exact model estimates no disturbance, where a one-step
// comparison would mistake the skipped motion for one; the warm start is the previous plan
// shifted as far, its inputs those planned for then. Zero periods are refused.
TEST(LocalControllerTest, SkippedStepsShiftTheWarmStartAndKeepTheDisturbanceEstimate) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  LocalControllerConfig config = smallConfig();
  config.problem.terminal_gain.setZero();
  config.disturbance_gain = 0.5;
  // Two steps, then four periods with the second step's input held; returns that input and
  // the third step, told that `told` periods passed.
  auto run = [&](int told) {
    LocalController controller(model, config, std::make_unique<IpoptSolver>());
    State x = State::Zero();
    x(kVx) = 3.0;
    x(kY) = 1.0;
    const ControlStep first = controller.step(x, straightGoal(0.0, 20, 0.0), {});
    x = model.step(x, first.applied_input);
    const ControlStep second = controller.step(x, straightGoal(0.1, 20, 0.0), {});
    for (int k = 0; k < 4; ++k) x = model.step(x, second.applied_input);
    return std::make_pair(second, controller.step(x, straightGoal(0.5, 20, 0.0), {}, told));
  };
  const auto [second, told_four] = run(4);
  EXPECT_LT(told_four.disturbance.norm(), 1e-9);
  EXPECT_GT(run(1).second.disturbance.norm(), 1e-3);
  // The warm start is the previous plan shifted by four: with a solver that never converges
  // the shifted plan is what is applied, and its inputs are the previous plan's four on.
  LocalController stalling(model, smallConfig(), std::make_unique<StallingSolver>());
  State y = State::Zero();
  y(kVx) = 3.0;
  const ControlStep planned = stalling.step(y, straightGoal(0.0, 20, -2.0), {});
  for (int k = 0; k < 4; ++k) y = model.step(y, planned.applied_input);
  const ControlStep skipped = stalling.step(y, straightGoal(0.4, 20, -2.0), {}, 4);
  ASSERT_EQ(skipped.fallback, FallbackReason::kNotConverged);
  ASSERT_EQ(skipped.fallback_plan, FallbackPlan::kShiftedPreviousPlan);
  const int n = static_cast<int>(planned.plan.inputs.cols());
  for (int k = 1; k + 4 < n - 1; ++k) {  // (the first input is re-derived from the state)
    EXPECT_EQ(skipped.plan.inputs.col(k), planned.plan.inputs.col(k + 4)) << "k = " << k;
  }
  LocalController controller(model, config, std::make_unique<IpoptSolver>());
  EXPECT_THROW(controller.step(State::Zero(), straightGoal(0.0, 20, 0.0), {}, 0),
               std::invalid_argument);
}

// Constraint mode, one neighbour head on (predicted at constant velocity, no formation term):
// the plan keeps R_min + margin at every k whenever its slack is zero (the half-planes are
// sufficient), and the agent gives way to its right (south, flying east).
TEST(LocalControllerTest, SeparationConstraintsKeepTheDistanceAndPassOnTheRight) {
  LocalControllerConfig c;
  const int n = 40;
  c.problem.prediction_steps = n;
  c.problem.control_steps = n;
  c.problem.state_weight = Eigen::Matrix<double, 6, 1>(0.1, 0.1, 1, 0.1, 1, 0.1).asDiagonal();
  c.problem.input_weight = 0.01 * InputWeight::Identity();
  c.problem.terminal_weight.setZero();
  c.problem.terminal_gain.setZero();
  c.problem.terminal_level = 1e6;
  c.collision.enabled = true;
  c.collision.mode = CollisionMode::kConstraints;
  c.collision.safety_radius_m = 5.0;
  const double margin = 0.5;
  const VehicleModel model(VehicleParameters{}, 0.1);
  LocalController controller(model, c, std::make_unique<IpoptSolver>(IpoptSettings{}));

  State x = State::Zero();
  x(kVx) = 3.0;
  NeighbourInput other;
  other.id = 2;
  other.plan = StateSamples::Zero(kStateSize, n + 1);
  for (int k = 0; k <= n; ++k) {
    other.plan(kX, k) = 20.0 - 3.0 * 0.1 * k;  // meets the agent at t = 3.3 s
    other.plan(kVx, k) = -3.0;
    other.plan(kTheta, k) = 3.14159265358979;
  }
  other.alignment_m.setZero(2, n + 1);
  other.margin_m.setConstant(n + 1, margin);
  const ControlStep out = controller.step(x, straightGoal(0.0, n, 0.0), {other});

  ASSERT_TRUE(isConverged(out.solve.status)) << out.solve.message;
  EXPECT_EQ(out.collision_terms, 1);
  ASSERT_LT(out.plan.separation_slack_m, 1e-6);
  double closest = 1e300;
  int closest_k = 0;
  for (int k = 1; k <= n; ++k) {
    const double d = std::hypot(out.plan.states(kX, k) - other.plan(kX, k),
                                out.plan.states(kY, k) - other.plan(kY, k));
    EXPECT_GE(d, c.collision.safety_radius_m + margin - 1e-6) << "k = " << k;
    if (d < closest) {
      closest = d;
      closest_k = k;
    }
  }
  EXPECT_LT(out.plan.states(kY, closest_k), -1.0) << "passes on its right (south)";
}

}  // namespace
}  // namespace dnmpc
