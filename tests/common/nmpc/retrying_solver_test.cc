// RetryingSolver: when the first solver fails, the same problem is solved once more with the
// second, from the same starting point; the counts add up; a time-limit stop is not repeated.
#include "common/nmpc/retrying_solver.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dnmpc {
namespace {

// min (z - 1)^2 over one unbounded variable, from z = 5.
class Parabola final : public NonlinearProgram {
 public:
  NlpDimensions dimensions() const override { return {1, 0, 0, 1}; }
  void bounds(Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper,
              Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override {
    lower(0) = -1e20;
    upper(0) = 1e20;
  }
  void startingPoint(Eigen::Ref<Eigen::VectorXd> z) const override { z(0) = 5.0; }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& z) override {
    return (z(0) - 1.0) * (z(0) - 1.0);
  }
  void objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                         Eigen::Ref<Eigen::VectorXd> gradient) override {
    gradient(0) = 2.0 * (z(0) - 1.0);
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) override {
  }
  void jacobianStructure(Eigen::Ref<Eigen::VectorXi>, Eigen::Ref<Eigen::VectorXi>) const override {}
  void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd>) override {}
  void hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                        Eigen::Ref<Eigen::VectorXi> columns) const override {
    rows(0) = 0;
    columns(0) = 0;
  }
  void hessianValues(const Eigen::Ref<const Eigen::VectorXd>&, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>&,
                     Eigen::Ref<Eigen::VectorXd> values) override {
    values(0) = 2.0 * objective_factor;
  }
};

// Answers with a fixed status and solution, and records what it was started from.
class ScriptedSolver final : public NlpSolver {
 public:
  ScriptedSolver(SolveStatus status, double value, int iterations, std::vector<double>* starts)
      : status_(status), value_(value), iterations_(iterations), starts_(starts) {}
  SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) override {
    solution->resize(problem.dimensions().variables);
    problem.startingPoint(*solution);
    starts_->push_back((*solution)(0));
    (*solution)(0) = value_;
    SolveResult r;
    r.status = status_;
    r.iterations = iterations_;
    r.solve_time_s = 0.01 * iterations_;
    r.message = "scripted " + std::to_string(static_cast<int>(status_));
    return r;
  }

 private:
  SolveStatus status_;
  double value_;
  int iterations_;
  std::vector<double>* starts_;
};

struct Outcome {
  SolveResult result;
  Eigen::VectorXd solution;
  std::vector<double> first_starts, second_starts;
};

Outcome run(SolveStatus first_status, double first_value, double retry_within_s = 0.0) {
  Outcome o;
  RetryingSolver solver(
      std::make_unique<ScriptedSolver>(first_status, first_value, 7, &o.first_starts),
      std::make_unique<ScriptedSolver>(SolveStatus::kOptimal, 1.0, 4, &o.second_starts),
      retry_within_s);
  Parabola problem;
  o.result = solver.solve(problem, &o.solution);
  return o;
}

TEST(RetryingSolverTest, AConvergedSolveIsNotRepeated) {
  const Outcome o = run(SolveStatus::kAcceptable, 1.001);
  EXPECT_TRUE(o.second_starts.empty());
  EXPECT_EQ(o.result.retries, 0);
  EXPECT_EQ(o.result.status, SolveStatus::kAcceptable);
  EXPECT_EQ(o.result.iterations, 7);
  EXPECT_DOUBLE_EQ(o.solution(0), 1.001);
}

TEST(RetryingSolverTest, AFailedSolveIsRepeatedFromTheSameStart) {
  for (SolveStatus failed :
       {SolveStatus::kMaxIterations, SolveStatus::kInfeasible, SolveStatus::kFailed}) {
    const Outcome o = run(failed, 3.0);
    ASSERT_EQ(o.second_starts.size(), 1u);
    EXPECT_DOUBLE_EQ(o.second_starts[0], 5.0);  // the problem's start, not the failed iterate
    EXPECT_EQ(o.result.retries, 1);
    EXPECT_EQ(o.result.status, SolveStatus::kOptimal);
    EXPECT_EQ(o.result.iterations, 11);
    EXPECT_NEAR(o.result.solve_time_s, 0.11, 1e-12);
    EXPECT_DOUBLE_EQ(o.solution(0), 1.0);
    EXPECT_NE(o.result.message.find("retried after scripted"), std::string::npos)
        << o.result.message;
  }
}

TEST(RetryingSolverTest, ANonFiniteSolutionIsRepeatedEvenIfCalledOptimal) {
  const Outcome o = run(SolveStatus::kOptimal, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(o.result.retries, 1);
  EXPECT_DOUBLE_EQ(o.solution(0), 1.0);
}

TEST(RetryingSolverTest, ATimeLimitStopIsNotRepeated) {
  const Outcome o = run(SolveStatus::kTimeLimit, 3.0);
  EXPECT_TRUE(o.second_starts.empty());
  EXPECT_EQ(o.result.retries, 0);
  EXPECT_EQ(o.result.status, SolveStatus::kTimeLimit);
}

// The first solve takes 0.07 s (7 iterations of 0.01 s): with 0.05 s left for a retry there is
// none, with 0.1 s there is.
TEST(RetryingSolverTest, AFailedSolveThatTookTooLongIsNotRepeated) {
  const Outcome late = run(SolveStatus::kMaxIterations, 3.0, 0.05);
  EXPECT_TRUE(late.second_starts.empty());
  EXPECT_EQ(late.result.retries, 0);
  EXPECT_EQ(late.result.status, SolveStatus::kMaxIterations);
  const Outcome in_time = run(SolveStatus::kMaxIterations, 3.0, 0.1);
  EXPECT_EQ(in_time.result.retries, 1);
  EXPECT_EQ(in_time.result.status, SolveStatus::kOptimal);
}

TEST(RetryingSolverTest, BothSolversAreRequired) {
  std::vector<double> starts;
  EXPECT_THROW(RetryingSolver(
                   nullptr, std::make_unique<ScriptedSolver>(SolveStatus::kOptimal, 1, 1, &starts)),
               std::invalid_argument);
  EXPECT_THROW(RetryingSolver(
                   std::make_unique<ScriptedSolver>(SolveStatus::kOptimal, 1, 1, &starts), nullptr),
               std::invalid_argument);
  EXPECT_THROW(
      RetryingSolver(std::make_unique<ScriptedSolver>(SolveStatus::kOptimal, 1, 1, &starts),
                     std::make_unique<ScriptedSolver>(SolveStatus::kOptimal, 1, 1, &starts), -1.0),
      std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
