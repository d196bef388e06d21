// The sparse LDL^T on KKT-like matrices: solutions against a dense solve, inertia against the
// eigenvalues, zero pivots reported, and the ordering's rules (a permutation; delayed rows wait
// for a neighbour).
#include "common/linsolve/sparse_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>

namespace dnmpc::linsolve {
namespace {

// A matrix as triplets of its lower triangle (some entries split into duplicates), with its
// dense form for reference.
struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  std::vector<char> delayed;
  Eigen::MatrixXd dense;
};

void add(Triplets* t, int i, int j, double value) {
  if (i < j) std::swap(i, j);
  t->rows.push_back(i);
  t->cols.push_back(j);
  t->values.push_back(value);
  t->dense(i, j) += value;
  if (i != j) t->dense(j, i) += value;
}

// A banded optimal-control-like KKT matrix [H J^T; J -delta I] with `stages` stages of 3
// variables and 2 constraints each; H has `negative` deliberately negative diagonal entries.
Triplets kkt(int stages, double delta, int negative, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Triplets t;
  const int nx = 3 * stages;
  const int nc = 2 * stages;
  t.n = nx + nc;
  t.dense = Eigen::MatrixXd::Zero(t.n, t.n);
  t.delayed.assign(t.n, 0);
  for (int i = 0; i < nx; ++i) {
    const double diagonal = i < negative ? -0.5 : 2.0 + uniform(random);
    add(&t, i, i, 0.5 * diagonal);
    add(&t, i, i, 0.5 * diagonal);  // a duplicate: summed
    if (i + 1 < nx) add(&t, i + 1, i, 0.3 * uniform(random));
  }
  for (int c = 0; c < nc; ++c) {
    const int row = nx + c;
    const int stage = c / 2;
    for (int v = 3 * stage; v < std::min(nx, 3 * stage + 5); ++v) {
      add(&t, row, v, uniform(random) + (v == 3 * stage + (c % 2) ? 2.0 : 0.0));
    }
    if (delta > 0.0) {
      add(&t, row, row, -delta);
    } else {
      t.delayed[row] = 1;  // zero diagonal: must wait for a neighbour
    }
  }
  return t;
}

void expectSolves(const Triplets& t, double tolerance) {
  SparseLdlt ldlt;
  ASSERT_TRUE(ldlt.analyse(t.n, t.rows, t.cols, t.delayed));
  const Inertia inertia = ldlt.factorize(t.values);
  ASSERT_EQ(inertia.zero, 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(t.dense);
  const int negative = static_cast<int>((eigen.eigenvalues().array() < 0.0).count());
  EXPECT_EQ(inertia.negative, negative);
  EXPECT_EQ(inertia.positive, t.n - negative);
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  std::vector<double> b(t.n);
  for (double& v : b) v = normal(random);
  const std::vector<double> x = ldlt.solve(b);
  const Eigen::VectorXd residual =
      t.dense * Eigen::Map<const Eigen::VectorXd>(x.data(), t.n) -
      Eigen::Map<const Eigen::VectorXd>(b.data(), t.n);
  EXPECT_LT(residual.norm(), tolerance * Eigen::Map<const Eigen::VectorXd>(b.data(), t.n).norm());
}

TEST(SparseLdltTest, SolvesRegularisedKktMatricesWithTheirInertia) {
  for (unsigned seed = 1; seed <= 5; ++seed) expectSolves(kkt(20, 1e-8, 0, seed), 1e-10);
}

TEST(SparseLdltTest, ZeroConstraintBlockNeedsTheDelayedOrder) {
  // delta_c = 0, as Ipopt's KKT matrix usually is: the constraint rows have a zero diagonal.
  for (unsigned seed = 1; seed <= 5; ++seed) expectSolves(kkt(20, 0.0, 0, seed), 1e-9);
  // Without delaying it, [0 1; 1 2] is eliminated from row 0 (ties go to the lower index),
  // whose pivot is exactly zero; delayed, row 1 goes first and both pivots are fine.
  const std::vector<int> rows = {0, 1, 1}, cols = {0, 0, 1};
  const std::vector<double> values = {0.0, 1.0, 2.0};
  SparseLdlt plain, delayed;
  ASSERT_TRUE(plain.analyse(2, rows, cols, {0, 0}));
  EXPECT_EQ(plain.factorize(values).zero, 1);
  ASSERT_TRUE(delayed.analyse(2, rows, cols, {1, 0}));
  const Inertia inertia = delayed.factorize(values);
  EXPECT_EQ(inertia.zero, 0);
  EXPECT_EQ(inertia.positive, 1);
  EXPECT_EQ(inertia.negative, 1);
  const std::vector<double> x = delayed.solve({1.0, 4.0});  // x = (2, 1)
  EXPECT_NEAR(x[0], 2.0, 1e-14);
  EXPECT_NEAR(x[1], 1.0, 1e-14);
}

TEST(SparseLdltTest, CountsNegativeEigenvaluesOfAnIndefiniteHessian) {
  // Negative curvature in H: the inertia must show it (this is what Ipopt's correction reads).
  for (unsigned seed = 1; seed <= 5; ++seed) expectSolves(kkt(10, 1e-8, 4, seed), 1e-8);
}

TEST(SparseLdltTest, ReportsAZeroPivotOfASingularMatrix) {
  // Two equal rows: [1 1; 1 1] is singular; and an empty row.
  Triplets t;
  t.n = 3;
  t.dense = Eigen::MatrixXd::Zero(3, 3);
  t.delayed.assign(3, 0);
  add(&t, 0, 0, 1.0);
  add(&t, 1, 0, 1.0);
  add(&t, 1, 1, 1.0);
  SparseLdlt ldlt;
  ASSERT_TRUE(ldlt.analyse(t.n, t.rows, t.cols, t.delayed));
  const Inertia inertia = ldlt.factorize(t.values);
  EXPECT_EQ(inertia.zero, 2);
  EXPECT_EQ(inertia.positive, 1);
  const std::vector<double> x = ldlt.solve({1.0, 1.0, 1.0});
  for (const double v : x) EXPECT_TRUE(std::isfinite(v));
}

TEST(SparseLdltTest, OrderIsAPermutationAndDelayedNodesWaitForANeighbour) {
  // A star: the centre (0) has the largest degree and goes last; leaf 1 is delayed.
  const int n = 6;
  std::vector<int> rows, cols;
  for (int leaf = 1; leaf < n; ++leaf) {
    rows.push_back(leaf);
    cols.push_back(0);
  }
  SymmetricGraph graph;
  ASSERT_TRUE(buildGraph(n, static_cast<int>(rows.size()), rows.data(), cols.data(), 0, &graph));
  std::vector<char> delayed(n, 0);
  delayed[1] = 1;
  const std::vector<int> order = minimumDegreeOrder(graph, delayed);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_EQ(order.front(), 2) << "lowest eligible index of least degree";
  EXPECT_NE(order.front(), 1);
  // Only-delayed graphs still get a full order.
  const std::vector<int> all = minimumDegreeOrder(graph, std::vector<char>(n, 1));
  EXPECT_EQ(all.size(), static_cast<std::size_t>(n));
}

TEST(SparseLdltTest, RejectsIndicesOutOfRange) {
  SymmetricGraph graph;
  const int rows[] = {0, 3};
  const int cols[] = {0, 0};
  EXPECT_FALSE(buildGraph(3, 2, rows, cols, 0, &graph));
  const int one_based[] = {0, 1};
  EXPECT_FALSE(buildGraph(3, 2, one_based, one_based, 1, &graph));  // 0 is below base 1
  SparseLdlt ldlt;
  EXPECT_FALSE(ldlt.analyse(3, {0, 3}, {0, 0}, {}));
}

}  // namespace
}  // namespace dnmpc::linsolve
