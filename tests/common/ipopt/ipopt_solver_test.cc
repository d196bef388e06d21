// IpoptSolver keeps Ipopt's objects between solves of one structure (ReOptimizeTNLP with
// warm_start_same_structure): it solves exactly as new objects would, and builds them again
// when the structure, the bound pattern or Ipopt's scaling of the program changes.
#include "common/ipopt/ipopt_solver.h"

#include <gtest/gtest.h>

#include <memory>
#include <utility>

#include "common/nmpc/local_controller.h"
#include "tests/support/straight_line.h"

namespace dnmpc {
namespace {

// min 0.5 w |z - a|^2  s.t.  sum(z) = b,  lower <= z <= upper (element-wise).
class QuadraticProgram final : public NonlinearProgram {
 public:
  QuadraticProgram(Eigen::VectorXd a, double b, double w) : a_(std::move(a)), b_(b), w_(w) {
    lower_ = Eigen::VectorXd::Constant(a_.size(), -1e20);
    upper_ = Eigen::VectorXd::Constant(a_.size(), 1e20);
  }
  Eigen::VectorXd lower_, upper_;

  NlpDimensions dimensions() const override {
    const int n = static_cast<int>(a_.size());
    return {n, 1, n, n};
  }
  void bounds(Eigen::Ref<Eigen::VectorXd> zl, Eigen::Ref<Eigen::VectorXd> zu,
              Eigen::Ref<Eigen::VectorXd> gl, Eigen::Ref<Eigen::VectorXd> gu) const override {
    zl = lower_;
    zu = upper_;
    gl(0) = gu(0) = b_;
  }
  void startingPoint(Eigen::Ref<Eigen::VectorXd> z) const override {
    z = lower_.cwiseMax(0.0).cwiseMin(upper_);
  }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& z) override {
    return 0.5 * w_ * (z - a_).squaredNorm();
  }
  void objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                         Eigen::Ref<Eigen::VectorXd> gradient) override {
    gradient = w_ * (z - a_);
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& z,
                   Eigen::Ref<Eigen::VectorXd> g) override {
    g(0) = z.sum();
  }
  void jacobianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                         Eigen::Ref<Eigen::VectorXi> columns) const override {
    rows.setZero();
    for (Eigen::Index i = 0; i < columns.size(); ++i) columns(i) = static_cast<int>(i);
  }
  void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd> values) override {
    values.setOnes();
  }
  void hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                        Eigen::Ref<Eigen::VectorXi> columns) const override {
    for (Eigen::Index i = 0; i < rows.size(); ++i) rows(i) = columns(i) = static_cast<int>(i);
  }
  void hessianValues(const Eigen::Ref<const Eigen::VectorXd>&, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>&,
                     Eigen::Ref<Eigen::VectorXd> values) override {
    values.setConstant(objective_factor * w_);
  }

 private:
  Eigen::VectorXd a_;
  double b_, w_;
};

// The projection of a onto sum(z) = b (no bound active).
Eigen::VectorXd projected(const Eigen::VectorXd& a, double b) {
  return a.array() + (b - a.sum()) / static_cast<double>(a.size());
}

TEST(IpoptSolverTest, BuildsIpoptsObjectsAgainOnlyWhenTheProgramChangesShape) {
  IpoptSolver solver;
  Eigen::VectorXd z;
  const Eigen::Vector3d a(1.0, 2.0, 3.0);
  QuadraticProgram first(a, 1.0, 1.0);
  ASSERT_TRUE(isConverged(solver.solve(first, &z).status));
  EXPECT_LT((z - projected(a, 1.0)).norm(), 1e-6);
  EXPECT_EQ(solver.objectBuilds(), 1);

  const Eigen::Vector3d a2(-4.0, 0.5, 2.0);
  QuadraticProgram same_shape(a2, 5.0, 1.0);
  ASSERT_TRUE(isConverged(solver.solve(same_shape, &z).status));
  EXPECT_LT((z - projected(a2, 5.0)).norm(), 1e-6) << "kept objects, new data";
  EXPECT_EQ(solver.objectBuilds(), 1) << "same structure, bounds and scaling: kept";

  QuadraticProgram longer(Eigen::Vector4d(1.0, 2.0, 3.0, 4.0), 0.0, 1.0);
  ASSERT_TRUE(isConverged(solver.solve(longer, &z).status));
  EXPECT_LT((z - projected(Eigen::Vector4d(1.0, 2.0, 3.0, 4.0), 0.0)).norm(), 1e-6);
  EXPECT_EQ(solver.objectBuilds(), 2) << "another size";

  QuadraticProgram bounded(Eigen::Vector4d(1.0, 2.0, 3.0, 4.0), 0.0, 1.0);
  bounded.upper_(3) = 0.5;  // a bound that the kept objects do not have, and that binds
  ASSERT_TRUE(isConverged(solver.solve(bounded, &z).status));
  EXPECT_NEAR(z(3), 0.5, 1e-6);
  EXPECT_NEAR(z.sum(), 0.0, 1e-6);
  EXPECT_EQ(solver.objectBuilds(), 3) << "another bound pattern";

  // Gradients above Ipopt's nlp_scaling_max_gradient (100) at the start: Ipopt scales the
  // objective by 100 / max |grad f|, fixed when its objects are built.
  QuadraticProgram steep(Eigen::Vector4d(1.0, 2.0, 3.0, 4.0), 0.0, 1000.0);
  steep.upper_(3) = 0.5;
  ASSERT_TRUE(isConverged(solver.solve(steep, &z).status));
  EXPECT_EQ(solver.objectBuilds(), 4) << "another objective scaling";
  QuadraticProgram steeper(Eigen::Vector4d(1.0, 2.0, 3.0, 4.0), 0.0, 2000.0);
  steeper.upper_(3) = 0.5;
  ASSERT_TRUE(isConverged(solver.solve(steeper, &z).status));
  EXPECT_EQ(solver.objectBuilds(), 5) << "another objective scaling";
}

// A solver that builds Ipopt's objects for every solve, as IpoptSolver did before it kept them.
class NewObjectsEverySolve final : public NlpSolver {
 public:
  SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) override {
    IpoptSolver fresh;
    return fresh.solve(problem, solution);
  }
};

TEST(IpoptSolverTest, KeptObjectsSolveTheClosedLoopExactlyAsNewOnes) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  auto kept_solver = std::make_unique<IpoptSolver>();
  const IpoptSolver& kept_view = *kept_solver;
  LocalController kept(model, testing::straightLineConfig(), std::move(kept_solver));
  LocalController fresh(model, testing::straightLineConfig(),
                        std::make_unique<NewObjectsEverySolve>());
  State x = State::Zero();
  x(kVx) = 3.0;
  x(kY) = 30.0;  // far off: the objective's gradient, and Ipopt's scaling of it, change
  x(kTheta) = 0.3;
  constexpr int kSteps = 30;
  for (int step = 0; step < kSteps; ++step) {
    const ControlStep a = kept.step(x, testing::straightLineGoal(step), {});
    const ControlStep b = fresh.step(x, testing::straightLineGoal(step), {});
    ASSERT_TRUE(isConverged(a.solve.status)) << a.solve.message << " at step " << step;
    EXPECT_EQ(a.solve.iterations, b.solve.iterations) << "step " << step;
    EXPECT_EQ(a.applied_input, b.applied_input) << "step " << step;  // bit for bit
    x = model.step(x, a.applied_input);
  }
  // Far off, the scaling changes from step to step and the objects are built again; nearer the
  // goal it settles and they are kept.
  // (Steps that built the objects match by construction; the test is in those that kept them.)
  EXPECT_LE(kept_view.objectBuilds(), kSteps - 5) << "fewer than 5 solves kept the objects";
}

}  // namespace
}  // namespace dnmpc
