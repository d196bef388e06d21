#include "common/graph/topology.h"

#include <gtest/gtest.h>

#include <string>

namespace dnmpc {
namespace {

// The paper's weak topology (section V, inset of Fig. 1): A1 <- {2, 3}, A2 <- {1, 3},
// A3 <- {1, 2}, A4 <- {2}, A5 <- {3}.
Topology paperWeakTopology() {
  return Topology({1, 2, 3, 4, 5}, {{2, 3}, {1, 3}, {1, 2}, {2}, {3}});
}

// True when every nonzero of the matrix lies in a diagonal block or above it.
bool isUpperBlockTriangular(const Eigen::MatrixXd& matrix,
                            const std::vector<std::vector<int>>& blocks) {
  std::vector<int> block_of_position;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    block_of_position.insert(block_of_position.end(), blocks[b].size(), static_cast<int>(b));
  }
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) {
      if (matrix(r, c) != 0.0 && block_of_position[c] < block_of_position[r]) return false;
    }
  }
  return true;
}

// The message of the TopologyError thrown by make, or "" if nothing was thrown.
template <typename Make>
std::string topologyErrorOf(Make make) {
  try {
    make();
  } catch (const TopologyError& error) {
    return error.what();
  }
  return "";
}

TEST(TopologyTest, PaperWeakTopologyIsWeaklyButNotStronglyConnected) {
  const Topology topology = paperWeakTopology();
  EXPECT_EQ(topology.size(), 5);
  EXPECT_FALSE(topology.isStronglyConnected());
  EXPECT_TRUE(topology.isWeaklyConnected());
  EXPECT_EQ(topology.outNeighbours(2), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(topology.outNeighbours(4), (std::vector<int>{}));
  EXPECT_TRUE(topology.hasEdge(2, 4));
  EXPECT_FALSE(topology.hasEdge(4, 2));
}

TEST(TopologyTest, ConnectivityMatrixHasOneWhereAgentReceives) {
  const Topology topology = paperWeakTopology();
  Eigen::MatrixXd expected(5, 5);
  expected << 0, 1, 1, 0, 0,  //
      1, 0, 1, 0, 0,          //
      1, 1, 0, 0, 0,          //
      0, 1, 0, 0, 0,          //
      0, 0, 1, 0, 0;
  EXPECT_EQ(topology.connectivityMatrix(), expected);
}

TEST(TopologyTest, PaperWeakBlocksPutReceiversFirstAndTheLeaderBlockLast) {
  const Topology topology = paperWeakTopology();
  const std::vector<std::vector<int>> expected_blocks{{4}, {5}, {1, 2, 3}};
  EXPECT_EQ(topology.stronglyConnectedBlocks(), expected_blocks);
  EXPECT_EQ(topology.blockOrderIds(), (std::vector<int>{4, 5, 1, 2, 3}));
  const Eigen::MatrixXd permuted = topology.permutedConnectivityMatrix();
  EXPECT_TRUE(isUpperBlockTriangular(permuted, expected_blocks));
  // The last block (the leader's) receives from nobody outside itself: its rows are zero left
  // of its diagonal block, like the zero last row of the paper's Lemma 2 matrix.
  EXPECT_EQ(permuted.bottomLeftCorner(3, 2).cwiseAbs().sum(), 0.0);
  // Same edges, only reordered.
  EXPECT_EQ(permuted.sum(), topology.connectivityMatrix().sum());
  EXPECT_EQ(permuted(0, 3), 1.0);  // A4 receives from A2
  EXPECT_EQ(permuted(1, 4), 1.0);  // A5 receives from A3
}

TEST(TopologyTest, PaperWeakHopsAndRelays) {
  const Topology topology = paperWeakTopology();
  EXPECT_EQ(topology.hopsFrom(1), (std::vector<int>{0, 1, 1, 2, 2}));
  EXPECT_EQ(topology.relayFor(4, 1), 2);
  EXPECT_EQ(topology.relayFor(5, 1), 3);
  EXPECT_EQ(topology.relayFor(1, 1), -1);
  EXPECT_EQ(topology.relayFor(2, 1), -1);
  EXPECT_EQ(topology.relayFor(3, 1), -1);
  // Nobody hears A4: it is unreachable as a source.
  EXPECT_EQ(topology.hopsFrom(4), (std::vector<int>{-1, -1, -1, 0, -1}));
  EXPECT_NE(topologyErrorOf([&] { topology.relayFor(1, 4); }).find("agent 1"), std::string::npos);
}

TEST(TopologyTest, RelayTiesGoToTheSmallestId) {
  // 1 -> 3 -> 2 and 1 -> 4 -> 2: both relays are one hop from the source.
  const Topology topology({1, 2, 3, 4}, {{}, {4, 3}, {1}, {1}});
  EXPECT_EQ(topology.hopsFrom(1), (std::vector<int>{0, 2, 1, 1}));
  EXPECT_EQ(topology.relayFor(2, 1), 3);
}

TEST(TopologyTest, RelayPrefersTheNeighbourClosestToTheSource) {
  // 1 -> 2 -> 3 -> 4 and 1 -> 5 -> 4: agent 4 hears 3 (two hops) and 5 (one hop).
  const Topology topology({1, 2, 3, 4, 5}, {{}, {1}, {2}, {3, 5}, {1}});
  EXPECT_EQ(topology.relayFor(4, 1), 5);
  EXPECT_EQ(topology.relayFor(3, 1), 2);
}

TEST(TopologyTest, PaperStrongTopologyIsOneBlock) {
  const Topology topology({1, 2, 3, 4, 5}, {{2, 3}, {1, 3, 4}, {1, 2, 5}, {2, 5}, {3, 4}});
  EXPECT_TRUE(topology.isStronglyConnected());
  EXPECT_TRUE(topology.isWeaklyConnected());
  EXPECT_EQ(topology.stronglyConnectedBlocks(), (std::vector<std::vector<int>>{{1, 2, 3, 4, 5}}));
}

TEST(TopologyTest, DirectedRingIsStronglyConnected) {
  // 10 -> 20 -> 30 -> 40 -> 10, ids not in order of the edges.
  const Topology topology({30, 10, 40, 20}, {{20}, {40}, {30}, {10}});
  EXPECT_TRUE(topology.isStronglyConnected());
  EXPECT_TRUE(topology.isWeaklyConnected());
  ASSERT_EQ(topology.stronglyConnectedBlocks().size(), 1u);
  EXPECT_EQ(topology.stronglyConnectedBlocks()[0], (std::vector<int>{10, 20, 30, 40}));
  EXPECT_EQ(topology.hopsFrom(10), (std::vector<int>{2, 0, 3, 1}));
  EXPECT_EQ(topology.relayFor(40, 10), 30);
}

TEST(TopologyTest, DisconnectedGraphIsNeither) {
  // {1 <-> 2} and {3 <-> 4} never talk.
  const Topology topology({1, 2, 3, 4}, {{2}, {1}, {4}, {3}});
  EXPECT_FALSE(topology.isStronglyConnected());
  EXPECT_FALSE(topology.isWeaklyConnected());
  EXPECT_EQ(topology.hopsFrom(1), (std::vector<int>{0, 1, -1, -1}));
  EXPECT_EQ(topology.stronglyConnectedBlocks(), (std::vector<std::vector<int>>{{1, 2}, {3, 4}}));
  EXPECT_NE(topologyErrorOf([&] { topology.relayFor(3, 1); }).find("agent 3"), std::string::npos);
}

TEST(TopologyTest, SingleAgentWithoutEdges) {
  const Topology topology({7}, {{}});
  EXPECT_TRUE(topology.isStronglyConnected());
  EXPECT_TRUE(topology.isWeaklyConnected());
  EXPECT_EQ(topology.connectivityMatrix(), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_EQ(topology.stronglyConnectedBlocks(), (std::vector<std::vector<int>>{{7}}));
}

TEST(TopologyTest, ChainBlocksAreUpperTriangularWhateverTheIdOrder) {
  // 5 -> 1 -> 4 -> 2 -> 3 plus a back edge 2 -> 1 making {1, 4, 2} one block.
  const Topology topology({1, 2, 3, 4, 5}, {{5, 2}, {4}, {2}, {1}, {}});
  const std::vector<std::vector<int>> expected{{3}, {1, 2, 4}, {5}};
  EXPECT_EQ(topology.stronglyConnectedBlocks(), expected);
  EXPECT_TRUE(isUpperBlockTriangular(topology.permutedConnectivityMatrix(), expected));
}

TEST(TopologyTest, RejectsUnknownNeighbourNamingTheAgent) {
  const std::string message = topologyErrorOf([] { Topology({1, 2}, {{2}, {3}}); });
  EXPECT_NE(message.find("agent 2"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown in-neighbour id 3"), std::string::npos) << message;
}

TEST(TopologyTest, RejectsSelfLoop) {
  const std::string message = topologyErrorOf([] { Topology({1, 2}, {{1}, {}}); });
  EXPECT_NE(message.find("agent 1"), std::string::npos) << message;
  EXPECT_NE(message.find("self-loop"), std::string::npos) << message;
}

TEST(TopologyTest, RejectsDuplicateNeighbour) {
  const std::string message = topologyErrorOf([] { Topology({1, 2, 3}, {{}, {1, 3, 1}, {}}); });
  EXPECT_NE(message.find("agent 2"), std::string::npos) << message;
  EXPECT_NE(message.find("twice"), std::string::npos) << message;
}

TEST(TopologyTest, RejectsDuplicateAgentIds) {
  const std::string message = topologyErrorOf([] { Topology({1, 2, 1}, {{}, {}, {}}); });
  EXPECT_NE(message.find("duplicate agent id 1"), std::string::npos) << message;
}

TEST(TopologyTest, RejectsEmptyAndMismatchedInput) {
  EXPECT_THROW(Topology({}, {}), TopologyError);
  EXPECT_THROW(Topology({1, 2}, {{}}), TopologyError);
  EXPECT_THROW(paperWeakTopology().indexOf(9), TopologyError);
  EXPECT_THROW(paperWeakTopology().hopsFrom(9), TopologyError);
  // TopologyError is bad user input.
  EXPECT_THROW(Topology({1}, {{1}}), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
