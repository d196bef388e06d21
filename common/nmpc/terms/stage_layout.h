// The stage variables of a model-generic NMPC program (term_program.h): for a model with nx
// states and nu inputs over N steps,
//   z = (u_0, x_1, u_1, x_2, ..., x_{N-1}, u_{N-1}, x_N, then the terms' own variables),
// so each stage's (x_k, u_k) is one contiguous block; x_0 is the measurement, not a variable.
#pragma once

#include <stdexcept>
#include <string>

namespace dnmpc {

struct StageLayout {
  StageLayout(int state_size, int input_size, int horizon_steps)
      : states(state_size), inputs(input_size), horizon(horizon_steps) {
    if (states < 1 || inputs < 1 || horizon < 1) {
      throw std::invalid_argument("StageLayout: need states, inputs and horizon >= 1, got " +
                                  std::to_string(states) + ", " + std::to_string(inputs) + ", " +
                                  std::to_string(horizon));
    }
  }

  int states;   // nx
  int inputs;   // nu
  int horizon;  // N

  int stride() const { return states + inputs; }
  int inputOffset(int k) const { return k * stride(); }                // k = 0..N-1
  int stateOffset(int k) const { return (k - 1) * stride() + inputs; }  // k = 1..N
  int stageVariables() const { return horizon * stride(); }
};

}  // namespace dnmpc
