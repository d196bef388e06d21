// The directed information graph of a scenario. Agent i lists its in-neighbours j: the edge
// j -> i means that i receives j's planned trajectory. Agents are named by their ids (the
// scenario's, e.g. 1..5 for A1..A5); indices 0..size()-1 follow the order of the ids given.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace dnmpc {

// Bad topology input (a user's scenario): the message names the agent and what was wrong.
class TopologyError : public std::invalid_argument {
 public:
  explicit TopologyError(const std::string& message) : std::invalid_argument(message) {}
};

class Topology {
 public:
  // ids: agent ids; in_neighbours[k]: in-neighbour ids of agent ids[k]. Throws TopologyError
  // naming the agent for an unknown neighbour id, a self-loop, a duplicate neighbour, duplicate
  // agent ids, no agents, or sizes of ids and in_neighbours that differ.
  Topology(std::vector<int> ids, std::vector<std::vector<int>> in_neighbours);

  int size() const { return static_cast<int>(ids_.size()); }
  const std::vector<int>& ids() const { return ids_; }
  bool contains(int id) const;
  // Index of an id in ids(); throws TopologyError for an unknown id.
  int indexOf(int id) const;
  // Ids this agent receives from, in the order given.
  const std::vector<int>& inNeighbours(int id) const;
  // Ids that receive from this agent, in increasing id order.
  const std::vector<int>& outNeighbours(int id) const;
  bool hasEdge(int from_id, int to_id) const;

  // Every agent reaches every other along directed edges (a single agent is strongly connected).
  bool isStronglyConnected() const;
  // Connected when the directions are ignored. Note the paper calls a network "weakly
  // connected" when it is connected but not strongly; that is isWeaklyConnected() &&
  // !isStronglyConnected() here.
  bool isWeaklyConnected() const;

  // Gamma = [gamma_ij] in index order: gamma_ij = 1 if agent i receives from agent j, else 0
  // (gamma_ii = 0), the paper's connectivity matrix with unit gains.
  Eigen::MatrixXd connectivityMatrix() const;

  // The strongly connected components (from SuiteSparse BTF), each a list of ids in increasing
  // order, ordered so that the permuted Gamma is upper block-triangular: an agent in block b
  // receives only from blocks b, b+1, ...; i.e. information flows from later blocks to earlier
  // ones and the blocks that hear nobody outside themselves (the leader's) come last, as the
  // zero last row of the paper's Lemma 2 matrix. Among blocks the order leaves free, the block
  // with the smaller smallest id comes first, so the result does not depend on BTF internals.
  // For the paper's weak topology: {4}, {5}, {1, 2, 3}.
  const std::vector<std::vector<int>>& stronglyConnectedBlocks() const { return blocks_; }
  // The ids in block order (the concatenation of stronglyConnectedBlocks()).
  std::vector<int> blockOrderIds() const;
  // Gamma with rows and columns in blockOrderIds() order: upper block-triangular.
  Eigen::MatrixXd permutedConnectivityMatrix() const;

  // Directed hop count source -> each agent, in index order (0 for the source, -1 when
  // unreachable). Throws TopologyError for an unknown source id.
  std::vector<int> hopsFrom(int source_id) const;
  // For an agent that does not hear source_id directly: the in-neighbour that relays the
  // source's packets to it, the one with the smallest hop count from the source (ties to the
  // smallest id). -1 for the source itself or a direct out-neighbour of it. Throws
  // TopologyError when the agent cannot be reached from the source.
  int relayFor(int agent_id, int source_id) const;

 private:
  void computeBlocks();
  // By index: the agents connected to index `start` when directions are ignored.
  std::vector<bool> reachableIgnoringDirection(int start) const;

  std::vector<int> ids_;
  std::vector<std::vector<int>> in_neighbours_;   // by index, as ids
  std::vector<std::vector<int>> out_neighbours_;  // by index, as ids, sorted
  std::vector<std::vector<int>> blocks_;
};

}  // namespace dnmpc
