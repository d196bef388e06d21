// A small local problem for solver tests: 20 steps, no collision terms, eastward at 3 m/s
// along y = 0 (the goal of straightLineGoal).
#pragma once

#include "common/core/types.h"
#include "common/nmpc/local_controller.h"

namespace dnmpc::testing {

inline LocalControllerConfig straightLineConfig() {
  LocalControllerConfig c;
  c.problem.prediction_steps = 20;
  c.problem.control_steps = 5;
  c.problem.state_weight = Eigen::Matrix<double, 6, 1>(0.1, 0.1, 1, 0.1, 1, 0.1).asDiagonal();
  c.problem.input_weight = 0.01 * InputWeight::Identity();
  c.problem.terminal_weight = 10.0 * c.problem.state_weight;
  c.problem.terminal_level = 1e3;
  c.problem.terminal_gain.setZero();
  c.collision.enabled = false;
  return c;
}

// The goal of straightLineConfig's horizon, from x = 0.3 m per step times first_step.
inline StateSamples straightLineGoal(int first_step = 0) {
  StateSamples goal = StateSamples::Zero(kStateSize, 21);
  for (int k = 0; k <= 20; ++k) {
    goal(kX, k) = 3.0 * 0.1 * (first_step + k);
    goal(kVx, k) = 3.0;
  }
  return goal;
}

}  // namespace dnmpc::testing
