// Sparse LDL^T factorisation of symmetric indefinite matrices with 1x1 pivots in a fixed order,
// for the small KKT systems of the interior-point method (a few hundred to a few thousand rows,
// banded by the horizon). Pure std (SuiteSparse's AMD behind approximateMinimumDegreeOrder, not in
// this header); the Ipopt adapter (common/ipopt/ma27_compatible.cc) stores
// everything in the caller's arrays, so the kernels below work on raw storage.
//
// Why a fixed order is enough here: Ipopt regularises the KKT matrix itself (delta_w on the
// Hessian block, delta_c on the constraint block) until its inertia is right, so the pivots we
// meet are those of a (nearly) quasi-definite matrix, for which LDL^T exists in any order once
// every zero-diagonal row (a constraint row when delta_c = 0) is eliminated after one of its
// neighbours. The ordering does that; a pivot that is still tiny is reported as a zero
// eigenvalue, which makes Ipopt perturb the matrix (as it does for a singular MA27 factor).
//
// Storage: the matrix is handed over in the upper triangle of its permuted form, compressed by
// columns (column k holds the rows i <= k), L is unit lower triangular stored by columns without
// its diagonal, D is diagonal. The algorithm is the up-looking row-by-row LDL^T driven by the
// elimination tree (Davis, "Direct Methods for Sparse Linear Systems", ch. 4).
#pragma once

#include <cstdint>
#include <vector>

namespace dnmpc::linsolve {

// Adjacency of a symmetric pattern: the neighbours of node i (never i itself), each edge once
// in both directions, sorted.
struct SymmetricGraph {
  int size = 0;
  std::vector<int> start;     // size + 1 offsets into adjacent
  std::vector<int> adjacent;  // neighbour lists
};

// The pattern of the entries (rows[e], cols[e]), e < entries, of an n x n symmetric matrix whose
// indices start at `base` (1 for Fortran). Either triangle or both; duplicates and diagonal
// entries are fine. Returns false (graph untouched) when an index is out of range.
bool buildGraph(int n, int entries, const int* rows, const int* cols, int base,
                SymmetricGraph* graph);

// Minimum-degree elimination order on the explicit elimination graph: order[k] is the node
// eliminated k-th. A node with delayed[i] != 0 becomes eligible only once one of its neighbours
// has been eliminated (its diagonal then carries a Schur complement term); if only delayed nodes
// are left, the one of least degree goes. Ties go to the lower index: deterministic.
std::vector<int> minimumDegreeOrder(const SymmetricGraph& graph, const std::vector<char>& delayed);

// SuiteSparse's approximate minimum degree (amd_order, default controls, dense rows detected as
// AMD does) on the pattern, then delayNodesAfterANeighbour so that the same rule holds as for
// minimumDegreeOrder: a node with delayed[i] != 0 comes after at least one of its neighbours.
// Falls back to minimumDegreeOrder if AMD reports an error (out of memory).
std::vector<int> approximateMinimumDegreeOrder(const SymmetricGraph& graph,
                                               const std::vector<char>& delayed);

// The fix-up: walks `order` and keeps every delayed node back until the delayed nodes placed
// so far can be matched to distinct non-delayed neighbours placed before them (augmenting
// paths); a node kept back waits for its next non-delayed neighbour in `order` and follows it.
// The relative order of all other nodes is kept. Why a matching and not just "one neighbour
// before it": with J's rows c1, c2 both meeting only the eliminated variable v, the Schur
// complement on {c1, c2} is -J H^-1 J^T restricted to v, rank one, and the second pivot is an
// exact zero; a matching (J on the eliminated variables structurally of full row rank) rules
// that out for generic values. Delayed nodes with only delayed neighbours wait for any one of
// them; a delayed node without neighbours goes last; one that no order can help (its
// non-delayed neighbours placed and matched elsewhere) goes at once and is counted by
// delayedNodesWithoutAMatchedNeighbour.
std::vector<int> delayNodesAfterANeighbour(const SymmetricGraph& graph,
                                           const std::vector<char>& delayed,
                                           const std::vector<int>& order);

// Number of delayed nodes none of whose neighbours precedes it in `order` (0 for the orders
// above unless a delayed node has no neighbour at all).
int delayedNodesWithoutAnEarlierNeighbour(const SymmetricGraph& graph,
                                          const std::vector<char>& delayed,
                                          const std::vector<int>& order);

// Delayed nodes that, walking `order`, cannot be matched to a distinct earlier non-delayed
// neighbour (the fix-up's condition; 0 for its orders unless no order can satisfy it).
int delayedNodesWithoutAMatchedNeighbour(const SymmetricGraph& graph,
                                         const std::vector<char>& delayed,
                                         const std::vector<int>& order);

enum class Ordering {
  kMinimumDegree,         // minimumDegreeOrder (the hand-written one)
  kApproximateMinimumDegree,  // approximateMinimumDegreeOrder (SuiteSparse AMD + fix-up)
};
const char* toString(Ordering ordering);           // "md" / "amd"
bool parseOrdering(const char* name, Ordering* ordering);
std::vector<int> eliminationOrder(const SymmetricGraph& graph, const std::vector<char>& delayed,
                                  Ordering ordering);

// Elimination tree and column counts of L for the permuted upper triangle (ap, ai). parent[k] is
// -1 for a root. work: n ints. Returns the number of nonzeros of L, or -1 if an entry lies
// below the diagonal.
std::int64_t eliminationTree(int n, const int* ap, const int* ai, int* work, int* column_counts,
                             int* parent);

// Everything about L that the values do not change, for one elimination order: the permuted
// upper triangle of the pattern, where each entry's value goes, L's column pointers, elimination
// tree and pattern, and each row's pattern in the order the factorisation eliminates it.
struct SymbolicFactor {
  std::vector<int> ap, ai;      // permuted upper triangle by columns (rows i <= k in column k)
  std::vector<int> entry_slot;  // entry e -> its position in ai (duplicates share one)
  std::vector<int> lp;          // column pointers of L (n + 1)
  std::vector<int> parent;      // elimination tree (-1: root)
  std::vector<int> li;          // rows of L by columns, increasing (lp.back() entries)
  // Row k of L: the columns c of its entries L(k, c), row_start[k] <= q < row_start[k + 1], in
  // the order factorize() eliminates them (each after its descendants in the tree), and where
  // each entry lies in li / lx (row_slot[q]: entries lp[c] .. row_slot[q] - 1 of column c are
  // the rows above k).
  std::vector<int> row_start;  // n + 1
  std::vector<int> row_column;
  std::vector<int> row_slot;
  int factorNonzeros() const { return lp.empty() ? 0 : lp.back(); }
};

// The rows of L and each row's pattern (li, row_start, row_column, row_slot of SymbolicFactor)
// from the permuted upper triangle, L's column pointers and the elimination tree; li and
// row_column, row_slot hold lp[n] entries, row_start n + 1.
void rowPatterns(int n, const int* ap, const int* ai, const int* lp, const int* parent, int* li,
                 int* row_start, int* row_column, int* row_slot);

// The symbolic factor of the entries (rows[e], cols[e]) (indices from `base`, either triangle,
// duplicates allowed) for order[k] = the node eliminated k-th. Returns false on an index out of
// range, an order that is not a permutation, or a factor too large for int indices.
bool analyseSymbolic(int n, int entries, const int* rows, const int* cols, int base,
                     const std::vector<int>& order, SymbolicFactor* symbolic);

struct Inertia {
  int positive = 0;
  int negative = 0;
  int zero = 0;  // pivots lost to cancellation: |d_k| <= tol * (|a_kk| + sum_c |l_kc y_c|)
};

// Numeric LDL^T on the pattern of rowPatterns (the symbolic work is done once per pattern: this
// is the arithmetic of the up-looking algorithm only). lx receives L's values (rows in li), d the
// pivots, d_inverse their inverses (0 for a zero pivot, so a solve stays finite). A pivot is zero
// when cancellation leaves less than zero_pivot_tolerance of the terms it is computed from (a
// dual pivot -sum l^2 d of a constraint row never cancels, so large barrier terms alone do not
// make it "zero"). fwork: n doubles.
Inertia factorize(int n, const int* ap, const int* ai, const double* ax, const int* lp,
                  const int* li, const int* row_start, const int* row_column, const int* row_slot,
                  double zero_pivot_tolerance, double* lx, double* d, double* d_inverse,
                  double* fwork);

// Solves L D L^T x = b in place (x holds b on entry), in the permuted numbering.
void solveInPlace(int n, const int* lp, const int* li, const double* lx, const double* d_inverse,
                  double* x);

// The whole pipeline with its own storage, for callers that are not bound to a foreign
// interface (and for the tests): analyse a pattern once, factorise many value sets, solve.
class SparseLdlt {
 public:
  // Entries (rows[e], cols[e]) with 0-based indices; either triangle or both. delayed[i] != 0
  // marks rows with a structurally or numerically zero diagonal (see minimumDegreeOrder).
  // Returns false on an index out of range.
  bool analyse(int n, const std::vector<int>& rows, const std::vector<int>& cols,
               const std::vector<char>& delayed,
               Ordering ordering = Ordering::kMinimumDegree);
  // values[e] belongs to entry e of analyse(); duplicates are summed.
  Inertia factorize(const std::vector<double>& values, double zero_pivot_tolerance = 1e-12);
  // Solves A x = b for the last factorised values.
  std::vector<double> solve(const std::vector<double>& b) const;
  // (|L| |D| |L|^T) v in the original numbering, for v >= 0: the matrix that bounds the
  // backward error of the factorisation and solve (Higham, "Accuracy and Stability of Numerical
  // Algorithms", 2nd ed., thm. 9.4 with U = D L^T: (A + dA) x = b with |dA| <= gamma_3n |L||D||L^T|).
  std::vector<double> absoluteFactorProduct(const std::vector<double>& v) const;

  int size() const { return n_; }
  std::int64_t factorNonzeros() const { return symbolic_.factorNonzeros(); }
  const std::vector<int>& order() const { return order_; }

 private:
  int n_ = 0;
  std::vector<int> order_;  // order_[k]: original index of pivot k
  SymbolicFactor symbolic_;
  std::vector<double> ax_, lx_, d_, d_inverse_, fwork_;
};

}  // namespace dnmpc::linsolve
