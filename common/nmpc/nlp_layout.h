// Where every variable and constraint row of the local NMPC's NLP (local_problem.h) lives, and
// the sizes Ipopt is told, derived in one place from the horizons and the active terms.
// Variables: u_0; then for k = 1..N_p the stage block x_k, followed by u_k while k < N_c; the
// terminal slack sigma; when a collision term is active (lifted), the cost s_J and one distance
// D_j per term; last, N_p separation slacks per separation constraint.
// Rows: kStateSize dynamics rows per stage (x_{k+1} = f(x_k, u_k)); with soft tail constraints,
// per tail stage (k > N_c) two yaw-rate rows and, per tail input (k >= N_c), two rows per input
// (both bounds); the terminal row; when lifted, the cost row and one distance row per term; N_p
// rows per separation constraint.
#pragma once

#include <algorithm>

#include "common/core/types.h"
#include "common/nmpc/nonlinear_program.h"

namespace dnmpc {

struct NlpLayout {
  NlpLayout() = default;  // no problem yet: counts of -1
  // Throws std::invalid_argument unless 1 <= control <= horizon and both counts are >= 0.
  NlpLayout(int horizon, int control, bool soft_tail_constraints, int collision_count,
            int separation_count);

  int horizon = 0;  // N_p
  int control = 0;  // N_c
  int tail = 0;     // N_p - N_c with soft tail constraints, else 0
  int collision_count = -1;
  int separation_count = -1;
  bool lifted = false;  // J lifted into s_J (a collision term is active)

  int stateOffset(int k) const {  // k = 1..N_p
    return kInputSize * std::min(k, control) + kStateSize * (k - 1);
  }
  int inputOffset(int k) const { return (kStateSize + kInputSize) * k; }  // k = 0..N_c - 1
  int dynamicsRow(int k) const { return kStateSize * k; }  // first row of x_{k+1} = f(x_k, u_k)
  int yawRow(int i) const { return yaw_row + 2 * i; }  // i-th tail stage (k = N_c + 1 + i): 2 rows
  int tailInputRow(int i, int input) const {           // tail stage k = N_c + i: 2 rows per input
    return tail_input_row + 2 * kInputSize * i + 2 * input;
  }
  int distanceIndex(int j) const { return cost_index + 1 + j; }
  int separationSlackIndex(int j, int k) const {  // k = 1..N_p
    return separation_slack_index + j * horizon + (k - 1);
  }
  int separationRow(int j, int k) const { return separation_row + j * horizon + (k - 1); }

  int slack_index = 0;             // sigma, after every stage block
  int cost_index = 0;              // s_J (valid when lifted)
  int separation_slack_index = 0;  // after every other variable
  int yaw_row = 0;                 // first soft yaw-rate row
  int tail_input_row = 0;          // first soft tail-input row
  int terminal_row = 0;
  int cost_row = 0;        // valid when lifted
  int distance_row = 0;    // valid when lifted
  int separation_row = 0;  // after every other row
  // Lower-triangle Hessian nonzeros count one dense block per stage block (u_0 first), then the
  // (s_J, D) block.
  NlpDimensions dimensions;
};

}  // namespace dnmpc
