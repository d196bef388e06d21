#include "common/analysis/small_gain_cycles.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace dnmpc {
namespace {

// gamma_ij as an edge of agent i (network index) from neighbour j (network index), or null.
const SmallGainFunction* gainOf(const SmallGainNetwork& network, int i, int j) {
  for (const SmallGainEdge& e : network.agents[static_cast<std::size_t>(i)].edges) {
    if (e.neighbour_index == j) return &e.gain;
  }
  return nullptr;
}

// Resolution of the offset search: geometric grid over (upper * 1e-15, upper], then bisection.
constexpr int kGridPoints = 1500;
constexpr double kLowestFraction = 1e-15;
constexpr int kBisections = 60;

}  // namespace

bool SmallGainCycleCheck::all_hold() const {
  return std::all_of(cycles.begin(), cycles.end(), [](const SmallGainCycle& c) { return c.holds; });
}

double composeCycle(const SmallGainNetwork& network, const std::vector<int>& cycle, double r) {
  // Innermost first: gamma_{i_k i_1}, then gamma_{i_{k-1} i_k}, ..., gamma_{i_1 i_2} last.
  double value = r;
  const std::size_t k = cycle.size();
  for (std::size_t step = 0; step < k; ++step) {
    const std::size_t at = k - 1 - step;
    const int i = cycle[at];
    const int j = cycle[(at + 1) % k];
    const SmallGainFunction* gain = gainOf(network, i, j);
    if (gain == nullptr) throw std::invalid_argument("composeCycle: not a cycle of the gain graph");
    value = (*gain)(value);
  }
  return value;
}

SmallGainCycleCheck checkSmallGainCycles(const SmallGainNetwork& network, double upper,
                                         std::size_t max_cycles) {
  if (!(std::isfinite(upper) && upper > 0.0)) {
    throw std::invalid_argument("checkSmallGainCycles: the upper end R must be finite and > 0");
  }
  SmallGainCycleCheck check;
  check.upper = upper;
  const int n = static_cast<int>(network.agents.size());
  // Cycles of the graph "i hears j" (an edge i -> j when gamma_ij exists), within a block,
  // each found once from its smallest index s, through indices > s only.
  std::vector<int> path;
  std::vector<bool> on_path(static_cast<std::size_t>(n), false);
  const auto record = [&] {
    if (check.cycles.size() >= max_cycles) {
      check.truncated = true;
      return;
    }
    SmallGainCycle cycle;
    cycle.linear_product = 1.0;
    for (std::size_t p = 0; p < path.size(); ++p) {
      cycle.agents.push_back(network.agents[static_cast<std::size_t>(path[p])].id);
      cycle.linear_product *=
          gainOf(network, path[p], path[(p + 1) % path.size()])->linear_coefficient;
    }
    const auto excess = [&](double r) { return composeCycle(network, path, r) - r; };
    // The last grid point (from the top) at which the composition reaches the identity.
    double above = -1.0;  // a point > r* with excess < 0 (the next grid point up)
    double below = -1.0;  // the largest grid point with excess >= 0
    for (int g = kGridPoints - 1; g >= 0; --g) {
      const double r =
          upper * std::pow(kLowestFraction, 1.0 - static_cast<double>(g) / (kGridPoints - 1));
      if (excess(r) >= 0.0) {
        below = r;
        break;
      }
      above = r;
    }
    if (below < 0.0) {
      cycle.offset = 0.0;  // below the identity everywhere on the grid
      cycle.holds = true;
    } else if (above < 0.0) {
      cycle.offset = upper;  // at or above the identity at R itself
      cycle.holds = false;
    } else {
      for (int b = 0; b < kBisections; ++b) {
        const double middle = std::sqrt(below * above);
        (excess(middle) >= 0.0 ? below : above) = middle;
      }
      cycle.offset = below;
      cycle.holds = true;
    }
    check.cycles.push_back(std::move(cycle));
  };
  std::vector<int> block_of(static_cast<std::size_t>(n), -1);
  for (int a = 0; a < n; ++a)
    block_of[static_cast<std::size_t>(a)] = network.agents[static_cast<std::size_t>(a)].block;
  std::function<void(int, int)> extend = [&](int start, int at) {
    for (const SmallGainEdge& e : network.agents[static_cast<std::size_t>(at)].edges) {
      const int next = e.neighbour_index;
      if (block_of[static_cast<std::size_t>(next)] != block_of[static_cast<std::size_t>(start)])
        continue;
      if (next == start) {
        record();
      } else if (next > start && !on_path[static_cast<std::size_t>(next)]) {
        path.push_back(next);
        on_path[static_cast<std::size_t>(next)] = true;
        extend(start, next);
        on_path[static_cast<std::size_t>(next)] = false;
        path.pop_back();
      }
      if (check.truncated) return;
    }
  };
  for (int s = 0; s < n && !check.truncated; ++s) {
    path.assign(1, s);
    on_path[static_cast<std::size_t>(s)] = true;
    extend(s, s);
    on_path[static_cast<std::size_t>(s)] = false;
  }
  return check;
}

}  // namespace dnmpc
