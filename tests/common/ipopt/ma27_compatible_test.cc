// Our LDL^T behind MA27's calling convention, driven the way Ipopt's MA27 interface drives it
// (analyse, size the arrays from INFO(5)/INFO(6), factorise, read INFO(15), solve in place), and
// Ipopt with it against Ipopt with MUMPS on the same NMPC problems.
#include "common/ipopt/ma27_compatible.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "common/ipopt/ipopt_solver.h"
#include "common/linsolve/matrix_market.h"
#include "common/linsolve/sparse_ldlt.h"
#include "common/nmpc/local_controller.h"
#include "tests/support/captured_kkt.h"
#include "tests/support/straight_line.h"

namespace dnmpc {
namespace {

using testing::straightLineConfig;
using testing::straightLineGoal;

// [H J^T; J 0] with H = diag(4, 3, -1) + couplings and J = [1 1 0; 0 1 1], given as 1-based
// lower-triangle triplets with one entry split in two (Ipopt's triplets may repeat).
struct Kkt {
  int n = 5;
  std::vector<int> irn = {1, 2, 2, 3, 3, 4, 4, 5, 5, 1, 4, 5};
  std::vector<int> icn = {1, 1, 2, 2, 3, 1, 2, 2, 3, 1, 4, 5};
  std::vector<double> values = {2.0, 0.5, 3.0, 0.2, -1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 0.0, 0.0};
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t e = 0; e < irn.size(); ++e) {
      a(irn[e] - 1, icn[e] - 1) += values[e];
      if (irn[e] != icn[e]) a(icn[e] - 1, irn[e] - 1) += values[e];
    }
    return a;
  }
};

struct Ma27Run {
  int icntl[30];
  double cntl[5];
  int info[20];
  std::vector<int> ikeep, iw;
  std::vector<double> a;
  int nsteps = 0, maxfrt = 0;
};

void analyse(const Kkt& k, Ma27Run* run) {
  ma27::initialise(run->icntl, run->cntl);
  run->cntl[0] = 1e-12;
  int n = k.n, nz = static_cast<int>(k.irn.size()), iflag = 0;
  run->ikeep.assign(3 * n, 0);
  std::vector<int> iw(2 * (2 * nz + 3 * n + 1)), iw1(2 * n);
  int liw = static_cast<int>(iw.size());
  double ops = 0.0;
  ma27::analyse(&n, &nz, k.irn.data(), k.icn.data(), iw.data(), &liw, run->ikeep.data(),
                iw1.data(), &run->nsteps, &iflag, run->icntl, run->cntl, run->info, &ops);
}

int factorize(const Kkt& k, Ma27Run* run) {
  int n = k.n, nz = static_cast<int>(k.irn.size());
  std::copy(k.values.begin(), k.values.end(), run->a.begin());
  int la = static_cast<int>(run->a.size()), liw = static_cast<int>(run->iw.size());
  std::vector<int> iw1(2 * n);
  ma27::factorize(&n, &nz, k.irn.data(), k.icn.data(), run->a.data(), &la, run->iw.data(), &liw,
                  run->ikeep.data(), &run->nsteps, &run->maxfrt, iw1.data(), run->icntl,
                  run->cntl, run->info);
  return run->info[0];
}

TEST(Ma27CompatibleTest, FactorisesWithInertiaAndSolvesLikeIpoptUsesIt) {
  const Kkt kkt;
  Ma27Run run;
  analyse(kkt, &run);
  ASSERT_EQ(run.info[0], 0);
  ASSERT_GT(run.info[4], 0);
  ASSERT_GT(run.info[5], 0);
  run.a.assign(5 * run.info[4], 0.0);  // Ipopt's default la_init_factor / liw_init_factor: 5
  run.iw.assign(5 * run.info[5], 0);
  ASSERT_EQ(factorize(kkt, &run), 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(kkt.dense());
  EXPECT_EQ(run.info[14], (eigen.eigenvalues().array() < 0.0).count());
  EXPECT_EQ(run.maxfrt, kkt.n);
  // Two right-hand sides in a row on the same factor.
  for (int r = 0; r < 2; ++r) {
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kkt.n, 1.0 + r, 5.0 - r);
    Eigen::VectorXd x = b;
    std::vector<double> w(run.maxfrt);
    std::vector<int> iw1(run.nsteps);
    int n = kkt.n, la = static_cast<int>(run.a.size()), liw = static_cast<int>(run.iw.size());
    ma27::solve(&n, run.a.data(), &la, run.iw.data(), &liw, w.data(), &run.maxfrt, x.data(),
                iw1.data(), &run.nsteps, run.icntl, run.cntl);
    EXPECT_LT((kkt.dense() * x - b).norm(), 1e-12 * b.norm());
  }
}

TEST(Ma27CompatibleTest, AsksForMoreMemoryAndReportsSingularity) {
  Kkt kkt;
  Ma27Run run;
  analyse(kkt, &run);
  run.a.assign(kkt.irn.size(), 0.0);  // room for the values only
  run.iw.assign(5 * run.info[5], 0);
  EXPECT_EQ(factorize(kkt, &run), -4);
  const int needed = run.info[1];
  EXPECT_GT(needed, static_cast<int>(kkt.irn.size()));
  run.a.assign(needed, 0.0);
  run.iw.assign(8, 0);  // too small for the structure
  EXPECT_EQ(factorize(kkt, &run), -3);
  run.iw.assign(run.info[1], 0);
  EXPECT_EQ(factorize(kkt, &run), 0);
  // Make the matrix singular: the third variable and its constraint row vanish.
  for (std::size_t e = 0; e < kkt.irn.size(); ++e) {
    if (kkt.irn[e] == 3 || kkt.icn[e] == 3 || kkt.irn[e] == 5) kkt.values[e] = 0.0;
  }
  EXPECT_EQ(factorize(kkt, &run), 3);
  EXPECT_LT(run.info[1], kkt.n) << "the rank";
  // An index out of range is refused, not read: in either array, at either end of the int range,
  // with the structure of the factorisation before in IW (the short path) and with a fresh IW.
  const std::vector<int> kept_iw = run.iw;
  for (const bool fresh : {false, true}) {
    for (const int bad :
         {kkt.n + 1, 0, -1, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()}) {
      for (const bool in_rows : {true, false}) {
        Kkt broken = kkt;
        (in_rows ? broken.irn : broken.icn)[2] = bad;
        run.iw = kept_iw;
        if (fresh) std::fill(run.iw.begin(), run.iw.end(), 0);
        EXPECT_EQ(factorize(broken, &run), 1) << "index " << bad << (fresh ? ", fresh IW" : "");
      }
    }
  }
  run.iw = kept_iw;
  EXPECT_EQ(factorize(kkt, &run), 3) << "the unbroken matrix still factorises (singular)";
}

// Solves with the factor in run and returns the residual norm against the dense matrix.
double residualAfterSolve(const Kkt& kkt, Ma27Run* run) {
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kkt.n, 1.0, 2.0);
  Eigen::VectorXd x = b;
  std::vector<double> w(run->maxfrt);
  std::vector<int> iw1(std::max(run->nsteps, 1));
  int n = kkt.n, la = static_cast<int>(run->a.size()), liw = static_cast<int>(run->iw.size());
  ma27::solve(&n, run->a.data(), &la, run->iw.data(), &liw, w.data(), &run->maxfrt, x.data(),
              iw1.data(), &run->nsteps, run->icntl, run->cntl);
  return (kkt.dense() * x - b).norm();
}

TEST(Ma27CompatibleTest, StructureLeftInReusedMemoryByAnotherAnalysisIsNotTrusted) {
  // Paths 1-2-3 and 1-3-2 have the same size, entry count and elimination order (1, 2, 3) but
  // different patterns. Ipopt's arrays are fresh after each analysis, and freed memory may
  // still hold the first solver's IW: the second factorisation must not reuse that structure.
  Kkt first;
  first.n = 3;
  first.irn = {1, 2, 3, 2, 3};
  first.icn = {1, 2, 3, 1, 2};
  first.values = {4.0, 5.0, 6.0, 1.0, 2.0};
  Kkt second = first;
  second.irn = {1, 2, 3, 3, 3};
  second.icn = {1, 2, 3, 1, 2};
  second.values = {4.0, 5.0, 6.0, 3.0, -1.0};
  Ma27Run a;
  analyse(first, &a);
  a.a.assign(5 * a.info[4], 0.0);
  a.iw.assign(5 * a.info[5], 0);
  ASSERT_EQ(factorize(first, &a), 0);
  EXPECT_LT(residualAfterSolve(first, &a), 1e-12);
  Ma27Run b;
  analyse(second, &b);
  ASSERT_EQ(std::vector<int>(b.ikeep.begin(), b.ikeep.begin() + 3),
            std::vector<int>(a.ikeep.begin(), a.ikeep.begin() + 3))
      << "the premise: both patterns get the same order";
  b.a.assign(a.a.size(), 0.0);
  b.iw = a.iw;  // stale content: the first solver's structure, magic number and checksum
  ASSERT_EQ(factorize(second, &b), 0);
  EXPECT_LT(residualAfterSolve(second, &b), 1e-12);
}

TEST(Ma27CompatibleTest, IpoptWithOurLdltMatchesIpoptWithMumps) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  IpoptSettings ldlt;
  ldlt.linear_solver = "ldlt";
  IpoptSettings mumps;
  mumps.linear_solver = "mumps";
  LocalController with_ldlt(model, straightLineConfig(), std::make_unique<IpoptSolver>(ldlt));
  LocalController with_mumps(model, straightLineConfig(), std::make_unique<IpoptSolver>(mumps));
  State x = State::Zero();
  x(kVx) = 3.0;
  x(kY) = 2.0;
  x(kTheta) = 0.3;
  for (int step = 0; step < 30; ++step) {
    const StateSamples goal = straightLineGoal(step);
    const ControlStep a = with_ldlt.step(x, goal, {});
    const ControlStep b = with_mumps.step(x, goal, {});
    ASSERT_TRUE(isConverged(a.solve.status)) << a.solve.message << " at step " << step;
    ASSERT_TRUE(isConverged(b.solve.status)) << b.solve.message << " at step " << step;
    // Two solutions to tol = 1e-6 differ by ~1e-4 N here (inputs of several N).
    EXPECT_LT((a.applied_input - b.applied_input).cwiseAbs().maxCoeff(), 1e-3) << "step " << step;
    // Both stop at tol = 1e-6 on the optimality error: the objectives agree to about that.
    EXPECT_NEAR(a.solve.objective, b.solve.objective, 1e-5 * (1.0 + std::abs(b.solve.objective)));
    x = model.step(x, a.applied_input);
  }
}

// The agents' solver (makeIpoptSolver): an LDL^T solve that fails is solved again with MUMPS.
// A zero-pivot tolerance of 0.999 declares nearly every pivot zero, so our factorisation reports
// the KKT matrices singular and Ipopt gives up; the retry with MUMPS converges from the same
// start, and the count says so.
TEST(Ma27CompatibleTest, ASolveTheLdltFailsIsRetriedWithMumps) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  IpoptSettings broken;
  broken.linear_solver = "ldlt";
  broken.zero_pivot_tolerance = 0.999;
  IpoptSettings alone = broken;
  alone.retry_with_mumps = false;
  LocalController retrying(model, straightLineConfig(), makeIpoptSolver(broken));
  LocalController without(model, straightLineConfig(), makeIpoptSolver(alone));
  State x = State::Zero();
  x(kVx) = 3.0;
  x(kY) = 2.0;
  const StateSamples goal = straightLineGoal();
  const ControlStep failed = without.step(x, goal, {});
  ASSERT_FALSE(isConverged(failed.solve.status)) << "the premise: " << failed.solve.message;
  EXPECT_EQ(failed.solve.retries, 0);
  EXPECT_NE(failed.fallback, FallbackReason::kNone);
  const ControlStep out = retrying.step(x, goal, {});
  EXPECT_EQ(out.solve.retries, 1);
  EXPECT_TRUE(isConverged(out.solve.status)) << out.solve.message;
  EXPECT_EQ(out.fallback, FallbackReason::kNone);
  EXPECT_GE(out.solve.iterations, failed.solve.iterations);  // the failed solve counts too
}

// The KKT matrices captured from paper_weak (tests/data/kkt) through the four entry points,
// with both orders: MA27's INFO(15) is the inertia Ipopt wanted, and the solution is the one
// SparseLdlt computes with the same order (the same kernels on Ipopt's arrays: bit for bit).
// The observer sees the factorisation (what `dnmpc-bench kkt-capture` records).
TEST(Ma27CompatibleTest, CapturedKktMatricesThroughTheEntryPoints) {
  const std::vector<std::filesystem::path> files = dnmpc::testing::capturedKktMatrices();
  ASSERT_GE(files.size(), 3u) << "tests/data/kkt (run with DNMPC_SOURCE_DIR set)";
  const Ma27CompatibleHooksReset reset;  // also when an assertion returns early
  int observed = 0, observed_negative = -1;
  setKktObserver([&](const KktFactorisation& f) {
    ++observed;
    observed_negative = f.negative;
  });
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    std::ifstream stream(path);
    linsolve::SymmetricMatrixFile m;
    std::string error;
    ASSERT_TRUE(linsolve::readMatrixMarket(stream, &m, &error)) << error;
    const int expected = std::stoi(m.info.at("expected_negative_eigenvalues"));
    Kkt kkt;
    kkt.n = m.n;
    kkt.irn.clear();
    kkt.icn.clear();
    for (std::size_t e = 0; e < m.rows.size(); ++e) {
      kkt.irn.push_back(m.rows[e] + 1);
      kkt.icn.push_back(m.cols[e] + 1);
    }
    kkt.values = m.values;
    std::vector<char> delayed(static_cast<std::size_t>(m.n), 1);
    for (std::size_t e = 0; e < m.rows.size(); ++e) {
      if (m.rows[e] == m.cols[e] && m.values[e] != 0.0) delayed[m.rows[e]] = 0;
    }
    for (const linsolve::Ordering ordering : {linsolve::Ordering::kMinimumDegree,
                                              linsolve::Ordering::kApproximateMinimumDegree}) {
      SCOPED_TRACE(linsolve::toString(ordering));
      setMa27CompatibleOrdering(ordering);
      Ma27Run run;
      analyse(kkt, &run);
      ASSERT_EQ(run.info[0], 0);
      run.a.assign(run.info[4], 0.0);
      run.iw.assign(run.info[5], 0);
      const int before = observed;
      ASSERT_EQ(factorize(kkt, &run), 0);
      EXPECT_EQ(run.info[14], expected);
      EXPECT_EQ(observed, before + 1);
      EXPECT_EQ(observed_negative, expected);
      linsolve::SparseLdlt reference;
      ASSERT_TRUE(reference.analyse(m.n, m.rows, m.cols, delayed, ordering));
      ASSERT_EQ(reference.factorize(m.values, run.cntl[0]).negative, expected);
      Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 1.0);
      Eigen::VectorXd x = b;
      std::vector<double> w(run.maxfrt);
      std::vector<int> iw1(std::max(run.nsteps, 1));
      int n = m.n, la = static_cast<int>(run.a.size()), liw = static_cast<int>(run.iw.size());
      ma27::solve(&n, run.a.data(), &la, run.iw.data(), &liw, w.data(), &run.maxfrt, x.data(),
                  iw1.data(), &run.nsteps, run.icntl, run.cntl);
      const std::vector<double> x_reference =
          reference.solve(std::vector<double>(b.data(), b.data() + m.n));
      EXPECT_EQ(std::vector<double>(x.data(), x.data() + m.n), x_reference);
    }
  }
}

// What kkt-capture relies on: Ipopt's intermediate callback comes once per iteration, from 0,
// with a non-increasing mu (monotone strategy), and the last factorisation before each callback
// has the inertia Ipopt wants: as many negative eigenvalues as the NLP has constraints.
TEST(Ma27CompatibleTest, IterationCallbackTagsTheFactorisationsWithTheirMu) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  struct Seen {
    int iteration;
    double mu;
    int constraints;
    int last_negative;  // -1: no factorisation since the previous callback
  };
  std::vector<Seen> seen;
  int last_negative = -1;
  const Ma27CompatibleHooksReset reset;
  setKktObserver([&](const KktFactorisation& f) { last_negative = f.zero == 0 ? f.negative : -2; });
  IpoptSettings settings;
  settings.on_iteration = [&](const IpoptIteration& it) {
    seen.push_back({it.iteration, it.mu, it.constraints, last_negative});
    last_negative = -1;
  };
  LocalController controller(model, straightLineConfig(), std::make_unique<IpoptSolver>(settings));
  State x = State::Zero();
  x(kVx) = 3.0;
  x(kY) = 2.0;
  x(kTheta) = 0.3;
  const StateSamples goal = straightLineGoal();
  const ControlStep out = controller.step(x, goal, {});
  ASSERT_TRUE(isConverged(out.solve.status)) << out.solve.message;
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(seen.front().iteration, 0);
  EXPECT_EQ(static_cast<int>(seen.size()), out.solve.iterations + 1);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].iteration, static_cast<int>(i));
    EXPECT_LE(seen[i].mu, seen[i - 1].mu);
    EXPECT_GT(seen[i].constraints, 0);
    EXPECT_EQ(seen[i].last_negative, seen[i].constraints) << "iteration " << i;
  }
}

}  // namespace
}  // namespace dnmpc
