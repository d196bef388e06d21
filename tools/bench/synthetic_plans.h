// Planned trajectories for the codec benchmark: synthetic families simulated with VehicleModel,
// and closed-loop plans recorded by a run (RUN_DIR/plans.csv).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/codec/encoded_trajectory.h"

namespace dnmpc::bench {

// Consecutive plans of one agent: plan k + 1 starts one step after plan k, as a closed loop
// produces them, so an encoder's warm start is exercised the way it is in use.
struct PlanSequence {
  std::string family;  // "straight", "accelerating", "turning" or "recorded"
  std::string label;   // variant description, e.g. "turning/right-angle #3" or "agent 2"
  std::vector<PlannedTrajectory> plans;
  // Synthetic plans only: for each plan the true states halfway between its samples,
  // kStateSize x N_p, column k at stamp + (k + 1/2) T (empty for recorded plans).
  std::vector<StateSamples> midpoints;
};

inline const std::vector<std::string>& syntheticFamilies() {
  static const std::vector<std::string> families = {"straight", "accelerating", "turning"};
  return families;
}

// plan_count plans of `family` in sequences of up to plans_per_sequence, reproducible from
// seed. Speeds 0..10 m/s; turning plans hold yaw rates up to the 1 rad/s bound and include
// arcs, S-turns and right-angle turns. Throws std::invalid_argument for an unknown family or
// non-positive sizes.
std::vector<PlanSequence> makeSyntheticSequences(const std::string& family, int plan_count,
                                                 std::uint64_t seed, int horizon_steps = 50,
                                                 double sample_time_s = 0.1,
                                                 int plans_per_sequence = 25);

}  // namespace dnmpc::bench
