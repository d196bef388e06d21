#include "common/potential/filter_weights.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace dnmpc {
namespace {

Eigen::VectorXd randomDistances(int seed, int count) {
  std::mt19937 generator(static_cast<unsigned>(seed) + 3u);
  std::uniform_real_distribution<double> uniform(0.5, 60.0);
  Eigen::VectorXd distances(count);
  for (int k = 0; k < count; ++k) distances(k) = uniform(generator);
  return distances;
}

TEST(FilterWeights, SpatialWeightsStrictlyDecreaseWithDistance) {
  for (int seed = 0; seed < 5; ++seed) {
    const Eigen::VectorXd distances = randomDistances(seed, 51);
    FilterParameters filter;
    filter.kind = FilterKind::kSpatial;
    filter.weight_ratio = 25.0;
    Eigen::VectorXd weights(51);
    computeFilterWeights(filter, distances, weights);
    for (int a = 0; a < 51; ++a) {
      for (int b = 0; b < 51; ++b) {
        if (distances(a) < distances(b)) {
          EXPECT_GT(weights(a), weights(b));
        }
      }
    }
    // The smallest separation gets the largest weight, the ratio is the one asked for.
    Eigen::Index closest = 0;
    distances.minCoeff(&closest);
    EXPECT_DOUBLE_EQ(weights(closest), 1.0);
    EXPECT_NEAR(weights.maxCoeff() / weights.minCoeff(), 25.0, 1e-9);
    EXPECT_GT(weights.minCoeff(), 0.0);
  }
}

TEST(FilterWeights, SpatialTiesGoToTheEarlierSampleAsAGeometricProgression) {
  const Eigen::VectorXd distances = Eigen::VectorXd::Constant(5, 3.0);
  FilterParameters filter;
  filter.weight_ratio = 16.0;
  Eigen::VectorXd weights(5);
  computeFilterWeights(filter, distances, weights);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(weights(k), std::pow(0.5, k), 1e-14);
}

TEST(FilterWeights, AverageWeightsAreEqual) {
  const Eigen::VectorXd distances = randomDistances(1, 51);
  FilterParameters filter;
  filter.kind = FilterKind::kAverage;
  Eigen::VectorXd weights(51);
  computeFilterWeights(filter, distances, weights);
  EXPECT_EQ(weights, Eigen::VectorXd::Ones(51));
}

TEST(FilterWeights, ForgettingWeightsDecreaseWithTheTimeIndex) {
  const Eigen::VectorXd distances = randomDistances(2, 51);
  FilterParameters filter;
  filter.kind = FilterKind::kForgetting;
  filter.forgetting_factor = 0.95;
  Eigen::VectorXd weights(51);
  computeFilterWeights(filter, distances, weights);
  for (int k = 1; k < 51; ++k) {
    EXPECT_LT(weights(k), weights(k - 1));
    EXPECT_NEAR(weights(k), std::pow(0.95, k), 1e-12);
  }
}

TEST(FilterWeights, RejectsBadSettings) {
  Eigen::VectorXd weights(3);
  FilterParameters filter;
  filter.weight_ratio = 1.0;  // not strictly decreasing
  EXPECT_THROW(computeFilterWeights(filter, Eigen::Vector3d(1, 2, 3), weights),
               std::invalid_argument);
  filter.kind = FilterKind::kForgetting;
  filter.forgetting_factor = 1.5;
  EXPECT_THROW(computeFilterWeights(filter, Eigen::Vector3d(1, 2, 3), weights),
               std::invalid_argument);
}

TEST(FilterWeights, CollisionCourseIsAnySampleInsideTheSafetyRadius) {
  EXPECT_FALSE(onCollisionCourse(Eigen::Vector3d(9.0, 6.0, 5.0), 5.0));
  EXPECT_TRUE(onCollisionCourse(Eigen::Vector3d(9.0, 6.0, 4.99), 5.0));
  EXPECT_TRUE(onCollisionCourse(Eigen::Vector3d(4.0, 6.0, 9.0), 5.0));
}

}  // namespace
}  // namespace dnmpc
