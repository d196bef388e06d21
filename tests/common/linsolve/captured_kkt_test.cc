// The sparse LDL^T on KKT matrices that Ipopt handed to it in real NMPC solves of the paper
// scenario at small barrier parameter (tests/data/kkt, written by `dnmpc-bench kkt-capture`;
// tests/data/kkt/README.md says how), with both elimination orders:
//   - it factorises them without a zero pivot;
//   - its inertia is the one Ipopt wanted (negative eigenvalues = constraints) and the one of
//     the dense eigenvalues, when no eigenvalue is within the dense solver's error of zero;
//   - the residual of every solve is within the backward-error bound of LDL^T without
//     pivoting (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., thm. 9.4 with
//     U = D L^T): the computed x solves (A + dA) x = b with |dA| <= gamma_3n |L||D||L^T|, so
//     |b - A x| <= gamma_3n (|L||D||L^T|) |x| componentwise, gamma_k = k u / (1 - k u). The
//     bound is the theorem's, from the computed factors, not fitted to a run; it does not
//     involve the condition number (which bounds the error in x, not the residual). The
//     residual is computed in long double, so its own rounding is negligible beside the bound.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/linsolve/matrix_market.h"
#include "common/linsolve/sparse_ldlt.h"
#include "tests/support/captured_kkt.h"

namespace dnmpc::linsolve {
namespace {

using dnmpc::testing::capturedKktMatrices;

SymmetricMatrixFile load(const std::filesystem::path& path) {
  std::ifstream stream(path);
  SymmetricMatrixFile m;
  std::string error;
  EXPECT_TRUE(readMatrixMarket(stream, &m, &error)) << path << ": " << error;
  return m;
}

Eigen::MatrixXd dense(const SymmetricMatrixFile& m) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m.n, m.n);
  for (std::size_t e = 0; e < m.values.size(); ++e) {
    a(m.rows[e], m.cols[e]) += m.values[e];
    if (m.rows[e] != m.cols[e]) a(m.cols[e], m.rows[e]) += m.values[e];
  }
  return a;
}

// Rows with a zero diagonal, delayed as common/ipopt/ma27_compatible.cc delays them.
std::vector<char> zeroDiagonalRows(const SymmetricMatrixFile& m) {
  std::vector<double> diagonal(static_cast<std::size_t>(m.n), 0.0);
  for (std::size_t e = 0; e < m.values.size(); ++e) {
    if (m.rows[e] == m.cols[e]) diagonal[m.rows[e]] += m.values[e];
  }
  std::vector<char> delayed(static_cast<std::size_t>(m.n));
  for (int i = 0; i < m.n; ++i) delayed[i] = diagonal[i] == 0.0;
  return delayed;
}

TEST(CapturedKktTest, TheCapturedMatricesAreThere) {
  const auto files = capturedKktMatrices();
  ASSERT_GE(files.size(), 3u) << "tests/data/kkt (run with DNMPC_SOURCE_DIR set)";
  for (const auto& path : files) {
    const SymmetricMatrixFile m = load(path);
    EXPECT_GT(m.n, 0) << path;
    ASSERT_EQ(m.info.count("mu"), 1u) << path;
    ASSERT_EQ(m.info.count("expected_negative_eigenvalues"), 1u) << path;
    EXPECT_LE(std::stod(m.info.at("mu")), 1e-6) << path << ": captured at small mu";
  }
}

TEST(CapturedKktTest, FactorisesWithTheExpectedInertiaAndABackwardStableSolve) {
  const double u = std::numeric_limits<double>::epsilon() / 2.0;
  int dense_checked = 0;  // matrices whose dense inertia is reliable enough to compare with
  for (const auto& path : capturedKktMatrices()) {
    SCOPED_TRACE(path.filename().string());
    const SymmetricMatrixFile m = load(path);
    const Eigen::MatrixXd a = dense(m);
    const int expected = std::stoi(m.info.at("expected_negative_eigenvalues"));
    // Eigenvalues of A + E with ||E||_2 <= p(n) u ||A||_2 (a backward-stable dense solver;
    // p(n) = n taken generously): their signs are A's when |lambda| exceeds that (Weyl).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(a, Eigen::EigenvaluesOnly);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    const Eigen::VectorXd lambda = eigen.eigenvalues();
    const double norm2 = lambda.cwiseAbs().maxCoeff();
    const double smallest = lambda.cwiseAbs().minCoeff();
    const double eigen_error = m.n * u * norm2;
    const int dense_negative = static_cast<int>((lambda.array() < 0.0).count());
    std::cout << "  " << path.filename().string() << ": n " << m.n << ", mu " << m.info.at("mu")
              << ", |lambda| in [" << smallest << ", " << norm2 << "], cond_2 " << norm2 / smallest
              << ", negative " << dense_negative << "\n";
    if (smallest > eigen_error) {
      EXPECT_EQ(dense_negative, expected) << "Ipopt's accepted matrix has the wanted inertia";
      ++dense_checked;
    }
    const std::vector<char> delayed = zeroDiagonalRows(m);
    for (const Ordering ordering :
         {Ordering::kMinimumDegree, Ordering::kApproximateMinimumDegree}) {
      SCOPED_TRACE(toString(ordering));
      SparseLdlt ldlt;
      ASSERT_TRUE(ldlt.analyse(m.n, m.rows, m.cols, delayed, ordering));
      const Inertia inertia = ldlt.factorize(m.values, 1e-12);  // IpoptSettings' tolerance
      ASSERT_EQ(inertia.zero, 0);
      EXPECT_EQ(inertia.negative, expected);
      EXPECT_EQ(inertia.positive, m.n - expected);
      if (smallest > eigen_error) {
        EXPECT_EQ(inertia.negative, dense_negative);
      }
      // gamma_{3n + 4}: the theorem's 3n, and a few roundings more because the kernels multiply
      // by a rounded 1 / d_k instead of dividing (one in the factor, one in the solve per term).
      const double k_roundings = 3.0 * m.n + 4.0;
      const double gamma = k_roundings * u / (1.0 - k_roundings * u);
      std::mt19937 random(2024);
      std::normal_distribution<double> normal;
      for (int rhs = 0; rhs < 3; ++rhs) {
        std::vector<double> b(static_cast<std::size_t>(m.n));
        for (double& v : b) v = normal(random);
        const std::vector<double> x = ldlt.solve(b);
        std::vector<long double> residual(b.begin(), b.end());
        for (std::size_t e = 0; e < m.values.size(); ++e) {
          const int i = m.rows[e], j = m.cols[e];
          residual[i] -= static_cast<long double>(m.values[e]) * x[j];
          if (i != j) residual[j] -= static_cast<long double>(m.values[e]) * x[i];
        }
        const std::vector<double> bound = ldlt.absoluteFactorProduct(x);
        double worst = 0.0;  // max_i |r_i| / (gamma (|L||D||L^T||x|)_i)
        double r_max = 0.0, x_max = 0.0;
        for (int i = 0; i < m.n; ++i) {
          const double r = static_cast<double>(std::abs(residual[i]));
          ASSERT_TRUE(std::isfinite(x[i]));
          EXPECT_LE(r, gamma * bound[i]) << "row " << i;
          if (bound[i] > 0.0) worst = std::max(worst, r / (gamma * bound[i]));
          r_max = std::max(r_max, r);
          x_max = std::max(x_max, std::abs(x[i]));
        }
        if (rhs == 0) {
          std::cout << "    " << toString(ordering) << ": nnz(L) " << ldlt.factorNonzeros()
                    << ", relative residual "
                    << r_max / (a.cwiseAbs().rowwise().sum().maxCoeff() * x_max)
                    << ", residual / bound at most " << worst << "\n";
        }
      }
    }
  }
  EXPECT_GE(dense_checked, 1) << "no captured matrix was compared with its dense inertia";
}

// The captured matrices carry Ipopt's Jacobian regularisation (-delta_c = -1e-8 mu^(1/4) on
// the constraint rows: Ipopt had found a singular factor earlier in the run). Without it
// (delta_c = 0, as Ipopt starts) the constraint rows have a zero diagonal, and the order must
// keep them back. With the same values otherwise, the AMD order (with the matching fix-up)
// must satisfy its condition, factorise without a zero pivot and give the inertia of the dense
// eigenvalues where those are reliable; the hand-written order is measured alongside.
TEST(CapturedKktTest, WithoutDeltaCTheZeroDiagonalRowsAreKeptBack) {
  const double u = std::numeric_limits<double>::epsilon() / 2.0;
  for (const auto& path : capturedKktMatrices()) {
    SCOPED_TRACE(path.filename().string());
    SymmetricMatrixFile m = load(path);
    const int constraints = std::stoi(m.info.at("expected_negative_eigenvalues"));
    for (std::size_t e = 0; e < m.values.size(); ++e) {
      // Ipopt's KKT rows: variables, slacks, then the constraints.
      if (m.rows[e] == m.cols[e] && m.rows[e] >= m.n - constraints) {
        ASSERT_LT(m.values[e], 0.0) << "the premise: -delta_c on row " << m.rows[e];
        m.values[e] = 0.0;
      }
    }
    const std::vector<char> delayed = zeroDiagonalRows(m);
    ASSERT_EQ(std::count(delayed.begin(), delayed.end(), 1), constraints);
    SymmetricGraph graph;
    ASSERT_TRUE(
        buildGraph(m.n, static_cast<int>(m.rows.size()), m.rows.data(), m.cols.data(), 0, &graph));
    const std::vector<int> amd = approximateMinimumDegreeOrder(graph, delayed);
    EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(graph, delayed, amd), 0);
    EXPECT_EQ(delayedNodesWithoutAMatchedNeighbour(graph, delayed, amd), 0);
    const std::vector<int> md = minimumDegreeOrder(graph, delayed);
    EXPECT_EQ(delayedNodesWithoutAnEarlierNeighbour(graph, delayed, md), 0);
    // The hand-written order keeps only the weaker rule (one neighbour before): measured, it
    // leaves 4 constraint rows of these matrices without a variable of their own, which then
    // come out as zero pivots (a rank deficiency Ipopt answers with delta_c > 0). Reported,
    // not asserted, since that order is what it is.
    std::cout << "  " << path.filename().string() << " with delta_c = 0: md leaves "
              << delayedNodesWithoutAMatchedNeighbour(graph, delayed, md)
              << " constraint rows without a matched variable\n";
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(dense(m), Eigen::EigenvaluesOnly);
    const Eigen::VectorXd lambda = eigen.eigenvalues();
    const bool signs_reliable =
        lambda.cwiseAbs().minCoeff() > m.n * u * lambda.cwiseAbs().maxCoeff();
    const int dense_negative = static_cast<int>((lambda.array() < 0.0).count());
    for (const Ordering ordering :
         {Ordering::kMinimumDegree, Ordering::kApproximateMinimumDegree}) {
      SCOPED_TRACE(toString(ordering));
      SparseLdlt ldlt;
      ASSERT_TRUE(ldlt.analyse(m.n, m.rows, m.cols, delayed, ordering));
      const Inertia inertia = ldlt.factorize(m.values, 1e-12);
      std::cout << "    " << toString(ordering) << ": inertia (" << inertia.positive << ", "
                << inertia.negative << ", " << inertia.zero << "), dense negative "
                << dense_negative << (signs_reliable ? "" : " (unreliable)") << "\n";
      if (signs_reliable && ordering == Ordering::kApproximateMinimumDegree) {
        EXPECT_EQ(inertia.zero, 0);
        EXPECT_EQ(inertia.negative, dense_negative);
      }
    }
  }
}

}  // namespace
}  // namespace dnmpc::linsolve
