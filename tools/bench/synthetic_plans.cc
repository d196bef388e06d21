#include "tools/bench/synthetic_plans.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "common/core/angles.h"
#include "common/core/vehicle_model.h"

namespace dnmpc::bench {

namespace {

constexpr double kMaxThrust_n = 6.0;
constexpr double kMaxSpeed_mps = 10.0;
constexpr double kMaxYawRate_radps = 1.0;
// Feedback gains of the scripted pilot that turns speed and yaw-rate targets into inputs:
// small enough never to overshoot a target with the zero-order hold of one step.
constexpr double kSpeedGain_nspm = 1.0;
constexpr double kYawRateGain_nsprad = 2.0;

// A target (speed, yaw rate) that changes at scheduled steps.
struct PilotSegment {
  int start_step;
  double speed_mps;
  double yaw_rate_radps;
};

Input pilotInput(const VehicleModel& model, const State& x, const PilotSegment& target) {
  const VehicleParameters& p = model.parameters();
  const double forward_speed_mps = x(kVx) * std::cos(x(kTheta)) + x(kVy) * std::sin(x(kTheta));
  const double thrust_n = p.linear_damping_nspm * target.speed_mps +
                          kSpeedGain_nspm * (target.speed_mps - forward_speed_mps);
  // Steady yaw rate needs (uR - uL) r_v = mu2 omega.
  const double differential_n = p.yaw_damping_nmsprad * target.yaw_rate_radps / p.thruster_arm_m +
                                kYawRateGain_nsprad * (target.yaw_rate_radps - x(kOmega));
  double right = 0.5 * (thrust_n + differential_n);
  double left = 0.5 * (thrust_n - differential_n);
  // Keep the differential (the turn) when saturating: shift both thrusts together.
  const double excess = std::max(right, left) - kMaxThrust_n;
  if (excess > 0.0) {
    right -= excess;
    left -= excess;
  }
  const double deficit = -kMaxThrust_n - std::min(right, left);
  if (deficit > 0.0) {
    right += deficit;
    left += deficit;
  }
  return Input(std::clamp(right, -kMaxThrust_n, kMaxThrust_n),
               std::clamp(left, -kMaxThrust_n, kMaxThrust_n));
}

// Segments of one variant of `family` over total_steps; *label names the pattern.
std::vector<PilotSegment> scriptFor(const std::string& family, int variant, int total_steps,
                                    double sample_time_s, std::mt19937_64& rng, std::string* label,
                                    double* initial_speed_mps) {
  std::uniform_real_distribution<double> speed(0.0, kMaxSpeed_mps);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> when(0, std::max(0, total_steps - 1));
  std::vector<PilotSegment> segments;
  *initial_speed_mps = speed(rng);
  if (family == "straight") {
    *label = "straight/constant-speed";
    segments.push_back({0, *initial_speed_mps, 0.0});
  } else if (family == "accelerating") {
    *label = "accelerating/speed-steps";
    segments.push_back({0, speed(rng), 0.0});
    const int changes = 1 + variant % 3;
    for (int c = 0; c < changes; ++c) segments.push_back({when(rng), speed(rng), 0.0});
  } else {
    const double cruise_mps = 1.0 + (kMaxSpeed_mps - 1.0) * unit(rng);
    *initial_speed_mps = cruise_mps;
    const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
    switch (variant % 3) {
      case 0:  // steady arc
        *label = "turning/arc";
        segments.push_back({0, cruise_mps, sign * kMaxYawRate_radps * (0.2 + 0.8 * unit(rng))});
        break;
      case 1: {  // S-turns: the yaw rate reverses every 1.5..4 s
        *label = "turning/s-turn";
        double rate = sign * kMaxYawRate_radps * (0.5 + 0.5 * unit(rng));
        for (int step = 0; step < total_steps;) {
          segments.push_back({step, cruise_mps, rate});
          rate = -rate;
          step += static_cast<int>((1.5 + 2.5 * unit(rng)) / sample_time_s);
        }
        break;
      }
      default: {  // right-angle turns at the yaw-rate bound, as at a waypoint of the paper
        *label = "turning/right-angle";
        const int turn_steps = static_cast<int>(std::lround(0.5 * kPi / sample_time_s));
        int step = when(rng) / 2;
        segments.push_back({0, cruise_mps, 0.0});
        while (step < total_steps) {
          segments.push_back({step, cruise_mps, sign * kMaxYawRate_radps});
          segments.push_back({step + turn_steps, cruise_mps, 0.0});
          step += turn_steps + static_cast<int>((2.0 + 4.0 * unit(rng)) / sample_time_s);
        }
        break;
      }
    }
  }
  std::stable_sort(
      segments.begin(), segments.end(),
      [](const PilotSegment& a, const PilotSegment& b) { return a.start_step < b.start_step; });
  return segments;
}

}  // namespace

std::vector<PlanSequence> makeSyntheticSequences(const std::string& family, int plan_count,
                                                 std::uint64_t seed, int horizon_steps,
                                                 double sample_time_s, int plans_per_sequence) {
  const auto& families = syntheticFamilies();
  const auto found = std::find(families.begin(), families.end(), family);
  if (found == families.end()) {
    throw std::invalid_argument("unknown plan family \"" + family +
                                "\" (expected straight, accelerating or turning)");
  }
  if (plan_count < 0 || horizon_steps < 1 || plans_per_sequence < 1 || !(sample_time_s > 0.0)) {
    throw std::invalid_argument(
        "makeSyntheticSequences: plan_count >= 0, horizon_steps >= 1, plans_per_sequence >= 1 "
        "and sample_time_s > 0 required");
  }
  const VehicleModel model(VehicleParameters{}, sample_time_s);
  const VehicleModel half_step_model(VehicleParameters{}, 0.5 * sample_time_s);
  std::mt19937_64 rng(seed * 1000003u + static_cast<std::uint64_t>(found - families.begin()));
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  std::uniform_real_distribution<double> position(-100.0, 100.0);

  std::vector<PlanSequence> sequences;
  for (int variant = 0, remaining = plan_count; remaining > 0; ++variant) {
    const int plans = std::min(remaining, plans_per_sequence);
    remaining -= plans;
    const int total_steps = plans - 1 + horizon_steps;
    PlanSequence sequence;
    sequence.family = family;
    double initial_speed_mps = 0.0;
    const std::vector<PilotSegment> segments = scriptFor(
        family, variant, total_steps, sample_time_s, rng, &sequence.label, &initial_speed_mps);
    sequence.label += " #" + std::to_string(variant);

    StateSamples states(kStateSize, total_steps + 1);
    StateSamples midpoints(kStateSize, total_steps);
    State x = State::Zero();
    x(kX) = position(rng);
    x(kY) = position(rng);
    x(kTheta) = heading(rng);
    x(kVx) = initial_speed_mps * std::cos(x(kTheta));
    x(kVy) = initial_speed_mps * std::sin(x(kTheta));
    std::size_t segment = 0;
    for (int step = 0; step <= total_steps; ++step) {
      states.col(step) = x;
      while (segment + 1 < segments.size() && segments[segment + 1].start_step <= step) ++segment;
      const Input input = pilotInput(model, x, segments[segment]);
      if (step < total_steps) midpoints.col(step) = half_step_model.step(x, input);
      x = model.step(x, input);
      // Plans carry headings as the NMPC does: wrapped to (-pi, pi].
      x(kTheta) = wrapAngle(x(kTheta));
    }
    const std::int64_t base_stamp_ns = static_cast<std::int64_t>(variant) * 1'000'000'000'000;
    for (int k = 0; k < plans; ++k) {
      PlannedTrajectory plan;
      plan.stamp_ns = base_stamp_ns + std::llround(k * sample_time_s * 1e9);
      plan.sample_time_s = sample_time_s;
      plan.states = states.middleCols(k, horizon_steps + 1);
      sequence.plans.push_back(std::move(plan));
      sequence.midpoints.push_back(midpoints.middleCols(k, horizon_steps));
    }
    sequences.push_back(std::move(sequence));
  }
  return sequences;
}

}  // namespace dnmpc::bench
