#include "common/nmpc/nlp_layout.h"

#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

constexpr int lowerTriangle(int n) { return n * (n + 1) / 2; }

}  // namespace

NlpLayout::NlpLayout(int horizon_steps, int control_steps, bool soft_tail_constraints,
                     int collisions, int separations)
    : horizon(horizon_steps),
      control(control_steps),
      tail(soft_tail_constraints ? horizon_steps - control_steps : 0),
      collision_count(collisions),
      separation_count(separations),
      lifted(collisions > 0) {
  if (horizon < 1 || control < 1 || control > horizon) {
    throw std::invalid_argument("NlpLayout: need 1 <= control_steps <= prediction_steps, got " +
                                std::to_string(control) + " and " + std::to_string(horizon));
  }
  if (collisions < 0 || separations < 0) {
    throw std::invalid_argument("NlpLayout: negative term counts");
  }
  // Variables.
  slack_index = kInputSize * control + kStateSize * horizon;
  cost_index = slack_index + 1;
  dimensions.variables = lifted ? cost_index + 1 + collision_count : slack_index + 1;
  separation_slack_index = dimensions.variables;
  dimensions.variables += separation_count * horizon;

  // Rows.
  constexpr int kYawRowsPerStage = 2;                     // omega <= bound + sigma, -omega <= ...
  constexpr int kTailInputRowsPerStage = 2 * kInputSize;  // both bounds of each input
  yaw_row = kStateSize * horizon;
  tail_input_row = yaw_row + kYawRowsPerStage * tail;
  terminal_row = tail_input_row + kTailInputRowsPerStage * tail;
  cost_row = terminal_row + 1;
  distance_row = cost_row + 1;
  dimensions.constraints = lifted ? distance_row + collision_count : terminal_row + 1;
  separation_row = dimensions.constraints;
  dimensions.constraints += separation_count * horizon;

  // Jacobian entries, block by block as LocalProblem::jacobianStructure lists them.
  const int dynamics = kStateSize * horizon                       // x_{k+1}: identity
                       + kStateSize * kStateSize * (horizon - 1)  // x_k, k >= 1
                       + kStateSize * kInputSize * control;       // u_k, k < N_c
  const int yaw = kYawRowsPerStage * 2 * tail;                    // (omega_k, sigma) per row
  const int tail_inputs = kTailInputRowsPerStage * (kStateSize + 1) * tail;  // (x_k, sigma)
  const int terminal = kStateSize + 1;                                       // (x_N, sigma)
  const int cost = lifted ? 1 + kInputSize * control + kStateSize * horizon : 0;
  const int distances = collision_count * (1 + 2 * horizon);   // (D_j, p_k)
  const int separation_rows = separation_count * 3 * horizon;  // (p_k, slack)
  dimensions.jacobian_nonzeros =
      dynamics + yaw + tail_inputs + terminal + cost + distances + separation_rows;

  // Hessian entries: (u_0), then (x_k, u_k) while k < N_c and (x_k) after, then (s_J, D).
  int count = lowerTriangle(kInputSize);
  for (int k = 1; k <= horizon; ++k) {
    count += lowerTriangle(k < control ? kStateSize + kInputSize : kStateSize);
  }
  dimensions.hessian_nonzeros = count + (lifted ? lowerTriangle(collision_count + 1) : 0);
}

}  // namespace dnmpc
