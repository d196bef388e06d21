// Matrix Market files of symmetric matrices: duplicates summed, the upper triangle folded into
// the lower, values and the "% dnmpc" info lines read back exactly, malformed files refused.
#include "common/linsolve/matrix_market.h"

#include <gtest/gtest.h>

#include <sstream>

namespace dnmpc::linsolve {
namespace {

TEST(MatrixMarketTest, TripletsAreFoldedSummedAndReadBackExactly) {
  // 1-based: (1,1) twice, (1,2) in the upper triangle, (2,1) in the lower, a stored zero.
  const int rows[] = {1, 1, 1, 2, 3};
  const int cols[] = {1, 1, 2, 1, 3};
  const double values[] = {0.1, 0.2, 1.0 / 3.0, 1e-300, 0.0};
  SymmetricMatrixFile m;
  m.info["mu"] = "9.0909090909090899e-08";
  m.info["expected_negative_eigenvalues"] = "2";
  ASSERT_TRUE(symmetricFromTriplets(3, 5, rows, cols, values, 1, &m));
  ASSERT_EQ(m.values.size(), 3u);
  EXPECT_EQ(m.rows, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.cols, (std::vector<int>{0, 0, 2}));
  EXPECT_EQ(m.values[0], 0.1 + 0.2);
  EXPECT_EQ(m.values[1], 1.0 / 3.0 + 1e-300);
  EXPECT_EQ(m.values[2], 0.0) << "a stored zero stays in the pattern";
  std::stringstream file;
  writeMatrixMarket(m, file);
  SymmetricMatrixFile back;
  std::string error;
  ASSERT_TRUE(readMatrixMarket(file, &back, &error)) << error;
  EXPECT_EQ(back.n, 3);
  EXPECT_EQ(back.rows, m.rows);
  EXPECT_EQ(back.cols, m.cols);
  EXPECT_EQ(back.values, m.values) << "17 significant digits give the same doubles";
  EXPECT_EQ(back.info, m.info);
}

TEST(MatrixMarketTest, RefusesWhatItCannotRead) {
  const char* bad[] = {
      "",
      "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 1.0\n",
      "%%MatrixMarket matrix coordinate real symmetric\n2 3 1\n1 1 1.0\n",
      "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1.0\n",
      "%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n1 2 1.0\n",
      "%%MatrixMarket matrix coordinate real symmetric\n2 2 1\n3 1 1.0\n",
  };
  for (const char* text : bad) {
    std::istringstream in(text);
    SymmetricMatrixFile m;
    std::string error;
    EXPECT_FALSE(readMatrixMarket(in, &m, &error)) << text;
    EXPECT_FALSE(error.empty());
  }
  const int rows[] = {1};
  const int cols[] = {4};
  const double values[] = {1.0};
  SymmetricMatrixFile m;
  EXPECT_FALSE(symmetricFromTriplets(3, 1, rows, cols, values, 1, &m));
}

}  // namespace
}  // namespace dnmpc::linsolve
