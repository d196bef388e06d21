// Every derivative of the collision potential against central finite differences, in one
// parameterised sweep (STYLE.md 6): the smoothed distance, D_j and the whole Phi, over
// configurations from far apart to nearly coincident and over the three filters.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "common/potential/collision_potential.h"
#include "common/settings/setting_names.h"
#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

enum class Derivative {
  kDistanceGradient,
  kDistanceHessian,
  kWeightedDistanceGradient,
  kWeightedDistanceHessian,
  kPotentialGradient,
  kPotentialHessian,
};

const char* derivativeName(Derivative derivative) {
  switch (derivative) {
    case Derivative::kDistanceGradient:
      return "DistanceGradient";
    case Derivative::kDistanceHessian:
      return "DistanceHessian";
    case Derivative::kWeightedDistanceGradient:
      return "WeightedDistanceGradient";
    case Derivative::kWeightedDistanceHessian:
      return "WeightedDistanceHessian";
    case Derivative::kPotentialGradient:
      return "PotentialGradient";
    case Derivative::kPotentialHessian:
      return "PotentialHessian";
  }
  return "";
}

// A configuration: the own plan, two or three neighbours at a typical separation, each
// scheduled from a perturbed reference of the own plan.
struct Configuration {
  PlanarSamples own_m;
  std::vector<NeighbourPotentialTerm> terms;
};

constexpr int kSamples = 11;  // N_p = 10: small enough for dense finite-difference Hessians
constexpr double kSmoothingM = 1e-3;

Configuration makeConfiguration(int seed, double separation_m, FilterKind kind) {
  std::mt19937 generator(static_cast<unsigned>(seed) * 7919u + 17u);
  std::normal_distribution<double> normal(0.0, 1.0);
  Configuration configuration;
  configuration.own_m.resize(2, kSamples);
  for (int k = 0; k < kSamples; ++k) {
    configuration.own_m.col(k) =
        Vector2(0.5 * k + 0.1 * normal(generator), 0.2 * normal(generator));
  }
  FilterParameters filter;
  filter.kind = kind;
  filter.weight_ratio = 10.0;
  filter.forgetting_factor = 0.9;
  const int neighbour_count = 2 + seed % 2;
  configuration.terms.resize(neighbour_count);
  for (int j = 0; j < neighbour_count; ++j) {
    PlanarSamples neighbour_m(2, kSamples);
    for (int k = 0; k < kSamples; ++k) {
      const Vector2 offset(normal(generator), normal(generator));
      neighbour_m.col(k) = configuration.own_m.col(k) +
                           separation_m * offset.normalized() * (0.5 + 0.1 * k + 0.05 * j);
    }
    PlanarSamples reference_m = configuration.own_m;
    reference_m.array() += 0.05 * normal(generator);
    // A safety radius above every separation puts each neighbour on course.
    scheduleNeighbourTerm(filter, 10.0 * separation_m + 10.0, reference_m, neighbour_m,
                          &configuration.terms[j]);
  }
  return configuration;
}

Eigen::VectorXd flatten(const PlanarSamples& positions) {
  return Eigen::Map<const Eigen::VectorXd>(positions.data(), positions.size());
}

PlanarSamples unflatten(const Eigen::VectorXd& stacked) {
  return Eigen::Map<const PlanarSamples>(stacked.data(), 2, stacked.size() / 2);
}

// Relative error with an absolute floor of one.
double relativeError(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  return (analytic - numeric).cwiseAbs().maxCoeff() / std::max(1.0, numeric.cwiseAbs().maxCoeff());
}

using SweepParameter = std::tuple<Derivative, double, FilterKind, int>;

class PotentialDerivativeSweep : public ::testing::TestWithParam<SweepParameter> {};

TEST_P(PotentialDerivativeSweep, MatchesFiniteDifferences) {
  const auto [derivative, separation_m, kind, seed] = GetParam();
  const Configuration configuration = makeConfiguration(seed, separation_m, kind);
  const PlanarSamples& own_m = configuration.own_m;
  const NeighbourPotentialTerm& first = configuration.terms.front();
  // Finite-difference step: small against the smallest separation (and eps) in the case.
  const double step = std::min(1e-6, 1e-4 * separation_m);
  double error = 0.0;
  switch (derivative) {
    case Derivative::kDistanceGradient:
    case Derivative::kDistanceHessian: {
      const Vector2 own = own_m.col(3);
      const Vector2 other = first.positions_m.col(3);
      const auto distance = [&](const Eigen::VectorXd& p) {
        return smoothDistance(p, other, kSmoothingM);
      };
      const auto gradient = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
        return smoothDistanceGradient(p, other, kSmoothingM);
      };
      if (derivative == Derivative::kDistanceGradient) {
        error = relativeError(smoothDistanceGradient(own, other, kSmoothingM),
                              testing::numericalGradient(distance, own, step));
      } else {
        error = relativeError(smoothDistanceHessian(own, other, kSmoothingM),
                              testing::numericalHessian(gradient, own, step));
      }
      break;
    }
    case Derivative::kWeightedDistanceGradient:
    case Derivative::kWeightedDistanceHessian: {
      const auto value = [&](const Eigen::VectorXd& p) {
        return weightedDistance(unflatten(p), first.positions_m, first.weights, kSmoothingM);
      };
      const auto gradient = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
        PlanarSamples result(2, kSamples);
        weightedDistanceGradient(unflatten(p), first.positions_m, first.weights, kSmoothingM,
                                 result);
        return flatten(result);
      };
      if (derivative == Derivative::kWeightedDistanceGradient) {
        error = relativeError(gradient(flatten(own_m)),
                              testing::numericalGradient(value, flatten(own_m), step));
      } else {
        PlanarSamples blocks(2, 2 * kSamples);
        weightedDistanceHessianBlocks(own_m, first.positions_m, first.weights, kSmoothingM, blocks);
        Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(2 * kSamples, 2 * kSamples);
        for (int k = 0; k < kSamples; ++k) {
          dense.block<2, 2>(2 * k, 2 * k) = blocks.middleCols<2>(2 * k);
        }
        error = relativeError(dense, testing::numericalHessian(gradient, flatten(own_m), step));
      }
      break;
    }
    case Derivative::kPotentialGradient:
    case Derivative::kPotentialHessian: {
      const auto value = [&](const Eigen::VectorXd& p) {
        return collisionPotential(unflatten(p), configuration.terms, kSmoothingM);
      };
      const auto gradient = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
        PlanarSamples result(2, kSamples);
        collisionPotentialGradient(unflatten(p), configuration.terms, kSmoothingM, result);
        return flatten(result);
      };
      if (derivative == Derivative::kPotentialGradient) {
        error = relativeError(gradient(flatten(own_m)),
                              testing::numericalGradient(value, flatten(own_m), step));
      } else {
        Eigen::MatrixXd hessian(2 * kSamples, 2 * kSamples);
        PlanarSamples workspace;
        collisionPotentialHessian(own_m, configuration.terms, kSmoothingM, hessian, &workspace);
        EXPECT_LT((hessian - hessian.transpose()).cwiseAbs().maxCoeff(),
                  1e-14 * hessian.cwiseAbs().maxCoeff());
        error = relativeError(hessian, testing::numericalHessian(gradient, flatten(own_m), step));
      }
      break;
    }
  }
  EXPECT_LT(error, 1e-6) << derivativeName(derivative) << " separation " << separation_m;
}

std::string sweepName(const ::testing::TestParamInfo<SweepParameter>& info) {
  const auto [derivative, separation_m, kind, seed] = info.param;
  const int separation_mm = static_cast<int>(separation_m * 1000.0);
  return std::string(derivativeName(derivative)) + "_" + settingName(kind) + "_sep" +
         std::to_string(separation_mm) + "mm_seed" + std::to_string(seed);
}

INSTANTIATE_TEST_SUITE_P(
    AllPieces, PotentialDerivativeSweep,
    ::testing::Combine(
        ::testing::Values(Derivative::kDistanceGradient, Derivative::kDistanceHessian,
                          Derivative::kWeightedDistanceGradient,
                          Derivative::kWeightedDistanceHessian, Derivative::kPotentialGradient,
                          Derivative::kPotentialHessian),
        ::testing::Values(0.02, 1.0, 8.0),
        ::testing::Values(FilterKind::kSpatial, FilterKind::kAverage, FilterKind::kForgetting),
        ::testing::Range(0, 2)),
    sweepName);

}  // namespace
}  // namespace dnmpc
