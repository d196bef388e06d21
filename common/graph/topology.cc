#include "common/graph/topology.h"

#include <btf.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <limits>
#include <queue>

namespace dnmpc {
namespace {

std::string agentName(int id) { return "agent " + std::to_string(id); }

}  // namespace

Topology::Topology(std::vector<int> ids, std::vector<std::vector<int>> in_neighbours)
    : ids_(std::move(ids)), in_neighbours_(std::move(in_neighbours)) {
  if (ids_.empty()) throw TopologyError("topology: expected at least one agent, got none");
  if (ids_.size() != in_neighbours_.size()) {
    throw TopologyError("topology: " + std::to_string(ids_.size()) + " agent ids but " +
                        std::to_string(in_neighbours_.size()) + " in-neighbour lists");
  }
  for (std::size_t k = 0; k < ids_.size(); ++k) {
    for (std::size_t m = 0; m < k; ++m) {
      if (ids_[m] == ids_[k]) {
        throw TopologyError("topology: duplicate agent id " + std::to_string(ids_[k]) +
                            " (at positions " + std::to_string(m) + " and " + std::to_string(k) +
                            ")");
      }
    }
  }
  out_neighbours_.assign(ids_.size(), {});
  for (std::size_t k = 0; k < ids_.size(); ++k) {
    const std::vector<int>& sources = in_neighbours_[k];
    for (std::size_t m = 0; m < sources.size(); ++m) {
      const int source = sources[m];
      if (source == ids_[k]) {
        throw TopologyError(agentName(ids_[k]) + " lists itself as an in-neighbour (self-loop)");
      }
      if (!contains(source)) {
        throw TopologyError(agentName(ids_[k]) + " lists unknown in-neighbour id " +
                            std::to_string(source));
      }
      const auto earlier_end = sources.begin() + static_cast<std::ptrdiff_t>(m);
      if (std::find(sources.begin(), earlier_end, source) != earlier_end) {
        throw TopologyError(agentName(ids_[k]) + " lists in-neighbour " + std::to_string(source) +
                            " twice");
      }
      out_neighbours_[indexOf(source)].push_back(ids_[k]);
    }
  }
  for (std::vector<int>& targets : out_neighbours_) std::sort(targets.begin(), targets.end());
  computeBlocks();
}

bool Topology::contains(int id) const {
  return std::find(ids_.begin(), ids_.end(), id) != ids_.end();
}

int Topology::indexOf(int id) const {
  const auto found = std::find(ids_.begin(), ids_.end(), id);
  if (found == ids_.end()) throw TopologyError("topology: unknown agent id " + std::to_string(id));
  return static_cast<int>(found - ids_.begin());
}

const std::vector<int>& Topology::inNeighbours(int id) const { return in_neighbours_[indexOf(id)]; }

const std::vector<int>& Topology::outNeighbours(int id) const {
  return out_neighbours_[indexOf(id)];
}

bool Topology::hasEdge(int from_id, int to_id) const {
  const std::vector<int>& sources = inNeighbours(to_id);
  return std::find(sources.begin(), sources.end(), from_id) != sources.end();
}

std::vector<bool> Topology::reachableIgnoringDirection(int start) const {
  std::vector<bool> reached(ids_.size(), false);
  std::deque<int> frontier{start};
  reached[start] = true;
  const auto visit = [&](const std::vector<int>& next_ids) {
    for (int id : next_ids) {
      const int index = indexOf(id);
      if (!reached[index]) {
        reached[index] = true;
        frontier.push_back(index);
      }
    }
  };
  while (!frontier.empty()) {
    const int current = frontier.front();
    frontier.pop_front();
    visit(out_neighbours_[current]);
    visit(in_neighbours_[current]);
  }
  return reached;
}

bool Topology::isStronglyConnected() const { return blocks_.size() == 1; }

bool Topology::isWeaklyConnected() const {
  const std::vector<bool> reached = reachableIgnoringDirection(0);
  return std::all_of(reached.begin(), reached.end(), [](bool r) { return r; });
}

Eigen::MatrixXd Topology::connectivityMatrix() const {
  const int n = size();
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int source : in_neighbours_[i]) gamma(i, indexOf(source)) = 1.0;
  }
  return gamma;
}

void Topology::computeBlocks() {
  const int n = size();
  // Gamma in compressed-column form: column j holds the rows i that receive from j. BTF's
  // strongcomp (Q = NULL) returns a symmetric permutation P with Gamma(P, P) upper
  // block-triangular; it ignores the diagonal, which is zero here anyway. btf_order is not
  // used: its maximum transversal permutes columns alone, which does not keep the graph.
  const std::size_t agent_count = ids_.size();
  std::vector<int> column_starts(agent_count + 1, 0);
  std::vector<int> row_indices;
  for (int j = 0; j < n; ++j) {
    for (int target : out_neighbours_[j]) row_indices.push_back(indexOf(target));
    column_starts[j + 1] = static_cast<int>(row_indices.size());
  }
  if (row_indices.empty()) row_indices.push_back(0);  // BTF reads Ai even when nnz is zero
  std::vector<int> permutation(agent_count), block_starts(agent_count + 1), work(4 * agent_count);
  const int block_count = btf_strongcomp(n, column_starts.data(), row_indices.data(), nullptr,
                                         permutation.data(), block_starts.data(), work.data());

  std::vector<int> block_of(n, -1);
  std::vector<std::vector<int>> components(block_count);
  for (int b = 0; b < block_count; ++b) {
    for (int k = block_starts[b]; k < block_starts[b + 1]; ++k) {
      block_of[permutation[k]] = b;
      components[b].push_back(ids_[permutation[k]]);
    }
    std::sort(components[b].begin(), components[b].end());
  }

  // Canonical order, still upper block-triangular: a block that receives from block C must
  // precede C, so a block is ready once every block that receives from it is placed. Ready
  // blocks go smallest id first.
  std::vector<std::vector<int>> receivers(block_count);  // blocks that receive from b
  for (int i = 0; i < n; ++i) {
    for (int source : in_neighbours_[i]) {
      const int from = block_of[indexOf(source)];
      const int to = block_of[i];
      if (from != to) receivers[from].push_back(to);
    }
  }
  std::vector<int> unplaced_receivers(block_count, 0);
  std::vector<std::vector<int>> senders(block_count);  // blocks that b receives from
  for (int b = 0; b < block_count; ++b) {
    std::sort(receivers[b].begin(), receivers[b].end());
    receivers[b].erase(std::unique(receivers[b].begin(), receivers[b].end()), receivers[b].end());
    unplaced_receivers[b] = static_cast<int>(receivers[b].size());
    for (int to : receivers[b]) senders[to].push_back(b);
  }
  using Ready = std::pair<int, int>;  // (smallest id, block)
  std::priority_queue<Ready, std::vector<Ready>, std::greater<Ready>> ready;
  for (int b = 0; b < block_count; ++b) {
    if (unplaced_receivers[b] == 0) ready.emplace(components[b].front(), b);
  }
  blocks_.clear();
  while (!ready.empty()) {
    const int b = ready.top().second;
    ready.pop();
    blocks_.push_back(components[b]);
    for (int from : senders[b]) {
      if (--unplaced_receivers[from] == 0) ready.emplace(components[from].front(), from);
    }
  }
}

std::vector<int> Topology::blockOrderIds() const {
  std::vector<int> order;
  order.reserve(ids_.size());
  for (const std::vector<int>& block : blocks_)
    order.insert(order.end(), block.begin(), block.end());
  return order;
}

Eigen::MatrixXd Topology::permutedConnectivityMatrix() const {
  const Eigen::MatrixXd gamma = connectivityMatrix();
  const std::vector<int> order = blockOrderIds();
  const int n = size();
  Eigen::MatrixXd permuted(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) permuted(r, c) = gamma(indexOf(order[r]), indexOf(order[c]));
  }
  return permuted;
}

std::vector<int> Topology::hopsFrom(int source_id) const {
  const int source = indexOf(source_id);
  std::vector<int> hops(ids_.size(), -1);
  std::deque<int> frontier{source};
  hops[source] = 0;
  while (!frontier.empty()) {
    const int current = frontier.front();
    frontier.pop_front();
    for (int target_id : out_neighbours_[current]) {
      const int target = indexOf(target_id);
      if (hops[target] < 0) {
        hops[target] = hops[current] + 1;
        frontier.push_back(target);
      }
    }
  }
  return hops;
}

int Topology::relayFor(int agent_id, int source_id) const {
  const int agent = indexOf(agent_id);
  const std::vector<int> hops = hopsFrom(source_id);
  if (hops[agent] < 0) {
    throw TopologyError(agentName(agent_id) + " cannot receive the packets of agent " +
                        std::to_string(source_id) + ": no directed path from it");
  }
  if (hops[agent] <= 1) return -1;  // the source itself or one of its direct out-neighbours
  int best_relay = -1;
  int best_hops = std::numeric_limits<int>::max();
  for (int candidate : in_neighbours_[agent]) {
    const int candidate_hops = hops[indexOf(candidate)];
    if (candidate_hops < 0) continue;
    if (candidate_hops < best_hops || (candidate_hops == best_hops && candidate < best_relay)) {
      best_hops = candidate_hops;
      best_relay = candidate;
    }
  }
  return best_relay;
}

}  // namespace dnmpc
