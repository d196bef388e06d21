// Plans for the codec tests, simulated with VehicleModel: straight, accelerating and turning.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "common/codec/encoded_trajectory.h"
#include "common/core/vehicle_model.h"
#include "common/settings/setting_names.h"

namespace dnmpc::testing {

enum class PlanShape { kStraight, kAccelerating, kTurning };

inline std::string planShapeName(PlanShape shape) {
  switch (shape) {
    case PlanShape::kStraight:
      return "Straight";
    case PlanShape::kAccelerating:
      return "Accelerating";
    case PlanShape::kTurning:
      return "Turning";
  }
  return "Unknown";
}

// Input at absolute step `step` of the long trajectory the plans are cut from.
inline Input planInput(PlanShape shape, int step, const VehicleModel& model) {
  switch (shape) {
    case PlanShape::kStraight:
      return model.cruiseInput(6.0);
    case PlanShape::kAccelerating:
      // Full-ish thrust for 2.5 s, then braking: the speed rises and falls within the window.
      return step < 25 ? Input(3.0, 3.0) : Input(-1.0, -1.0);
    case PlanShape::kTurning:
    default:
      // 5 m/s with a differential of 2 N: the yaw rate settles at the 1 rad/s bound.
      return Input(0.75 + 1.0, 0.75 - 1.0);
  }
}

// The plan starting `shift` steps into the trajectory of `shape`, stamped accordingly. The
// turning plan starts at heading 2.5 rad and its heading is wrapped to (-pi, pi], so it crosses
// the +-pi cut inside the window.
inline PlannedTrajectory makePlan(PlanShape shape, int shift = 0, int horizon_steps = 50,
                                  double sample_time_s = 0.1,
                                  std::int64_t base_stamp_ns = 1'000'000'000'000) {
  const VehicleModel model(VehicleParameters{}, sample_time_s);
  State x = State::Zero();
  x(kX) = 120.0;
  x(kY) = -40.0;
  const double speed_mps = shape == PlanShape::kAccelerating ? 2.0
                           : shape == PlanShape::kTurning    ? 5.0
                                                             : 6.0;
  x(kTheta) = shape == PlanShape::kTurning ? 2.5 : 0.3;
  x(kVx) = speed_mps * std::cos(x(kTheta));
  x(kVy) = speed_mps * std::sin(x(kTheta));
  PlannedTrajectory plan;
  plan.sample_time_s = sample_time_s;
  plan.stamp_ns = base_stamp_ns + std::llround(shift * sample_time_s * 1e9);
  plan.states.resize(kStateSize, horizon_steps + 1);
  for (int step = 0; step < shift + horizon_steps + 1; ++step) {
    if (step >= shift) {
      plan.states.col(step - shift) = x;
      plan.states(kTheta, step - shift) = std::remainder(x(kTheta), 2.0 * 3.14159265358979323846);
    }
    x = model.step(x, planInput(shape, step, model));
  }
  return plan;
}

// Test names of a suite parameterised by codec: nn, chebyshev, raw.
template <typename ParamInfo>
std::string codecTestName(const ParamInfo& info) {
  return settingName(info.param);
}

}  // namespace dnmpc::testing
