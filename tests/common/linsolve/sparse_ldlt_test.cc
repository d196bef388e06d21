// The sparse LDL^T on KKT-like matrices: solutions against a dense solve, inertia against the
// eigenvalues, zero pivots reported, and the ordering's rules (a permutation; delayed rows wait
// for a neighbour).
#include "common/linsolve/sparse_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <limits>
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

void expectSolves(const Triplets& t, double tolerance,
                  Ordering ordering = Ordering::kMinimumDegree) {
  SparseLdlt ldlt;
  ASSERT_TRUE(ldlt.analyse(t.n, t.rows, t.cols, t.delayed, ordering));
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

// The theorem's bound instead of a fixed tolerance (the fixed ones above were set for the
// hand-written order; the growth of |L||D||L^T| depends on the order): no zero pivot, the
// dense inertia, and |b - A x| <= gamma_3n (|L||D||L^T|)|x| componentwise (Higham, 2nd ed.,
// thm. 9.4 with U = D L^T), the residual taken in long double.
void expectBackwardStable(const Triplets& t, Ordering ordering) {
  SparseLdlt ldlt;
  ASSERT_TRUE(ldlt.analyse(t.n, t.rows, t.cols, t.delayed, ordering));
  const Inertia inertia = ldlt.factorize(t.values);
  ASSERT_EQ(inertia.zero, 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(t.dense);
  EXPECT_EQ(inertia.negative, static_cast<int>((eigen.eigenvalues().array() < 0.0).count()));
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  std::vector<double> b(t.n);
  for (double& v : b) v = normal(random);
  const std::vector<double> x = ldlt.solve(b);
  const std::vector<double> bound = ldlt.absoluteFactorProduct(x);
  const double u = std::numeric_limits<double>::epsilon() / 2.0;
  const double gamma = 3.0 * t.n * u / (1.0 - 3.0 * t.n * u);
  for (int i = 0; i < t.n; ++i) {
    long double r = b[i];
    for (int j = 0; j < t.n; ++j) r -= static_cast<long double>(t.dense(i, j)) * x[j];
    EXPECT_LE(static_cast<double>(std::abs(r)), gamma * bound[i]) << "row " << i;
  }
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


// The AMD order (SuiteSparse + the fix-up) on the same KKT matrices: a permutation, every
// zero-diagonal row after a neighbour, and the factorisations as good as with the hand-written
// order (same tolerances as above).
TEST(SparseLdltTest, AmdOrderKeepsDelayedRowsAfterANeighbourAndSolves) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Triplets t = kkt(20, 0.0, 0, seed);
    SymmetricGraph graph;
    ASSERT_TRUE(
        buildGraph(t.n, static_cast<int>(t.rows.size()), t.rows.data(), t.cols.data(), 0, &graph));
    const std::vector<int> order = approximateMinimumDegreeOrder(graph, t.delayed);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < t.n; ++i) ASSERT_EQ(sorted[i], i);
    EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(graph, t.delayed, order), 0);
    EXPECT_EQ(delayedNodesWithoutAMatchedNeighbour(graph, t.delayed, order), 0);
    EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(
                  graph, t.delayed, minimumDegreeOrder(graph, t.delayed)),
              0);
    expectBackwardStable(t, Ordering::kApproximateMinimumDegree);
    expectBackwardStable(kkt(20, 1e-8, 0, seed), Ordering::kApproximateMinimumDegree);
    expectBackwardStable(kkt(10, 1e-8, 4, seed), Ordering::kApproximateMinimumDegree);
    expectBackwardStable(t, Ordering::kMinimumDegree);
  }
}

// Why a fix-up is needed: AMD alone may take a zero-diagonal row of least degree first, whose
// pivot is the bare zero ([0 1; 1 2] again: both nodes have degree 1).
TEST(SparseLdltTest, FixUpMovesADelayedNodeBehindTheNextNeighbour) {
  // Path 0 - 1 - 2 - 3, nodes 0 and 3 delayed, the order as given.
  const int rows[] = {1, 2, 3};
  const int cols[] = {0, 1, 2};
  SymmetricGraph path;
  ASSERT_TRUE(buildGraph(4, 3, rows, cols, 0, &path));
  const std::vector<char> delayed = {1, 0, 0, 1};
  EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(path, delayed, {0, 1, 2, 3}), 1);
  EXPECT_EQ(delayNodesAfterANeighbour(path, delayed, {0, 1, 2, 3}), (std::vector<int>{1, 0, 2, 3}));
  // 3 first: it waits for 2, which waits for nothing; 0 waits for 1.
  EXPECT_EQ(delayNodesAfterANeighbour(path, delayed, {3, 0, 2, 1}), (std::vector<int>{2, 3, 1, 0}));
  // Two delayed neighbours in a row wait in a chain: 0 for 1, 1 for 2.
  EXPECT_EQ(delayNodesAfterANeighbour(path, {1, 1, 0, 0}, {0, 1, 2, 3}),
            (std::vector<int>{2, 1, 0, 3}));
  // A delayed node without neighbours goes last; one with only waiting delayed neighbours at
  // once (and is the one counted).
  SymmetricGraph pair;
  const int r2[] = {1};
  const int c2[] = {0};
  ASSERT_TRUE(buildGraph(3, 1, r2, c2, 0, &pair));
  const std::vector<int> fixed = delayNodesAfterANeighbour(pair, {1, 1, 1}, {2, 0, 1});
  EXPECT_EQ(fixed, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(pair, {1, 1, 1}, fixed), 2);
  // The 2 x 2 example through SparseLdlt with AMD: no zero pivot.
  const std::vector<double> values = {0.0, 1.0, 2.0};
  SparseLdlt ldlt;
  ASSERT_TRUE(ldlt.analyse(2, {0, 1, 1}, {0, 0, 1}, {1, 0}, Ordering::kApproximateMinimumDegree));
  EXPECT_EQ(ldlt.order(), (std::vector<int>{1, 0}));
  const Inertia inertia = ldlt.factorize(values);
  EXPECT_EQ(inertia.zero, 0);
  EXPECT_EQ(inertia.negative, 1);
}

// Why one earlier neighbour is not enough: v, c1, c2, w with H = diag(2, 3) on (v, w) and
// constraints c1 = v, c2 = v + w. In the order v, c1, c2, w both constraints follow a neighbour,
// but after v and c1 the pivot of c2 is -1/2 - (-1/2) = 0 exactly. The fix-up keeps c2 back
// until w (a variable it can be matched to) is eliminated.
TEST(SparseLdltTest, FixUpMatchesEveryDelayedRowToItsOwnEarlierVariable) {
  // Nodes: v = 0, w = 1, c1 = 2, c2 = 3.
  const std::vector<int> rows = {0, 1, 2, 3, 3, 2, 3};
  const std::vector<int> cols = {0, 1, 0, 0, 1, 2, 3};
  const std::vector<double> values = {2.0, 3.0, 1.0, 1.0, 1.0, 0.0, 0.0};
  const std::vector<char> delayed = {0, 0, 1, 1};
  SymmetricGraph graph;
  ASSERT_TRUE(buildGraph(4, 7, rows.data(), cols.data(), 0, &graph));
  const std::vector<int> naive = {0, 2, 3, 1};
  EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(graph, delayed, naive), 0);
  EXPECT_EQ(delayedNodesWithoutAMatchedNeighbour(graph, delayed, naive), 1);
  const std::vector<int> fixed = delayNodesAfterANeighbour(graph, delayed, naive);
  EXPECT_EQ(fixed, (std::vector<int>{0, 2, 1, 3}));
  EXPECT_EQ(delayedNodesWithoutAMatchedNeighbour(graph, delayed, fixed), 0);
  // The numbers: in the naive order the third pivot is an exact zero; fixed, the inertia is
  // (2, 2, 0) as for any KKT matrix with a positive definite H and full-rank J.
  std::vector<double> permuted_pivots;
  for (const std::vector<int>& order : {naive, fixed}) {
    SymbolicFactor symbolic;
    ASSERT_TRUE(analyseSymbolic(4, 7, rows.data(), cols.data(), 0, order, &symbolic));
    std::vector<double> ax(symbolic.ai.size(), 0.0);
    for (std::size_t e = 0; e < values.size(); ++e) ax[symbolic.entry_slot[e]] += values[e];
    std::vector<double> lx(static_cast<std::size_t>(symbolic.factorNonzeros())), d(4), d_inverse(4),
        fwork(4);
    const Inertia inertia = factorize(
        4, symbolic.ap.data(), symbolic.ai.data(), ax.data(), symbolic.lp.data(),
        symbolic.li.data(), symbolic.row_start.data(), symbolic.row_column.data(),
        symbolic.row_slot.data(), 1e-12, lx.data(), d.data(), d_inverse.data(), fwork.data());
    if (order == naive) {
      EXPECT_EQ(d[2], 0.0);
      EXPECT_EQ(inertia.zero, 1);
    } else {
      EXPECT_EQ(inertia.zero, 0);
      EXPECT_EQ(inertia.positive, 2);
      EXPECT_EQ(inertia.negative, 2);
    }
  }
}

// The up-looking LDL^T as Davis writes it ("Direct Methods for Sparse Linear Systems", ch. 4,
// ldl_numeric): each row's pattern found by walking the elimination tree while it is
// eliminated. The factorisation with the patterns found once must give the same L and D to the
// last bit: the same operations in the same order.
void referenceUpLookingLdlt(int n, const SymbolicFactor& symbolic, const std::vector<double>& ax,
                            std::vector<double>* lx, std::vector<double>* d) {
  const std::vector<int>& ap = symbolic.ap;
  const std::vector<int>& ai = symbolic.ai;
  const std::vector<int>& lp = symbolic.lp;
  std::vector<int> li(static_cast<std::size_t>(symbolic.factorNonzeros()));
  std::vector<int> marked(n, 0), pattern(n), stack(n), next_slot(lp.begin(), lp.end() - 1);
  std::vector<double> y(n, 0.0), d_inverse(n);
  lx->assign(li.size(), 0.0);
  d->assign(n, 0.0);
  for (int k = 0; k < n; ++k) {
    double diagonal = 0.0;
    int pattern_size = 0;
    for (int p = ap[k]; p < ap[k + 1]; ++p) {
      const int i = ai[p];
      if (i == k) {
        diagonal += ax[p];
        continue;
      }
      y[i] += ax[p];
      if (marked[i]) continue;
      int depth = 0;
      for (int node = i; node != -1 && node < k && !marked[node]; node = symbolic.parent[node]) {
        marked[node] = 1;
        stack[depth++] = node;
      }
      while (depth > 0) pattern[pattern_size++] = stack[--depth];
    }
    for (int t = pattern_size - 1; t >= 0; --t) {
      const int c = pattern[t];
      const double y_c = y[c];
      const int end = next_slot[c];
      for (int p = lp[c]; p < end; ++p) y[li[p]] -= (*lx)[p] * y_c;
      const double l_kc = y_c * d_inverse[c];
      li[end] = k;
      (*lx)[end] = l_kc;
      diagonal -= y_c * l_kc;
      next_slot[c] = end + 1;
      y[c] = 0.0;
      marked[c] = 0;
    }
    (*d)[k] = diagonal;
    d_inverse[k] = diagonal != 0.0 ? 1.0 / diagonal : 0.0;
  }
  EXPECT_EQ(li, symbolic.li) << "the reference puts L's entries where the symbolic factor does";
}

TEST(SparseLdltTest, FactorisationIsTheUpLookingAlgorithmBitForBit) {
  for (const unsigned seed : {1u, 5u, 9u}) {
    const Triplets t = kkt(12, seed == 9u ? 0.0 : 0.05, 3, seed);
    for (const Ordering ordering :
         {Ordering::kMinimumDegree, Ordering::kApproximateMinimumDegree}) {
      SymmetricGraph graph;
      ASSERT_TRUE(buildGraph(t.n, static_cast<int>(t.rows.size()), t.rows.data(), t.cols.data(), 0,
                             &graph));
      const std::vector<int> order = eliminationOrder(graph, t.delayed, ordering);
      SymbolicFactor symbolic;
      ASSERT_TRUE(analyseSymbolic(t.n, static_cast<int>(t.rows.size()), t.rows.data(),
                                  t.cols.data(), 0, order, &symbolic));
      std::vector<double> ax(symbolic.ai.size(), 0.0);
      for (std::size_t e = 0; e < t.values.size(); ++e) ax[symbolic.entry_slot[e]] += t.values[e];
      std::vector<double> lx(static_cast<std::size_t>(symbolic.factorNonzeros())), d(t.n),
          d_inverse(t.n), fwork(t.n);
      const Inertia inertia = factorize(
          t.n, symbolic.ap.data(), symbolic.ai.data(), ax.data(), symbolic.lp.data(),
          symbolic.li.data(), symbolic.row_start.data(), symbolic.row_column.data(),
          symbolic.row_slot.data(), 1e-12, lx.data(), d.data(), d_inverse.data(), fwork.data());
      ASSERT_EQ(inertia.zero, 0) << "seed " << seed;
      std::vector<double> reference_lx, reference_d;
      referenceUpLookingLdlt(t.n, symbolic, ax, &reference_lx, &reference_d);
      EXPECT_EQ(lx, reference_lx) << "seed " << seed << ", " << toString(ordering);
      EXPECT_EQ(d, reference_d) << "seed " << seed << ", " << toString(ordering);
    }
  }
}

TEST(SparseLdltTest, RowPatternsAreTheFillOfLInAnOrderThatRespectsDependencies) {
  for (const unsigned seed : {3u, 11u}) {
    const Triplets t = kkt(8, seed == 3u ? 0.1 : 0.0, 2, seed);
    SymmetricGraph graph;
    ASSERT_TRUE(
        buildGraph(t.n, static_cast<int>(t.rows.size()), t.rows.data(), t.cols.data(), 0, &graph));
    const std::vector<int> order = eliminationOrder(graph, t.delayed, Ordering::kMinimumDegree);
    SymbolicFactor symbolic;
    ASSERT_TRUE(analyseSymbolic(t.n, static_cast<int>(t.rows.size()), t.rows.data(), t.cols.data(),
                                0, order, &symbolic));
    // The fill by elimination on the permuted pattern (dense, booleans).
    std::vector<int> position(t.n);
    for (int k = 0; k < t.n; ++k) position[order[k]] = k;
    std::vector<std::vector<char>> filled(t.n, std::vector<char>(t.n, 0));
    for (std::size_t e = 0; e < t.rows.size(); ++e) {
      const int i = position[t.rows[e]];
      const int j = position[t.cols[e]];
      filled[std::max(i, j)][std::min(i, j)] = 1;
    }
    for (int c = 0; c < t.n; ++c) {
      for (int i = c + 1; i < t.n; ++i) {
        if (!filled[i][c]) continue;
        for (int j = c + 1; j < i; ++j) {
          if (filled[j][c]) filled[i][j] = 1;
        }
      }
    }
    int expected_nonzeros = 0;
    for (int i = 0; i < t.n; ++i) {
      for (int c = 0; c < i; ++c) expected_nonzeros += filled[i][c];
    }
    ASSERT_EQ(symbolic.factorNonzeros(), expected_nonzeros);
    ASSERT_EQ(symbolic.row_start[t.n], expected_nonzeros);
    for (int k = 0; k < t.n; ++k) {
      std::vector<int> done;
      for (int q = symbolic.row_start[k]; q < symbolic.row_start[k + 1]; ++q) {
        const int c = symbolic.row_column[q];
        ASSERT_LT(c, k);
        EXPECT_TRUE(filled[k][c]) << "L(" << k << ", " << c << ") is not in the fill";
        EXPECT_EQ(std::find(done.begin(), done.end(), c), done.end())
            << "L(" << k << ", " << c << ") twice";
        ASSERT_GE(symbolic.row_slot[q], symbolic.lp[c]);
        ASSERT_LT(symbolic.row_slot[q], symbolic.lp[c + 1]);
        EXPECT_EQ(symbolic.li[symbolic.row_slot[q]], k);
        // L(k, c) needs every L(k, c') with L(c, c') != 0 first.
        for (int c2 = 0; c2 < c; ++c2) {
          if (filled[c][c2] && filled[k][c2]) {
            EXPECT_NE(std::find(done.begin(), done.end(), c2), done.end())
                << "row " << k << ": column " << c << " before " << c2;
          }
        }
        done.push_back(c);
      }
    }
    for (int c = 0; c < t.n; ++c) {
      EXPECT_TRUE(std::adjacent_find(symbolic.li.begin() + symbolic.lp[c],
                                     symbolic.li.begin() + symbolic.lp[c + 1],
                                     std::greater_equal<int>()) ==
                  symbolic.li.begin() + symbolic.lp[c + 1])
          << "column " << c << "'s rows are not strictly increasing";
    }
  }
}

TEST(SparseLdltTest, OrderingNamesRoundTrip) {
  for (const Ordering o : {Ordering::kMinimumDegree, Ordering::kApproximateMinimumDegree}) {
    Ordering parsed{};
    ASSERT_TRUE(parseOrdering(toString(o), &parsed));
    EXPECT_EQ(parsed, o);
  }
  Ordering parsed{};
  EXPECT_FALSE(parseOrdering("metis", &parsed));
}

// |L||D||L^T| for [a b; b c] eliminated in the given order is [|a| |b|; |b| b^2/|a| + |c - b^2/a|].
TEST(SparseLdltTest, AbsoluteFactorProductOfATwoByTwo) {
  const double a = -2.0, b = 3.0, c = 1.0;
  SparseLdlt ldlt;
  ASSERT_TRUE(ldlt.analyse(2, {0, 1, 1}, {0, 0, 1}, {0, 0}));
  ASSERT_EQ(ldlt.order(), (std::vector<int>{0, 1}));
  ASSERT_EQ(ldlt.factorize({a, b, c}).zero, 0);
  const std::vector<double> first = ldlt.absoluteFactorProduct({1.0, 0.0});
  const std::vector<double> second = ldlt.absoluteFactorProduct({0.0, 1.0});
  EXPECT_DOUBLE_EQ(first[0], 2.0);
  EXPECT_DOUBLE_EQ(first[1], 3.0);
  EXPECT_DOUBLE_EQ(second[0], 3.0);
  EXPECT_DOUBLE_EQ(second[1], 4.5 + 5.5);
}

}  // namespace
}  // namespace dnmpc::linsolve
