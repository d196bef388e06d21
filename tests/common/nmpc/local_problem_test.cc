// The derivative sweep (STYLE.md 6): every cost and constraint term of the NMPC program,
// switched on one at a time and all together, against finite differences.
#include "common/nmpc/local_problem.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "tests/support/finite_difference.h"
#include "tests/support/nlp_checks.h"

namespace dnmpc {
namespace {

struct SweepCase {
  const char* name;
  int prediction_steps;
  int control_steps;
  int neighbours;
  int collisions;
  bool terminal;  // non-zero terminal gain and weight
  bool tail_constraints = true;
  int separations = 0;  // constraint mode: half-plane rows with one slack each
  bool distance_form = false;  // the separations as exact distance rows instead
};

class LocalProblemDerivatives : public ::testing::TestWithParam<SweepCase> {
 protected:
  void SetUp() override {
    const SweepCase& c = GetParam();
    std::srand(7u);
    LocalProblemConfig config;
    config.prediction_steps = c.prediction_steps;
    config.control_steps = c.control_steps;
    config.state_weight = Eigen::Matrix<double, 6, 1>(0.1, 0.1, 1, 0.1, 1, 0.1).asDiagonal();
    config.input_weight = Eigen::Vector2d(0.01, 0.02).asDiagonal();
    config.potential_cost_floor = c.collisions > 0 ? 3.0 : 0.0;
    config.soft_tail_constraints = c.tail_constraints;
    if (c.terminal) {
      config.terminal_gain = GainMatrix::Random();
      const StateMatrix m = StateMatrix::Random();
      config.terminal_weight = m * m.transpose() + StateMatrix::Identity();
    } else {
      config.terminal_gain.setZero();
      config.terminal_weight.setZero();
    }
    problem_ = std::make_unique<LocalProblem>(VehicleModel(VehicleParameters{}, 0.1), config);

    const int n = c.prediction_steps;
    LocalProblemData data;
    data.initial_state = State::Random();
    data.model_offset = 0.1 * State::Random();  // offset-free MPC: a constant in the dynamics
    data.goal = StateSamples::Random(kStateSize, n + 1) * 5.0;
    data.reference_input = InputSamples::Random(kInputSize, n);
    for (int j = 0; j < c.neighbours; ++j) {
      NeighbourTerm term;
      term.target = StateSamples::Random(kStateSize, n + 1) * 5.0;
      const StateMatrix m = StateMatrix::Random();
      term.weight = 0.1 * m * m.transpose();
      data.neighbours.push_back(term);
    }
    for (int j = 0; j < c.collisions; ++j) {
      NeighbourPotentialTerm term;
      term.positions_m = Eigen::Matrix2Xd::Random(2, n + 1) * 5.0;
      term.weights = (Eigen::VectorXd::Random(n + 1).array() + 1.5).matrix();
      term.coefficient = 2.0 + j;
      data.collisions.push_back(term);
    }
    for (int j = 0; j < c.separations; ++j) {
      SeparationConstraint term;
      term.neighbour_id = 10 + j;
      term.normals = Eigen::Matrix2Xd::Random(2, n + 1);
      term.normals.colwise().normalize();
      term.lower_m = Eigen::VectorXd::Random(n + 1) * 5.0;
      if (c.distance_form) {
        term.distance_form = true;
        term.centres = Eigen::Matrix2Xd::Random(2, n + 1) * 5.0;
      }
      data.separations.push_back(term);
    }
    data.separation_penalty = 50.0;
    data.separation_penalty_ratio = 4.0;
    LocalPlan warm;
    warm.states = StateSamples::Random(kStateSize, n + 1) * 5.0;
    warm.inputs = InputSamples::Random(kInputSize, n) * 3.0;
    problem_->setData(data, warm);

    const NlpDimensions dims = problem_->dimensions();
    z_.resize(dims.variables);
    problem_->startingPoint(z_);
    z_ += 0.1 * Eigen::VectorXd::Random(dims.variables);
    z_(problem_->slackIndex()) = 0.3;
    if (problem_->lifted()) z_(problem_->costIndex()) = 7.0;
    for (int j = 0; j < c.collisions; ++j) z_(problem_->distanceIndex(j)) = 20.0 + 3.0 * j;
    for (int j = 0; j < c.separations; ++j) {
      for (int k = 1; k <= n; ++k) z_(problem_->separationSlackIndex(j, k)) = 0.2 + j + 0.01 * k;
    }
  }

  std::unique_ptr<LocalProblem> problem_;
  Eigen::VectorXd z_;
};

TEST_P(LocalProblemDerivatives, ObjectiveGradient) {
  const NlpDimensions dims = problem_->dimensions();
  Eigen::VectorXd gradient(dims.variables);
  problem_->objectiveGradient(z_, gradient);
  const Eigen::VectorXd numeric = testing::numericalGradient(
      [&](const Eigen::VectorXd& z) { return problem_->objective(z); }, z_);
  EXPECT_LT((numeric - gradient).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_P(LocalProblemDerivatives, ConstraintJacobian) {
  const NlpDimensions dims = problem_->dimensions();
  const Eigen::MatrixXd analytic = testing::denseJacobian(*problem_, z_);
  const Eigen::MatrixXd numeric = testing::numericalJacobian(
      [&](const Eigen::VectorXd& z) {
        Eigen::VectorXd g(dims.constraints);
        problem_->constraints(z, g);
        return g;
      },
      z_);
  const double scale = 1.0 + numeric.cwiseAbs().maxCoeff();
  EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff() / scale, 1e-7);
  testing::expectJacobianEntriesOnce(*problem_);
}

TEST_P(LocalProblemDerivatives, LagrangianHessian) {
  const NlpDimensions dims = problem_->dimensions();
  const Eigen::VectorXd multipliers = Eigen::VectorXd::Random(dims.constraints);
  const double objective_factor = 0.7;
  // Gradient of the Lagrangian from the (already verified) analytic first derivatives.
  const auto lagrangianGradient = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    Eigen::VectorXd gradient(dims.variables);
    problem_->objectiveGradient(z, gradient);
    return objective_factor * gradient + testing::denseJacobian(*problem_, z).transpose() * multipliers;
  };
  const Eigen::MatrixXd numeric = testing::numericalHessian(lagrangianGradient, z_);
  const Eigen::MatrixXd analytic =
      testing::denseLagrangianHessian(*problem_, z_, objective_factor, multipliers);
  const double scale = 1.0 + numeric.cwiseAbs().maxCoeff();
  EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff() / scale, 1e-6);
}

TEST_P(LocalProblemDerivatives, LiftedCostMatchesDirectEvaluation) {
  // At a point where the lifted variables are consistent, the objective is J (1 + Phi) + rho sigma.
  Eigen::VectorXd z(problem_->dimensions().variables);
  problem_->startingPoint(z);
  LocalPlan plan;
  problem_->fromVector(z, &plan);
  double expected = (problem_->cost(plan) + problem_->config().potential_cost_floor) *
                              (1.0 + problem_->potential(plan)) +
                          problem_->config().soft_constraint_penalty * z(problem_->slackIndex());
  double separation = 0.0;
  for (std::size_t j = 0; j < problem_->data().separations.size(); ++j) {
    for (int k = 1; k <= problem_->config().prediction_steps; ++k) {
      separation +=
          problem_->separationPenalty(k) * z(problem_->separationSlackIndex(static_cast<int>(j), k));
    }
  }
  expected += separation;
  EXPECT_NEAR(problem_->objective(z), expected, 1e-9 * (1.0 + std::abs(expected)));
}

INSTANTIATE_TEST_SUITE_P(
    EveryTerm, LocalProblemDerivatives,
    ::testing::Values(SweepCase{"StageAndDynamicsOnly", 8, 8, 0, 0, false},
                      SweepCase{"TailLawAndSoftBounds", 8, 3, 0, 0, true},
                      SweepCase{"InteractionTerms", 8, 3, 2, 0, false},
                      SweepCase{"CollisionPotential", 8, 3, 0, 2, false},
                      SweepCase{"Everything", 10, 4, 2, 3, true},
                      SweepCase{"PaperHorizons", 50, 15, 2, 1, true},
                      SweepCase{"NoTailConstraints", 10, 4, 1, 2, true, false},
                      SweepCase{"SeparationConstraints", 8, 3, 1, 0, true, true, 2},
                      SweepCase{"SeparationsWithEverything", 12, 4, 2, 2, true, true, 3},
                      SweepCase{"DistanceSeparations", 8, 3, 1, 0, true, true, 2, true},
                      SweepCase{"DistanceSeparationsWithEverything", 12, 4, 2, 2, true, true, 3,
                                true}),
    [](const ::testing::TestParamInfo<SweepCase>& info) { return info.param.name; });

}  // namespace
}  // namespace dnmpc
