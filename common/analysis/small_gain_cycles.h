// The cycle form of the small-gain condition (Dashkovskiy, Ruffer, Wirth 2010, with the max
// aggregator): the network of gains gamma_ij satisfies the small-gain condition on (0, R] iff
// for every simple cycle i_1 <- i_2 <- ... <- i_k <- i_1 of the gain graph the composition
//   gamma_{i_1 i_2} o gamma_{i_2 i_3} o ... o gamma_{i_k i_1}
// stays below the identity. The paper states the condition pointwise (eq. SGC_expanded, checked
// in small_gain.h); this is the condition its quoted theorem asks for. With gains of the form
// a sqrt(r) + b r the composition exceeds the identity near 0 (the sqrt term), so the check is
// practical: it reports the offset r*, the largest r in (0, R] at which the composition reaches
// r, and whether the composition stays below the identity on (r*, R].
// The cycles are taken within each strongly connected block (edges between blocks form no
// cycle). A rotation of a cycle composes conjugate functions, so each cycle is listed once,
// starting from its smallest network index.
#pragma once

#include <cstddef>
#include <vector>

#include "common/analysis/small_gain.h"

namespace dnmpc {

struct SmallGainCycle {
  std::vector<int> agents;      // ids i_1, ..., i_k (i_1 hears i_2, ..., i_k hears i_1)
  double offset = 0.0;          // r*: largest r in (0, R] with composition(r) >= r; 0: none
  bool holds = false;           // composition(r) < r on (offset, R] (and offset < R)
  double linear_product = 0.0;  // prod b: the composition's slope for large r
};

struct SmallGainCycleCheck {
  double upper = 0.0;                  // R
  std::vector<SmallGainCycle> cycles;  // every simple cycle within a block, up to max_cycles
  bool truncated = false;              // more cycles than max_cycles exist
  bool all_hold() const;
};

// The composition along `cycle` (network indices, i_1 first) at r.
double composeCycle(const SmallGainNetwork& network, const std::vector<int>& cycle, double r);

// Every simple cycle of every block, checked on (0, upper]. Throws std::invalid_argument unless
// upper is finite and > 0.
SmallGainCycleCheck checkSmallGainCycles(const SmallGainNetwork& network, double upper,
                                         std::size_t max_cycles = 10000);

}  // namespace dnmpc
