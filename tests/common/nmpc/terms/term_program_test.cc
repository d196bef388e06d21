// The derivative sweep of the term list (STYLE.md 6): every term alone and all together, for
// every registered vehicle model, against finite differences.
#include "common/nmpc/terms/term_program.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <set>

#include "common/nmpc/terms/bounds_terms.h"
#include "common/nmpc/terms/dynamics_term.h"
#include "common/nmpc/terms/potential_term.h"
#include "common/nmpc/terms/separation_term.h"
#include "common/nmpc/terms/tracking_terms.h"
#include "common/vehicle/vehicle_registry.h"
#include "tests/support/finite_difference.h"
#include "tests/support/nlp_checks.h"

namespace dnmpc {
namespace {

constexpr int kHorizon = 6;

struct SweepCase {
  std::string model;
  std::string term;  // a term's name, or "all"
};

Eigen::MatrixXd randomSymmetric(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = unit(rng);
  return 0.2 * m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

Eigen::MatrixXd randomMatrix(int rows, int cols, double scale, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-scale, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = unit(rng);
  return m;
}

class TermSweep : public ::testing::TestWithParam<SweepCase> {
 protected:
  void SetUp() override {
    std::mt19937 rng(17u);
    vehicle_ = makeVehicle(GetParam().model, {}, 0.1);
    const int nx = vehicle_->stateSize();
    const int nu = vehicle_->inputSize();
    const int d = vehicle_->positionDimension();
    layout_ = std::make_unique<StageLayout>(nx, nu, kHorizon);
    auto dynamics = std::make_unique<DynamicsTerm>(*vehicle_, *layout_);
    dynamics->setModelOffset(randomMatrix(nx, 1, 0.1, rng));
    auto tracking = std::make_unique<StateTrackingTerm>("tracking", *layout_, 1, kHorizon - 1,
                                                        randomSymmetric(nx, rng));
    tracking->setTargets(randomMatrix(nx, kHorizon + 1, 3.0, rng));
    auto terminal = std::make_unique<StateTrackingTerm>("terminal", *layout_, kHorizon, kHorizon,
                                                        randomSymmetric(nx, rng));
    terminal->setTargets(randomMatrix(nx, kHorizon + 1, 3.0, rng));
    auto inputs = std::make_unique<InputTrackingTerm>(*layout_, randomSymmetric(nu, rng));
    inputs->setReference(randomMatrix(nu, kHorizon, 2.0, rng));
    auto separation = std::make_unique<SeparationTerm>(
        *layout_, vehicle_->description().position_indices, 50.0, 3.0);
    std::vector<HalfSpaces> halves;
    for (int j = 0; j < 2; ++j) {
      HalfSpaces h{randomMatrix(d, kHorizon + 1, 1.0, rng),
                   randomMatrix(kHorizon + 1, 1, 4.0, rng)};
      h.normals.colwise().normalize();
      halves.push_back(h);
    }
    separation->setConstraints(halves);
    owned_.push_back(std::move(dynamics));
    owned_.push_back(std::move(tracking));
    owned_.push_back(std::move(terminal));
    owned_.push_back(std::move(inputs));
    owned_.push_back(std::make_unique<BoxBoundsTerm>(*vehicle_, *layout_));
    owned_.push_back(std::make_unique<PathConstraintTerm>(*vehicle_, *layout_));
    owned_.push_back(std::move(separation));
    std::vector<NlpTerm*> terms;
    if (GetParam().term == "potential") {
      // The costs wrapped by the potential's product, with the other terms beside it.
      std::vector<NlpTerm*> costs{owned_[1].get(), owned_[2].get(), owned_[3].get()};
      auto potential = std::make_unique<PotentialTerm>(
          *layout_, vehicle_->description().position_indices, costs, 3.0, 1e-3);
      std::vector<PotentialNeighbour> neighbours;
      for (int j = 0; j < 2; ++j) {
        PotentialNeighbour n;
        n.positions_m = randomMatrix(d, kHorizon + 1, 4.0, rng);
        n.weights = (randomMatrix(kHorizon + 1, 1, 0.5, rng).array() + 1.0).matrix();
        n.coefficient = 2.0 + j;
        neighbours.push_back(n);
      }
      potential->setNeighbours(neighbours);
      potential_ = potential.get();
      terms = {owned_[0].get(), potential.get(), owned_[4].get(), owned_[5].get(), owned_[6].get()};
      owned_.push_back(std::move(potential));
    } else {
      for (const auto& term : owned_) {
        if (GetParam().term == "all" || GetParam().term == term->name()) terms.push_back(term.get());
      }
    }
    ASSERT_FALSE(terms.empty()) << "no term named " << GetParam().term;
    program_ = std::make_unique<TermProgram>(*layout_);
    program_->setTerms(terms);
    program_->setStart(randomMatrix(nx, 1, 1.0, rng), randomMatrix(layout_->stageVariables(), 1, 1.0, rng));
    z_.resize(program_->dimensions().variables);
    program_->startingPoint(z_);
    z_ += randomMatrix(static_cast<int>(z_.size()), 1, 0.1, rng);
    if (potential_ != nullptr) {  // the lifted variables well inside their bounds
      z_(potential_->costIndex()) = 7.0;
      for (int j = 0; j < potential_->neighbourCount(); ++j) z_(potential_->distanceIndex(j)) = 20.0 + 3.0 * j;
    }
    multipliers_ = randomMatrix(program_->dimensions().constraints, 1, 1.0, rng);
  }

  std::unique_ptr<Vehicle> vehicle_;
  std::unique_ptr<StageLayout> layout_;
  std::vector<std::unique_ptr<NlpTerm>> owned_;
  std::unique_ptr<TermProgram> program_;
  PotentialTerm* potential_ = nullptr;
  Eigen::VectorXd z_;
  Eigen::VectorXd multipliers_;
};

TEST_P(TermSweep, ObjectiveGradient) {
  Eigen::VectorXd gradient(z_.size());
  program_->objectiveGradient(z_, gradient);
  const Eigen::VectorXd numeric = testing::numericalGradient(
      [&](const Eigen::VectorXd& z) { return program_->objective(z); }, z_);
  EXPECT_LT((numeric - gradient).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + numeric.cwiseAbs().maxCoeff()));
}

TEST_P(TermSweep, ConstraintJacobianWithoutDuplicates) {
  const NlpDimensions dims = program_->dimensions();
  const Eigen::MatrixXd analytic = testing::denseJacobian(*program_, z_);
  const Eigen::MatrixXd numeric = testing::numericalJacobian(
      [&](const Eigen::VectorXd& z) {
        Eigen::VectorXd g(dims.constraints);
        program_->constraints(z, g);
        return g;
      },
      z_);
  if (dims.constraints > 0) {
    EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff() / (1.0 + numeric.cwiseAbs().maxCoeff()), 1e-7);
  }
  testing::expectJacobianEntriesOnce(*program_);
}

TEST_P(TermSweep, LagrangianHessian) {
  const NlpDimensions dims = program_->dimensions();
  const double objective_factor = 0.7;
  const auto lagrangianGradient = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    Eigen::VectorXd gradient(dims.variables);
    program_->objectiveGradient(z, gradient);
    return objective_factor * gradient + testing::denseJacobian(*program_, z).transpose() * multipliers_;
  };
  const Eigen::MatrixXd numeric = testing::numericalHessian(lagrangianGradient, z_);
  const Eigen::MatrixXd analytic =
      testing::denseLagrangianHessian(*program_, z_, objective_factor, multipliers_);
  EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff() / (1.0 + numeric.cwiseAbs().maxCoeff()), 1e-6);
}

// At a point where the lifted variables agree with the plan, the potential's objective is
// (J + J_0)(1 + Phi) of the wrapped costs.
class PotentialSweep : public TermSweep {};

TEST_P(PotentialSweep, LiftedPotentialMatchesDirectEvaluation) {
  ASSERT_NE(potential_, nullptr);
  Eigen::VectorXd z(program_->dimensions().variables);
  program_->startingPoint(z);
  const NlpPoint at = program_->point(z);
  const double expected = (potential_->cost(at) + 3.0) * (1.0 + potential_->potential(at));
  EXPECT_NEAR(potential_->objective(at), expected, 1e-9 * (1.0 + std::abs(expected)));
}

TEST_P(TermSweep, BoundsAreOrdered) {
  const NlpDimensions dims = program_->dimensions();
  Eigen::VectorXd vl(dims.variables), vu(dims.variables), cl(dims.constraints), cu(dims.constraints);
  program_->bounds(vl, vu, cl, cu);
  EXPECT_TRUE((vl.array() <= vu.array()).all());
  EXPECT_TRUE((cl.array() <= cu.array()).all());
}

std::vector<SweepCase> everyTermTimesEveryModel() {
  std::vector<SweepCase> cases;
  for (const VehicleModelEntry& model : vehicleModels()) {
    for (const char* term : {"dynamics", "tracking", "terminal", "input tracking", "box bounds",
                             "path constraints", "separation", "potential", "all"}) {
      cases.push_back({model.name, term});
    }
  }
  return cases;
}

std::vector<SweepCase> thePotentialForEveryModel() {
  std::vector<SweepCase> cases;
  for (const VehicleModelEntry& model : vehicleModels()) cases.push_back({model.name, "potential"});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryModel, PotentialSweep, ::testing::ValuesIn(thePotentialForEveryModel()),
                         [](const ::testing::TestParamInfo<SweepCase>& info) {
                           return info.param.model;
                         });

INSTANTIATE_TEST_SUITE_P(EveryTermAndModel, TermSweep, ::testing::ValuesIn(everyTermTimesEveryModel()),
                         [](const ::testing::TestParamInfo<SweepCase>& info) {
                           std::string name = info.param.model + "_" + info.param.term;
                           for (char& c : name)
                             if (c == ' ') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace dnmpc
