// Every registered vehicle model through the same checks (STYLE.md 6): its derivatives against
// finite differences, its cruise, its bounds, the plant's input projection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/vehicle/vehicle_registry.h"
#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

class EveryVehicleModel : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { vehicle_ = makeVehicle(GetParam(), {}, 0.1); }

  // A random state and input within the model's boxes (finite parts), seeded per case.
  void randomPoint(int seed, Eigen::VectorXd* x, Eigen::VectorXd* u) const {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const auto sample = [&](const BoxBounds& box, double scale) {
      Eigen::VectorXd v(box.lower.size());
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        const double lo = std::isfinite(box.lower(i)) ? box.lower(i) : -scale;
        const double hi = std::isfinite(box.upper(i)) ? box.upper(i) : scale;
        v(i) = lo + (hi - lo) * 0.5 * (unit(rng) + 1.0);
      }
      return v;
    };
    *x = sample(vehicle_->stateBounds(), 3.0);
    *u = sample(vehicle_->inputBounds(), 3.0);
  }

  std::unique_ptr<Vehicle> vehicle_;
};

TEST_P(EveryVehicleModel, DescriptionIsConsistent) {
  const VehicleDescription& d = vehicle_->description();
  EXPECT_EQ(d.model, GetParam());
  EXPECT_GT(vehicle_->stateSize(), 0);
  EXPECT_GT(vehicle_->inputSize(), 0);
  ASSERT_TRUE(vehicle_->positionDimension() == 2 || vehicle_->positionDimension() == 3);
  for (int index : d.position_indices) {
    EXPECT_GE(index, 0);
    EXPECT_LT(index, vehicle_->stateSize());
  }
  EXPECT_EQ(vehicle_->stateBounds().lower.size(), vehicle_->stateSize());
  EXPECT_EQ(vehicle_->inputBounds().upper.size(), vehicle_->inputSize());
  EXPECT_EQ(vehicle_->pathConstraintBounds().lower.size(), vehicle_->pathConstraintCount());
  for (const VectorComponent& c : d.states) EXPECT_FALSE(c.unit.empty()) << c.name;
  for (const VectorComponent& c : d.inputs) EXPECT_FALSE(c.unit.empty()) << c.name;
}

TEST_P(EveryVehicleModel, StepJacobiansMatchFiniteDifferences) {
  const int nx = vehicle_->stateSize();
  const int nu = vehicle_->inputSize();
  for (int seed = 0; seed < 20; ++seed) {
    Eigen::VectorXd x, u;
    randomPoint(seed, &x, &u);
    Eigen::MatrixXd a, b;
    const Eigen::VectorXd next = vehicle_->step(x, u, &a, &b);
    EXPECT_LT((next - vehicle_->step(x, u)).cwiseAbs().maxCoeff(), 1e-12);
    Eigen::VectorXd z(nx + nu);
    z << x, u;
    const Eigen::MatrixXd numeric = testing::numericalJacobian(
        [&](const Eigen::VectorXd& w) { return vehicle_->step(w.head(nx), w.tail(nu)); }, z);
    Eigen::MatrixXd analytic(nx, nx + nu);
    analytic << a, b;
    EXPECT_LT((numeric - analytic).cwiseAbs().maxCoeff(), 1e-7) << "seed " << seed;
  }
}

TEST_P(EveryVehicleModel, ContractedStepHessianMatchesFiniteDifferences) {
  const int nx = vehicle_->stateSize();
  const int nu = vehicle_->inputSize();
  for (int seed = 0; seed < 20; ++seed) {
    Eigen::VectorXd x, u;
    randomPoint(seed, &x, &u);
    const Eigen::VectorXd weights = Eigen::VectorXd::LinSpaced(nx, -1.0, 2.0);
    Eigen::MatrixXd hessian;
    vehicle_->contractedStepHessian(x, u, weights, &hessian);
    ASSERT_EQ(hessian.rows(), nx + nu);
    const auto gradient = [&](const Eigen::VectorXd& w) -> Eigen::VectorXd {
      Eigen::MatrixXd a, b;
      vehicle_->step(w.head(nx), w.tail(nu), &a, &b);
      Eigen::VectorXd g(nx + nu);
      g << a.transpose() * weights, b.transpose() * weights;
      return g;
    };
    Eigen::VectorXd z(nx + nu);
    z << x, u;
    const Eigen::MatrixXd numeric = testing::numericalHessian(gradient, z);
    EXPECT_LT((numeric - hessian).cwiseAbs().maxCoeff(), 1e-6) << "seed " << seed;
    EXPECT_LT((hessian - hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_P(EveryVehicleModel, PathConstraintDerivativesMatchFiniteDifferences) {
  const int nx = vehicle_->stateSize();
  const int nu = vehicle_->inputSize();
  const int count = vehicle_->pathConstraintCount();
  for (int seed = 0; seed < 20; ++seed) {
    Eigen::VectorXd x, u;
    randomPoint(seed, &x, &u);
    Eigen::MatrixXd jacobian;
    const Eigen::VectorXd c = vehicle_->pathConstraints(x, u, &jacobian);
    ASSERT_EQ(c.size(), count);
    ASSERT_EQ(jacobian.rows(), count);
    ASSERT_EQ(jacobian.cols(), nx + nu);
    Eigen::VectorXd z(nx + nu);
    z << x, u;
    if (count == 0) continue;
    const Eigen::MatrixXd numeric = testing::numericalJacobian(
        [&](const Eigen::VectorXd& w) {
          return vehicle_->pathConstraints(w.head(nx), w.tail(nu), nullptr);
        },
        z);
    EXPECT_LT((numeric - jacobian).cwiseAbs().maxCoeff(), 1e-6);
    const Eigen::VectorXd weights = Eigen::VectorXd::LinSpaced(count, 1.5, -0.5);
    Eigen::MatrixXd hessian;
    vehicle_->contractedPathHessian(x, u, weights, &hessian);
    const Eigen::MatrixXd numeric_hessian = testing::numericalHessian(
        [&](const Eigen::VectorXd& w) -> Eigen::VectorXd {
          Eigen::MatrixXd j;
          vehicle_->pathConstraints(w.head(nx), w.tail(nu), &j);
          return j.transpose() * weights;
        },
        z);
    EXPECT_LT((numeric_hessian - hessian).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST_P(EveryVehicleModel, CruiseIsSteadyStraightMotion) {
  const int d = vehicle_->positionDimension();
  for (double heading : {0.0, 0.7, -2.5, 3.0}) {
    Eigen::VectorXd where = Eigen::VectorXd::LinSpaced(d, 1.0, 3.0);
    const double speed = 0.4;
    const Cruise c = vehicle_->cruise(where, heading, speed);
    EXPECT_LT((vehicle_->position(c.state) - where).norm(), 1e-12);
    EXPECT_NEAR(vehicle_->heading(c.state), heading, 1e-12);
    Eigen::VectorXd along = Eigen::VectorXd::Zero(d);
    along(0) = std::cos(heading);
    along(1) = std::sin(heading);
    EXPECT_LT((vehicle_->velocity(c.state) - speed * along).norm(), 1e-12);
    // One step later: the same state, moved by speed T along the heading.
    const Eigen::VectorXd next = vehicle_->step(c.state, c.input);
    Eigen::VectorXd expected = c.state;
    const std::vector<int>& p = vehicle_->description().position_indices;
    for (int i = 0; i < d; ++i) expected(p[i]) += speed * vehicle_->sampleTime() * along(i);
    EXPECT_LT((next - expected).cwiseAbs().maxCoeff(), 1e-12) << "heading " << heading;
    // The cruise input is feasible.
    const BoxBounds& box = vehicle_->inputBounds();
    EXPECT_TRUE((c.input.array() >= box.lower.array()).all());
    EXPECT_TRUE((c.input.array() <= box.upper.array()).all());
  }
}

TEST_P(EveryVehicleModel, FeasibleInputKeepsEveryBound) {
  const int count = vehicle_->pathConstraintCount();
  std::mt19937 rng(3u);
  std::normal_distribution<double> wild(0.0, 30.0);
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::VectorXd x, u;
    randomPoint(trial, &x, &u);
    x = x.cwiseMax(vehicle_->stateBounds().lower).cwiseMin(vehicle_->stateBounds().upper);
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = wild(rng);
    const Eigen::VectorXd applied = vehicle_->feasibleInput(x, u);
    const BoxBounds& box = vehicle_->inputBounds();
    EXPECT_TRUE((applied.array() >= box.lower.array() - 1e-12).all()) << applied.transpose();
    EXPECT_TRUE((applied.array() <= box.upper.array() + 1e-12).all()) << applied.transpose();
    if (count == 0) continue;
    // Path rows that depend on the input only (the state rows are the plan's to keep).
    Eigen::MatrixXd jacobian;
    const Eigen::VectorXd c = vehicle_->pathConstraints(x, applied, &jacobian);
    const BoxBounds& rows = vehicle_->pathConstraintBounds();
    for (int i = 0; i < count; ++i) {
      if (jacobian.row(i).tail(vehicle_->inputSize()).isZero(0.0)) continue;
      const double scale = 1.0 + std::abs(rows.upper(i)) + std::abs(rows.lower(i));
      if (std::isfinite(rows.lower(i))) {
        EXPECT_GE(c(i), rows.lower(i) - 1e-9 * scale);
      }
      if (std::isfinite(rows.upper(i))) {
        EXPECT_LE(c(i), rows.upper(i) + 1e-9 * scale);
      }
    }
  }
}

TEST_P(EveryVehicleModel, PredictInPiecesIsTheStepForOneSampleTime) {
  Eigen::VectorXd x, u;
  randomPoint(1, &x, &u);
  EXPECT_LT((vehicle_->predict(x, u, vehicle_->sampleTime()) - vehicle_->step(x, u))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_EQ(vehicle_->predict(x, u, 0.0), x);
}

std::vector<std::string> registeredNames() {
  std::vector<std::string> names;
  for (const VehicleModelEntry& e : vehicleModels()) names.push_back(e.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Registered, EveryVehicleModel, ::testing::ValuesIn(registeredNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace dnmpc
