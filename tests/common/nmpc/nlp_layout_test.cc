// The NLP layout: the stage blocks tile the variables, the row groups tile the rows, and the
// paper's horizons give the sizes the README quotes (331 variables, 300 dynamics rows and 211
// inequalities for the leader).
#include "common/nmpc/nlp_layout.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace dnmpc {
namespace {

TEST(NlpLayoutTest, ThePapersHorizonsGiveTheQuotedSizes) {
  const NlpLayout layout(50, 15, /*soft_tail_constraints=*/true, 0, 0);
  EXPECT_EQ(layout.dimensions.variables, 331);  // 15 inputs x 2 + 50 states x 6 + sigma
  EXPECT_EQ(layout.yaw_row, 300);               // the dynamics rows come first
  EXPECT_EQ(layout.dimensions.constraints - layout.yaw_row, 211);  // 35 x (2 + 4) + terminal
  EXPECT_FALSE(layout.lifted);
}

TEST(NlpLayoutTest, StageBlocksTileTheVariablesAndRowGroupsTileTheRows) {
  const int horizon = 7, control = 3, collisions = 2, separations = 2;
  const NlpLayout layout(horizon, control, true, collisions, separations);
  std::vector<int> owner(static_cast<std::size_t>(layout.dimensions.variables), 0);
  const auto claim = [&](int begin, int count) {
    for (int i = begin; i < begin + count; ++i) ++owner[static_cast<std::size_t>(i)];
  };
  for (int k = 0; k < control; ++k) claim(layout.inputOffset(k), kInputSize);
  for (int k = 1; k <= horizon; ++k) claim(layout.stateOffset(k), kStateSize);
  claim(layout.slack_index, 1);
  claim(layout.cost_index, 1);
  for (int j = 0; j < collisions; ++j) claim(layout.distanceIndex(j), 1);
  for (int j = 0; j < separations; ++j) {
    for (int k = 1; k <= horizon; ++k) claim(layout.separationSlackIndex(j, k), 1);
  }
  for (std::size_t i = 0; i < owner.size(); ++i) EXPECT_EQ(owner[i], 1) << "variable " << i;

  std::vector<int> rows(static_cast<std::size_t>(layout.dimensions.constraints), 0);
  const auto row = [&](int begin, int count) {
    for (int i = begin; i < begin + count; ++i) ++rows[static_cast<std::size_t>(i)];
  };
  for (int k = 0; k < horizon; ++k) row(layout.dynamicsRow(k), kStateSize);
  for (int i = 0; i < horizon - control; ++i) row(layout.yawRow(i), 2);
  for (int i = 0; i < horizon - control; ++i) {
    for (int input = 0; input < kInputSize; ++input) row(layout.tailInputRow(i, input), 2);
  }
  row(layout.terminal_row, 1);
  row(layout.cost_row, 1);
  row(layout.distance_row, collisions);
  for (int j = 0; j < separations; ++j) {
    for (int k = 1; k <= horizon; ++k) row(layout.separationRow(j, k), 1);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], 1) << "row " << i;
}

TEST(NlpLayoutTest, WithoutSoftTailOrCollisionsTheOptionalGroupsVanish) {
  const NlpLayout layout(7, 3, /*soft_tail_constraints=*/false, 0, 0);
  EXPECT_EQ(layout.tail, 0);
  EXPECT_EQ(layout.terminal_row, layout.yaw_row);  // no yaw or tail-input rows
  EXPECT_EQ(layout.dimensions.constraints, 7 * kStateSize + 1);
  EXPECT_EQ(layout.dimensions.variables, layout.slack_index + 1);
}

TEST(NlpLayoutTest, RejectsImpossibleHorizons) {
  EXPECT_THROW(NlpLayout(5, 0, true, 0, 0), std::invalid_argument);
  EXPECT_THROW(NlpLayout(5, 6, true, 0, 0), std::invalid_argument);
  EXPECT_THROW(NlpLayout(5, 2, true, -1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
