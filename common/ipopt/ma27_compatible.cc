#include "common/ipopt/ma27_compatible.h"

#include <HSLLoader.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <list>
#include <mutex>
#include <utility>
#include <vector>

#include "common/linsolve/sparse_ldlt.h"

namespace dnmpc {
namespace {

// MA27's INFO entries that Ipopt reads (0-based here).
constexpr int kFlag = 0;         // 0 ok, 3 rank deficient, < 0 error
constexpr int kError = 1;        // rank when kFlag == 3; required size when -3 / -4
constexpr int kRealsNeeded = 4;  // recommended LA after the analysis
constexpr int kIntsNeeded = 5;   // recommended LIW after the analysis
constexpr int kRealsUsed = 8;
constexpr int kIntsUsed = 9;
constexpr int kNegativeEigenvalues = 14;
constexpr int kInfoSize = 20;

constexpr int kMagic = 0x4c444c54;  // "LDLT": marks IKEEP / IW contents written by us
constexpr int kHeader = 8;  // IW: magic, n, nz, nnz(A), nnz(L), order checksum, analysis id, 0
// CNTL(1), MA27's pivot tolerance, is our zero-pivot test: a pivot that keeps less than CNTL(1) of
// the terms it is computed from counts as a zero eigenvalue (a rank deficiency for Ipopt, which
// then perturbs the matrix). Ipopt sets it from `ma27_pivtol` and raises it towards
// `ma27_pivtolmax` when its solutions are inaccurate.
double zeroPivotTolerance(const double* cntl) {
  const double value = cntl[0];
  return std::isfinite(value) ? std::clamp(value, 1e-16, 0.5) : 1e-8;
}

// IKEEP (3n ints, kept by Ipopt across factorisations): the elimination order, then the rows
// that the order delays until a neighbour is gone, then the magic number, (n >= 2) the id of
// the analysis and (n >= 3) the order's checksum. IW and A are fresh arrays from Ipopt after every
// analysis and after every request for more memory; freed memory can still hold an earlier solver's
// structure, so the structure in IW is trusted only when it carries this analysis' id (and the
// current order's checksum).
int* keptOrder(int* ikeep) { return ikeep; }
const int* keptOrder(const int* ikeep) { return ikeep; }
int* keptDelayed(int* ikeep, int n) { return ikeep + n; }
const int* keptDelayed(const int* ikeep, int n) { return ikeep + n; }
int& keptMagic(int* ikeep, int n) { return ikeep[2 * n]; }
int keptAnalysisId(const int* ikeep, int n) { return n >= 2 ? ikeep[2 * n + 1] : 0; }

// Unique (per process) ids of analyses, never 0.
int nextAnalysisId() {
  static std::atomic<int> counter{0};
  int id = 0;
  while (id == 0) id = (counter.fetch_add(1, std::memory_order_relaxed) + 1) & 0x7fffffff;
  return id;
}

int checksum(const int* order, int n) {
  std::uint32_t sum = 2166136261u;
  for (int k = 0; k < n; ++k) sum = (sum ^ static_cast<std::uint32_t>(order[k])) * 16777619u;
  return static_cast<int>(sum & 0x7fffffffu);
}

// The order's checksum, kept in IKEEP after the analysis id (n >= 3) so that a factorisation
// need not walk the order again; computed for smaller n.
void keepChecksum(int* ikeep, int n) {
  if (n >= 3) ikeep[2 * n + 2] = checksum(keptOrder(ikeep), n);
}
int keptChecksum(const int* ikeep, int n) { return n >= 3 ? ikeep[2 * n + 2] : checksum(ikeep, n); }

// Offsets of the arrays in IW and A for given sizes.
struct Layout {
  std::int64_t n, nz, nnz_a, nnz_l;
  // IW
  std::int64_t order() const { return kHeader; }
  std::int64_t ap() const { return order() + n; }
  std::int64_t ai() const { return ap() + n + 1; }
  std::int64_t slot() const { return ai() + nnz_a; }
  std::int64_t lp() const { return slot() + nz; }
  std::int64_t li() const { return lp() + n + 1; }
  std::int64_t row_start() const { return li() + nnz_l; }
  std::int64_t row_column() const { return row_start() + n + 1; }
  std::int64_t row_slot() const { return row_column() + nnz_l; }
  std::int64_t ints() const { return row_slot() + nnz_l; }
  // A: the caller's values first
  std::int64_t ax() const { return nz; }
  std::int64_t lx() const { return ax() + nnz_a; }
  std::int64_t d() const { return lx() + nnz_l; }
  std::int64_t d_inverse() const { return d() + n; }
  std::int64_t fwork() const { return d_inverse() + n; }
  std::int64_t reals() const { return fwork() + n; }
};

int clampToInt(std::int64_t value) {
  return static_cast<int>(std::min<std::int64_t>(value, 0x7fffffff));
}

std::atomic<int> g_ordering{static_cast<int>(linsolve::Ordering::kMinimumDegree)};

std::function<void(const KktFactorisation&)>& kktObserver() {
  static std::function<void(const KktFactorisation&)> observer;
  return observer;
}

// Ipopt builds a new linear solver for every solve, and an NMPC agent solves the same sparsity
// pattern over and over: the orders of the most recent patterns are kept (process-wide, exact
// comparison of the pattern, so a hit is the order the computation would give).
class OrderCache {
 public:
  // The order for the pattern and delayed rows; false on an index out of range.
  bool find(int n, int nz, const int* irn, const int* icn, const std::vector<char>& delayed,
            linsolve::Ordering ordering, std::vector<int>* order) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->n == n && it->ordering == ordering && static_cast<int>(it->irn.size()) == nz &&
          it->delayed == delayed &&
          std::equal(it->irn.begin(), it->irn.end(), irn) &&
          std::equal(it->icn.begin(), it->icn.end(), icn)) {
        *order = it->order;
        if (it != entries_.begin()) entries_.splice(entries_.begin(), entries_, it);
        return true;
      }
    }
    linsolve::SymmetricGraph graph;
    if (!linsolve::buildGraph(n, nz, irn, icn, 1, &graph)) return false;
    *order = linsolve::eliminationOrder(graph, delayed, ordering);
    entries_.push_front(Entry{n, ordering, std::vector<int>(irn, irn + nz),
                              std::vector<int>(icn, icn + nz), delayed, *order});
    if (entries_.size() > kCapacity) entries_.pop_back();
    return true;
  }

 private:
  static constexpr std::size_t kCapacity = 64;  // a few patterns per agent, many agents
  struct Entry {
    int n;
    linsolve::Ordering ordering;
    std::vector<int> irn, icn;
    std::vector<char> delayed;
    std::vector<int> order;
  };
  std::mutex mutex_;
  std::list<Entry> entries_;
};

OrderCache& orderCache() {
  static OrderCache cache;
  return cache;
}

// Orders the pattern with the given delayed rows into IKEEP; returns false on a bad index.
bool orderInto(int n, int nz, const int* irn, const int* icn, const std::vector<char>& delayed,
               int* ikeep) {
  std::vector<int> order;
  if (!orderCache().find(n, nz, irn, icn, delayed, ma27CompatibleOrdering(), &order)) {
    return false;
  }
  std::copy(order.begin(), order.end(), keptOrder(ikeep));
  for (int i = 0; i < n; ++i) keptDelayed(ikeep, n)[i] = delayed[i] ? 1 : 0;
  keptMagic(ikeep, n) = kMagic;
  keepChecksum(ikeep, n);
  return true;
}

// The symbolic factor for the order in IKEEP (false on a bad index).
bool symbolicFor(int n, int nz, const int* irn, const int* icn, const int* order,
                 linsolve::SymbolicFactor* symbolic) {
  return linsolve::analyseSymbolic(n, nz, irn, icn, 1, std::vector<int>(order, order + n),
                                   symbolic);
}

void fail(int* info, int flag, int error) {
  info[kFlag] = flag;
  info[kError] = error;
}

}  // namespace

namespace ma27 {

void initialise(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 1e-8;  // zero-pivot tolerance (Ipopt overrides it with ma27_pivtol)
}

void analyse(int* n_in, int* nz_in, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/,
             int* ikeep, int* /*iw1*/, int* nsteps, int* iflag, int* /*icntl*/, double* /*cntl*/,
             int* info, double* ops) {
  std::fill(info, info + kInfoSize, 0);
  const int n = *n_in;
  const int nz = *nz_in;
  *iflag = 0;
  if (n < 1 || nz < 0) {
    fail(info, -1, n);
    return;
  }
  // Rows without a diagonal entry in the pattern have a zero diagonal whatever the values.
  std::vector<char> delayed(static_cast<std::size_t>(n), 1);
  for (int e = 0; e < nz; ++e) {
    if (irn[e] == icn[e] && irn[e] >= 1 && irn[e] <= n) delayed[irn[e] - 1] = 0;
  }
  if (!orderInto(n, nz, irn, icn, delayed, ikeep)) {
    fail(info, 1, 0);  // an index out of range (Ipopt stops with a message)
    return;
  }
  if (n >= 2) ikeep[2 * n + 1] = nextAnalysisId();
  linsolve::SymbolicFactor symbolic;
  if (!symbolicFor(n, nz, irn, icn, keptOrder(ikeep), &symbolic)) {
    fail(info, 1, 0);
    return;
  }
  // Room for a re-ordering at the first factorisation (numerically zero diagonals).
  const std::int64_t nnz_l = symbolic.factorNonzeros();
  const Layout layout{n, nz, static_cast<std::int64_t>(symbolic.ai.size()), 2 * nnz_l + n};
  info[kRealsNeeded] = clampToInt(layout.reals());
  info[kIntsNeeded] = clampToInt(layout.ints());
  *nsteps = 1;
  double flops = 0.0;
  for (int k = 0; k < n; ++k) {
    const double count = symbolic.lp[k + 1] - symbolic.lp[k];
    flops += count * count;
  }
  *ops = flops;
}

namespace {

// The structure in IW (valid for the current order and analysis) and A's values scattered into
// the permuted upper triangle, when IW holds the structure of the current order, both arrays are
// large enough and no row that the order does not delay has a zero diagonal in these values.
// The diagonal of original row order[k] is the last entry of column k, summed from the same
// entries in the same order as the full path sums it. Otherwise false: take the full path.
bool scatterWithKeptStructure(int n, int nz, double* a, int la, const int* iw, int liw,
                              const int* ikeep, Layout* layout) {
  const int analysis_id = keptAnalysisId(ikeep, n);
  if (analysis_id == 0 || liw < kHeader || iw[0] != kMagic || iw[1] != n || iw[2] != nz ||
      iw[6] != analysis_id || iw[5] != keptChecksum(ikeep, n)) {
    return false;
  }
  layout->nnz_a = iw[3];
  layout->nnz_l = iw[4];
  if (layout->ints() > liw || layout->reals() > la) return false;
  const int* ap = iw + layout->ap();
  const int* ai = iw + layout->ai();
  const int* slot = iw + layout->slot();
  double* ax = a + layout->ax();
  std::fill(ax, ax + layout->nnz_a, 0.0);
  for (int e = 0; e < nz; ++e) ax[slot[e]] += a[e];
  const int* order = keptOrder(ikeep);
  const int* kept_delayed = keptDelayed(ikeep, n);
  for (int k = 0; k < n; ++k) {
    const int last = ap[k + 1] - 1;
    const double diagonal = last >= ap[k] && ai[last] == k ? ax[last] : 0.0;
    if (diagonal == 0.0 && kept_delayed[order[k]] == 0) return false;
  }
  return true;
}

// The full path: orders again if a row that the order does not delay has a zero diagonal in
// these values, writes the structure into IW unless IW holds the current order's, checks the
// sizes and scatters A's values. False (INFO's flag set) on an error.
bool prepareFactorisation(int n, int nz, const int* irn, const int* icn, double* a, int la, int* iw,
                          int liw, int* ikeep, int* info, Layout* layout) {
  // Rows whose diagonal is zero in these values must wait for a neighbour; if the order does
  // not already delay them all, order again (Ipopt's KKT with delta_c = 0 has a zero block).
  // Reused per thread: no allocation per factorisation once the size is reached.
  thread_local std::vector<double> diagonal;
  diagonal.assign(static_cast<std::size_t>(n), 0.0);
  for (int e = 0; e < nz; ++e) {
    if (irn[e] == icn[e]) diagonal[irn[e] - 1] += a[e];
  }
  const int* kept_delayed = keptDelayed(ikeep, n);
  bool reorder = false;
  for (int i = 0; i < n && !reorder; ++i) reorder = diagonal[i] == 0.0 && kept_delayed[i] == 0;
  if (reorder) {
    std::vector<char> delayed(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) delayed[i] = kept_delayed[i] != 0 || diagonal[i] == 0.0;
    if (!orderInto(n, nz, irn, icn, delayed, ikeep)) {
      fail(info, 1, 0);
      return false;
    }
  }
  const int* order = keptOrder(ikeep);
  const int order_sum = keptChecksum(ikeep, n);
  const int analysis_id = keptAnalysisId(ikeep, n);
  const bool symbolic_valid = analysis_id != 0 && liw >= kHeader && iw[0] == kMagic && iw[1] == n &&
                              iw[2] == nz && iw[5] == order_sum && iw[6] == analysis_id;
  if (symbolic_valid) {
    layout->nnz_a = iw[3];
    layout->nnz_l = iw[4];
    if (layout->ints() > liw) {
      fail(info, -3, clampToInt(layout->ints()));
      return false;
    }
  } else {
    linsolve::SymbolicFactor symbolic;
    if (!symbolicFor(n, nz, irn, icn, order, &symbolic)) {
      fail(info, -1, n);
      return false;
    }
    layout->nnz_a = static_cast<std::int64_t>(symbolic.ai.size());
    layout->nnz_l = symbolic.factorNonzeros();
    if (layout->ints() > liw) {
      fail(info, -3, clampToInt(layout->ints()));
      return false;
    }
    iw[0] = 0;  // invalid until complete
    iw[1] = n;
    iw[2] = nz;
    iw[3] = clampToInt(layout->nnz_a);
    iw[4] = clampToInt(layout->nnz_l);
    iw[5] = order_sum;
    iw[6] = analysis_id;
    iw[7] = 0;
    std::copy(order, order + n, iw + layout->order());
    std::copy(symbolic.ap.begin(), symbolic.ap.end(), iw + layout->ap());
    std::copy(symbolic.ai.begin(), symbolic.ai.end(), iw + layout->ai());
    std::copy(symbolic.entry_slot.begin(), symbolic.entry_slot.end(), iw + layout->slot());
    std::copy(symbolic.lp.begin(), symbolic.lp.end(), iw + layout->lp());
    std::copy(symbolic.li.begin(), symbolic.li.end(), iw + layout->li());
    std::copy(symbolic.row_start.begin(), symbolic.row_start.end(), iw + layout->row_start());
    std::copy(symbolic.row_column.begin(), symbolic.row_column.end(), iw + layout->row_column());
    std::copy(symbolic.row_slot.begin(), symbolic.row_slot.end(), iw + layout->row_slot());
    iw[0] = kMagic;
  }
  if (layout->reals() > la) {
    fail(info, -4, clampToInt(layout->reals()));
    return false;
  }
  const int* slot = iw + layout->slot();
  double* ax = a + layout->ax();
  std::fill(ax, ax + layout->nnz_a, 0.0);
  for (int e = 0; e < nz; ++e) ax[slot[e]] += a[e];
  return true;
}

}  // namespace

void factorize(int* n_in, int* nz_in, const int* irn, const int* icn, double* a, int* la, int* iw,
               int* liw, int* ikeep, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/,
               double* cntl, int* info) {
  std::fill(info, info + kInfoSize, 0);
  const int n = *n_in;
  const int nz = *nz_in;
  if (n < 1 || nz < 0 || keptMagic(ikeep, n) != kMagic) {
    fail(info, -1, n);
    return;
  }
  // An index out of range is refused, not read (the analysis rejects the same). For an index i
  // in [1, n] both i - 1 and n - i lie in [0, n - 1]; for any other int one of them, taken
  // modulo 2^32, has its top bit set. One pass of ORs, which the compiler vectorises.
  std::uint32_t signs = 0;
  const std::uint32_t size = static_cast<std::uint32_t>(n);
  for (int e = 0; e < nz; ++e) {
    const std::uint32_t i = static_cast<std::uint32_t>(irn[e]);
    const std::uint32_t j = static_cast<std::uint32_t>(icn[e]);
    signs |= (i - 1u) | (size - i) | (j - 1u) | (size - j);
  }
  if ((signs & 0x80000000u) != 0) {
    fail(info, 1, 0);
    return;
  }
  // Nearly every factorisation of a solve has the structure of the one before: the short path.
  Layout layout{n, nz, 0, 0};
  if (!scatterWithKeptStructure(n, nz, a, *la, iw, *liw, ikeep, &layout) &&
      !prepareFactorisation(n, nz, irn, icn, a, *la, iw, *liw, ikeep, info, &layout)) {
    return;
  }
  const linsolve::Inertia inertia =
      linsolve::factorize(n, iw + layout.ap(), iw + layout.ai(), a + layout.ax(), iw + layout.lp(),
                          iw + layout.li(), iw + layout.row_start(), iw + layout.row_column(),
                          iw + layout.row_slot(), zeroPivotTolerance(cntl), a + layout.lx(),
                          a + layout.d(), a + layout.d_inverse(), a + layout.fwork());
  *maxfrt = n;  // Ipopt hands solve() a work array W of this length
  info[kNegativeEigenvalues] = inertia.negative;
  info[kRealsUsed] = clampToInt(layout.reals());
  info[kIntsUsed] = clampToInt(layout.ints());
  if (inertia.zero > 0) fail(info, 3, n - inertia.zero);
  if (const auto& observer = kktObserver()) {
    KktFactorisation report;
    report.n = n;
    report.nz = nz;
    report.irn = irn;
    report.icn = icn;
    report.values = a;
    report.negative = inertia.negative;
    report.zero = inertia.zero;
    observer(report);
  }
}

void solve(int* n_in, double* a, int* /*la*/, int* iw, int* /*liw*/, double* w, int* /*maxfrt*/,
           double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, double* /*cntl*/) {
  const int n = *n_in;
  if (iw[0] != kMagic || iw[1] != n) return;  // not factorised by us: leave the right side
  const Layout layout{n, iw[2], iw[3], iw[4]};
  const int* order = iw + layout.order();
  for (int k = 0; k < n; ++k) w[k] = rhs[order[k]];
  linsolve::solveInPlace(n, iw + layout.lp(), iw + layout.li(), a + layout.lx(),
                         a + layout.d_inverse(), w);
  for (int k = 0; k < n; ++k) rhs[order[k]] = w[k];
}

}  // namespace ma27

void setMa27CompatibleOrdering(linsolve::Ordering ordering) {
  g_ordering.store(static_cast<int>(ordering), std::memory_order_relaxed);
}

linsolve::Ordering ma27CompatibleOrdering() {
  return static_cast<linsolve::Ordering>(g_ordering.load(std::memory_order_relaxed));
}

void setKktObserver(std::function<void(const KktFactorisation&)> observer) {
  kktObserver() = std::move(observer);
}

Ma27CompatibleHooksReset::~Ma27CompatibleHooksReset() {
  setKktObserver({});
  setMa27CompatibleOrdering(linsolve::Ordering::kMinimumDegree);
}

void installMa27CompatibleLdlt() {
  static std::once_flag installed;
  std::call_once(installed, [] {
    LSL_setMA27(&ma27::analyse, &ma27::factorize, &ma27::solve, &ma27::initialise);
  });
}

}  // namespace dnmpc
