#include "common/potential/collision_potential.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "common/settings/setting_names.h"

namespace dnmpc {
namespace {

constexpr double kSafetyRadiusM = 5.0;
constexpr double kSmoothingM = kDefaultDistanceSmoothingM;

// Straight constant-velocity plan: column k at start + k * step.
PlanarSamples straightPlan(const Vector2& start_m, const Vector2& step_m, int samples) {
  PlanarSamples plan(2, samples);
  for (int k = 0; k < samples; ++k) plan.col(k) = start_m + static_cast<double>(k) * step_m;
  return plan;
}

FilterParameters filterOf(FilterKind kind) {
  FilterParameters filter;
  filter.kind = kind;
  filter.weight_ratio = 10.0;  // CollisionSettings::min_weight_ratio, the usual fallback
  filter.forgetting_factor = 0.95;
  return filter;
}

TEST(CollisionPotential, VanishesWhenNoNeighbourIsOnCourse) {
  const PlanarSamples own = straightPlan(Vector2(0, 0), Vector2(0.5, 0), 51);
  // Parallel neighbour 6 m to the side: never inside R_min = 5 m.
  const PlanarSamples neighbour = straightPlan(Vector2(0, 6), Vector2(0.5, 0), 51);
  std::vector<NeighbourPotentialTerm> terms(1);
  scheduleNeighbourTerm(filterOf(FilterKind::kSpatial), kSafetyRadiusM, own, neighbour, &terms[0]);
  EXPECT_FALSE(terms[0].on_collision_course);
  EXPECT_EQ(terms[0].coefficient, 0.0);
  EXPECT_EQ(collisionPotential(own, terms, kSmoothingM), 0.0);
  PlanarSamples gradient(2, 51);
  collisionPotentialGradient(own, terms, kSmoothingM, gradient);
  EXPECT_EQ(gradient.cwiseAbs().maxCoeff(), 0.0);
}

TEST(CollisionPotential, EqualsSafetyRadiusOverTheWeightedAverageDistance) {
  const PlanarSamples own = straightPlan(Vector2(0, 0), Vector2(0.5, 0), 51);
  const PlanarSamples neighbour = straightPlan(Vector2(30, 1), Vector2(-0.5, 0), 51);
  for (FilterKind kind : {FilterKind::kSpatial, FilterKind::kAverage, FilterKind::kForgetting}) {
    std::vector<NeighbourPotentialTerm> terms(1);
    scheduleNeighbourTerm(filterOf(kind), kSafetyRadiusM, own, neighbour, &terms[0]);
    ASSERT_TRUE(terms[0].on_collision_course);
    const Eigen::VectorXd& w = terms[0].weights;
    const double average_m = w.dot(terms[0].reference_distances_m) / w.sum();
    EXPECT_NEAR(collisionPotential(own, terms, kSmoothingM), kSafetyRadiusM / average_m, 1e-6);
  }
}

TEST(CollisionPotential, GrowsAsTheTrajectoriesApproach) {
  const PlanarSamples own = straightPlan(Vector2(0, 0), Vector2(0.5, 0), 51);
  for (FilterKind kind : {FilterKind::kSpatial, FilterKind::kAverage, FilterKind::kForgetting}) {
    double previous = 0.0;
    // A parallel neighbour moving in from 4.9 m to 0.1 m lateral separation.
    for (double lateral_m = 4.9; lateral_m > 0.05; lateral_m -= 0.4) {
      const PlanarSamples neighbour = straightPlan(Vector2(0, lateral_m), Vector2(0.5, 0), 51);
      std::vector<NeighbourPotentialTerm> terms(1);
      scheduleNeighbourTerm(filterOf(kind), kSafetyRadiusM, own, neighbour, &terms[0]);
      const double potential = collisionPotential(own, terms, kSmoothingM);
      EXPECT_GT(potential, previous) << settingName(kind) << " at " << lateral_m << " m";
      previous = potential;
    }
  }
  // Also with the weights held (within one solve): moving the own plan towards the neighbour
  // along the approach raises Phi.
  const PlanarSamples neighbour = straightPlan(Vector2(40, 2), Vector2(-0.5, 0), 51);
  std::vector<NeighbourPotentialTerm> terms(1);
  scheduleNeighbourTerm(filterOf(FilterKind::kSpatial), kSafetyRadiusM, own, neighbour, &terms[0]);
  double previous = collisionPotential(own, terms, kSmoothingM);
  for (double shift_m = 0.25; shift_m <= 1.75; shift_m += 0.25) {
    PlanarSamples shifted = own;
    shifted.row(1).array() += shift_m;  // towards y = 2
    const double potential = collisionPotential(shifted, terms, kSmoothingM);
    EXPECT_GT(potential, previous);
    previous = potential;
  }
}

// The paper's first proof step: -grad Phi points where the weighted average distance grows.
TEST(CollisionPotential, NegativeGradientIncreasesTheWeightedAverageDistance) {
  const PlanarSamples own = straightPlan(Vector2(0, 0), Vector2(0.5, 0.05), 51);
  std::vector<NeighbourPotentialTerm> terms(2);
  const PlanarSamples first = straightPlan(Vector2(25, 1), Vector2(-0.5, 0), 51);
  const PlanarSamples second = straightPlan(Vector2(12, -8), Vector2(0, 0.3), 51);
  for (FilterKind kind : {FilterKind::kSpatial, FilterKind::kAverage, FilterKind::kForgetting}) {
    scheduleNeighbourTerm(filterOf(kind), kSafetyRadiusM, own, first, &terms[0]);
    scheduleNeighbourTerm(filterOf(kind), kSafetyRadiusM, own, second, &terms[1]);
    ASSERT_TRUE(terms[0].on_collision_course && terms[1].on_collision_course);
    PlanarSamples gradient(2, 51);
    collisionPotentialGradient(own, terms, kSmoothingM, gradient);
    const double step_m = 1e-2 / gradient.norm();
    const PlanarSamples moved = own - step_m * gradient;
    for (const NeighbourPotentialTerm& term : terms) {
      PlanarSamples distance_gradient(2, 51);
      weightedDistanceGradient(own, term.positions_m, term.weights, kSmoothingM, distance_gradient);
      // Directional derivative of D_j along -grad Phi.
      EXPECT_GT(-(distance_gradient.array() * gradient.array()).sum(), 0.0);
      const double before_m =
          weightedDistance(own, term.positions_m, term.weights, kSmoothingM) / term.weights.sum();
      const double after_m =
          weightedDistance(moved, term.positions_m, term.weights, kSmoothingM) / term.weights.sum();
      EXPECT_GT(after_m, before_m) << settingName(kind);
    }
    EXPECT_LT(collisionPotential(moved, terms, kSmoothingM),
              collisionPotential(own, terms, kSmoothingM));
  }
}

// Head-on pair at 5 m/s each (closing 10 m/s), 1 m lateral offset, N_p = 50, T = 0.1 s: both
// plans are straight lines, re-planned every tick. At the first tick where the course is
// detected (the last sample just inside R_min), compare the three filters.
struct HeadOnSnapshot {
  double potential;
  double gradient_norm;
  double early_gradient_norm;  // samples 0..9
  double close_gradient_norm;  // samples inside R_min
};

HeadOnSnapshot headOnAt(FilterKind kind, double time_s) {
  const double sample_time_s = 0.1;
  const PlanarSamples own =
      straightPlan(Vector2(5.0 * time_s, 0), Vector2(5.0 * sample_time_s, 0), 51);
  const PlanarSamples neighbour =
      straightPlan(Vector2(200.0 - 5.0 * time_s, 1.0), Vector2(-5.0 * sample_time_s, 0), 51);
  std::vector<NeighbourPotentialTerm> terms(1);
  scheduleNeighbourTerm(filterOf(kind), kSafetyRadiusM, own, neighbour, &terms[0]);
  PlanarSamples gradient(2, 51);
  collisionPotentialGradient(own, terms, kSmoothingM, gradient);
  HeadOnSnapshot snapshot;
  snapshot.potential = collisionPotential(own, terms, kSmoothingM);
  snapshot.gradient_norm = gradient.norm();
  snapshot.early_gradient_norm = gradient.leftCols(10).norm();
  double close = 0.0;
  for (int k = 0; k < 51; ++k) {
    if (terms[0].reference_distances_m(k) < kSafetyRadiusM) close += gradient.col(k).squaredNorm();
  }
  snapshot.close_gradient_norm = std::sqrt(close);
  return snapshot;
}

double firstDetectionTime() {
  for (int tick = 0; tick < 400; ++tick) {
    const double time_s = 0.1 * tick;
    const PlanarSamples own = straightPlan(Vector2(5.0 * time_s, 0), Vector2(0.5, 0), 51);
    const PlanarSamples neighbour =
        straightPlan(Vector2(200.0 - 5.0 * time_s, 1.0), Vector2(-0.5, 0), 51);
    Eigen::VectorXd distances(51);
    sampleDistances(own, neighbour, distances);
    if (onCollisionCourse(distances, kSafetyRadiusM)) return time_s;
  }
  return -1.0;
}

// First tick (t in s) before the pass at t = 20 s at which Phi exceeds threshold; -1 if never.
double firstTimeAbove(FilterKind kind, double threshold) {
  for (int tick = 0; tick < 200; ++tick) {
    if (headOnAt(kind, 0.1 * tick).potential > threshold) return 0.1 * tick;
  }
  return -1.0;
}

// Measured (printed below): at detection (t = 14.6 s) Phi is 0.25 / 0.17 / 0.13 for spatial /
// average / forgetting, and the gradient on the conflicting samples is 5x / 60x larger with the
// spatial filter; the early samples get less push from it (its weight sits on the conflict).
TEST(CollisionPotential, SpatialFilterRepelsEarlierOnAHeadOnPair) {
  const double detection_s = firstDetectionTime();
  ASSERT_NEAR(detection_s, 14.6, 1e-9);  // last sample at 200 - 10 (t + 5) < 5
  const HeadOnSnapshot spatial = headOnAt(FilterKind::kSpatial, detection_s);
  const HeadOnSnapshot average = headOnAt(FilterKind::kAverage, detection_s);
  const HeadOnSnapshot forgetting = headOnAt(FilterKind::kForgetting, detection_s);
  std::printf("head-on, detected at t = %.1f s\n", detection_s);
  for (const auto& [name, s] : {std::pair<const char*, HeadOnSnapshot>{"spatial", spatial},
                                {"average", average},
                                {"forgetting", forgetting}}) {
    std::printf("  %-10s Phi %.4f |grad| %.5f early %.6f conflict %.5f\n", name, s.potential,
                s.gradient_norm, s.early_gradient_norm, s.close_gradient_norm);
  }
  EXPECT_GT(spatial.potential, average.potential);
  EXPECT_GT(average.potential, forgetting.potential);
  EXPECT_GT(spatial.gradient_norm, average.gradient_norm);
  EXPECT_GT(spatial.close_gradient_norm, 3.0 * average.close_gradient_norm);
  EXPECT_GT(average.close_gradient_norm, forgetting.close_gradient_norm);
  // The honest other side: the early samples (not in conflict) are pushed least by it.
  EXPECT_LT(spatial.early_gradient_norm, average.early_gradient_norm);
  EXPECT_LT(average.early_gradient_norm, forgetting.early_gradient_norm);
  // The potential reaches a given strength earlier (further apart) with the spatial filter.
  for (double threshold : {0.25, 0.3}) {
    const double spatial_s = firstTimeAbove(FilterKind::kSpatial, threshold);
    const double average_s = firstTimeAbove(FilterKind::kAverage, threshold);
    const double forgetting_s = firstTimeAbove(FilterKind::kForgetting, threshold);
    std::printf("  Phi > %.2f at t = %.1f / %.1f / %.1f s\n", threshold, spatial_s, average_s,
                forgetting_s);
    EXPECT_GT(spatial_s, 0.0);
    EXPECT_LT(spatial_s, average_s);
    EXPECT_LT(average_s, forgetting_s);
  }
  // Phi > 0.5 (J grows by half) happens before the pass only with the spatial filter.
  EXPECT_GT(firstTimeAbove(FilterKind::kSpatial, 0.5), 0.0);
  EXPECT_EQ(firstTimeAbove(FilterKind::kAverage, 0.5), -1.0);
  EXPECT_EQ(firstTimeAbove(FilterKind::kForgetting, 0.5), -1.0);
}

}  // namespace
}  // namespace dnmpc
