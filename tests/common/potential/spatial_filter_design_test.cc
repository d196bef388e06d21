#include "common/potential/spatial_filter_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dnmpc {
namespace {

SpatialFilterBoundTerms sectionFiveTerms() {
  const Eigen::Matrix<double, 6, 1> q_diag =
      (Eigen::Matrix<double, 6, 1>() << 0.1, 0.1, 1.0, 0.1, 1.0, 0.1).finished();
  const StateMatrix Q = q_diag.asDiagonal();
  // A follower with two follower neighbours: S_sum = 2 * 0.25 Q.
  const StateMatrix S_sum = 0.5 * Q;
  const StateMatrix terminal_weight = 20.0 * Q;
  return spatialFilterBoundTerms(50, 5.0, 40.0, Q, S_sum, terminal_weight);
}

TEST(SpatialFilterDesign, BoundFollowsTheFormula) {
  const SpatialFilterBoundTerms terms = sectionFiveTerms();
  EXPECT_NEAR(terms.state_weight_min_eigenvalue, 0.1, 1e-12);
  EXPECT_NEAR(terms.state_weight_max_eigenvalue, 1.0, 1e-12);
  EXPECT_NEAR(terms.neighbour_weight_max_eigenvalue, 0.5, 1e-12);
  EXPECT_NEAR(terms.terminal_weight_max_eigenvalue, 20.0, 1e-12);
  const double error_norm = 12.0;
  const double region_norm = 30.0;
  const double expected =
      0.1 * 144.0 / (50.0 * 5.0 + 50.0 * 49.0 * 40.0) / ((49.0 * (1.0 + 0.5) + 20.0) * 30.0);
  EXPECT_NEAR(spatialFilterBound(terms, error_norm, region_norm), expected, 1e-12 * expected);
  std::printf("section V numbers: a_bar_t = %.3e for |z_t| = 12, |z_o| = 30\n", expected);
}

TEST(SpatialFilterDesign, MeetsItsBoundWhenTheBoundExceedsTheMargin) {
  SpatialFilterBoundTerms terms = sectionFiveTerms();
  // A short horizon, slow vehicles and a large error make a_bar_t large.
  terms.prediction_steps = 5;
  terms.max_speed_mps = 0.01;
  terms.terminal_weight_max_eigenvalue = 1.0;
  const double error_norm = 400.0;
  const double region_norm = 1.0;
  const double bound = spatialFilterBound(terms, error_norm, region_norm);
  ASSERT_GT(bound, 2.0);
  const SpatialFilterDesign design = designSpatialFilter(terms, error_norm, region_norm, 2.0, 10.0);
  EXPECT_DOUBLE_EQ(design.bound, bound);
  EXPECT_TRUE(design.bound_met);
  EXPECT_FALSE(design.used_fallback);
  EXPECT_NEAR(design.weight_ratio, bound / 2.0, 1e-12 * bound);
  EXPECT_LT(design.weight_ratio, design.bound);
  EXPECT_GT(design.progression_ratio, 0.0);
  EXPECT_LT(design.progression_ratio, 1.0);
  // lambda_max / lambda_min = r^-N_p over the N_p + 1 ranks.
  EXPECT_NEAR(std::pow(design.progression_ratio, -terms.prediction_steps), design.weight_ratio,
              1e-9 * design.weight_ratio);
  // The corollary as printed, r = (b a)^(-1/(N-1)), would give a ratio above the bound.
  const double printed_ratio =
      std::pow(std::pow(2.0 * bound, -1.0 / (terms.prediction_steps - 1)), -terms.prediction_steps);
  EXPECT_GT(printed_ratio, bound);
}

TEST(SpatialFilterDesign, FallsBackAndSaysSoWhenTheBoundCannotHold) {
  const SpatialFilterBoundTerms terms = sectionFiveTerms();
  const SpatialFilterDesign design = designSpatialFilter(terms, 12.0, 30.0, 2.0, 10.0);
  EXPECT_LT(design.bound, 2.0);
  EXPECT_TRUE(design.used_fallback);
  EXPECT_FALSE(design.bound_met);
  EXPECT_DOUBLE_EQ(design.weight_ratio, 10.0);
  EXPECT_NEAR(std::pow(design.progression_ratio, -50), 10.0, 1e-9);
  // Between 1 and the margin: a ratio meeting the bound exists but not with margin b.
  SpatialFilterBoundTerms close = terms;
  close.prediction_steps = 5;
  close.max_speed_mps = 0.01;
  close.terminal_weight_max_eigenvalue = 1.0;
  const double unit_bound = spatialFilterBound(close, 1.0, 1.0);
  const double error_norm = std::sqrt(1.5 / unit_bound);  // a_bar_t = 1.5
  const SpatialFilterDesign between = designSpatialFilter(close, error_norm, 1.0, 2.0, 10.0);
  EXPECT_NEAR(between.bound, 1.5, 1e-9);
  EXPECT_TRUE(between.used_fallback);
  EXPECT_FALSE(between.bound_met);
}

TEST(SpatialFilterDesign, CapsTheRatioAndRejectsBadSettings) {
  const SpatialFilterBoundTerms terms = sectionFiveTerms();
  const SpatialFilterDesign unbounded = designSpatialFilter(terms, 1.0, 0.0, 2.0, 10.0);
  EXPECT_TRUE(std::isinf(unbounded.bound));
  EXPECT_DOUBLE_EQ(unbounded.weight_ratio, kMaxSpatialWeightRatio);
  EXPECT_TRUE(unbounded.bound_met);
  EXPECT_THROW(designSpatialFilter(terms, 1.0, 1.0, 1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(designSpatialFilter(terms, 1.0, 1.0, 2.0, 0.5), std::invalid_argument);
  EXPECT_THROW(spatialFilterBound(terms, -1.0, 1.0), std::invalid_argument);
}

TEST(SpatialFilterDesign, FilterParametersComeFromTheSettings) {
  CollisionSettings settings;
  settings.filter = FilterKind::kForgetting;
  settings.forgetting_factor = 0.9;
  SpatialFilterDesign design;
  design.weight_ratio = 7.0;
  const FilterParameters filter = filterParameters(settings, design);
  EXPECT_EQ(filter.kind, FilterKind::kForgetting);
  EXPECT_DOUBLE_EQ(filter.forgetting_factor, 0.9);
  EXPECT_DOUBLE_EQ(filter.weight_ratio, 7.0);
}

}  // namespace
}  // namespace dnmpc
