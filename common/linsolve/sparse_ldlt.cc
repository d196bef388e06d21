#include "common/linsolve/sparse_ldlt.h"

#include <amd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <set>
#include <utility>

namespace dnmpc::linsolve {

bool buildGraph(int n, int entries, const int* rows, const int* cols, int base,
                SymmetricGraph* graph) {
  std::vector<int> degree(static_cast<std::size_t>(n) + 1, 0);
  for (int e = 0; e < entries; ++e) {
    const int i = rows[e] - base;
    const int j = cols[e] - base;
    if (i < 0 || j < 0 || i >= n || j >= n) return false;
    if (i != j) {
      ++degree[i];
      ++degree[j];
    }
  }
  SymmetricGraph result;
  result.size = n;
  result.start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) result.start[i + 1] = result.start[i] + degree[i];
  result.adjacent.resize(static_cast<std::size_t>(result.start[n]));
  std::vector<int> fill(result.start.begin(), result.start.end() - 1);
  for (int e = 0; e < entries; ++e) {
    const int i = rows[e] - base;
    const int j = cols[e] - base;
    if (i == j) continue;
    result.adjacent[fill[i]++] = j;
    result.adjacent[fill[j]++] = i;
  }
  // Sort and drop duplicates per node, then compact.
  int write = 0;
  for (int i = 0; i < n; ++i) {
    const auto first = result.adjacent.begin() + result.start[i];
    const auto last = result.adjacent.begin() + result.start[i + 1];
    std::sort(first, last);
    const auto unique_end = std::unique(first, last);
    const int begin = write;
    for (auto it = first; it != unique_end; ++it) result.adjacent[write++] = *it;
    result.start[i] = begin;
  }
  result.start[n] = write;
  result.adjacent.resize(static_cast<std::size_t>(write));
  *graph = std::move(result);
  return true;
}

std::vector<int> minimumDegreeOrder(const SymmetricGraph& graph, const std::vector<char>& delayed) {
  const int n = graph.size;
  std::vector<std::vector<int>> adjacency(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    adjacency[i].assign(graph.adjacent.begin() + graph.start[i],
                        graph.adjacent.begin() + graph.start[i + 1]);
  }
  // Candidates by (degree, index): the eligible ones, and the delayed ones (used only when no
  // eligible node is left).
  using Candidates = std::set<std::pair<std::size_t, int>>;
  Candidates eligible, waiting;
  std::vector<char> is_waiting(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    is_waiting[i] = i < static_cast<int>(delayed.size()) && delayed[i] != 0;
    (is_waiting[i] ? waiting : eligible).emplace(adjacency[i].size(), i);
  }
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  std::vector<int> merged;
  for (int step = 0; step < n; ++step) {
    Candidates& from = eligible.empty() ? waiting : eligible;
    const int best = from.begin()->second;
    from.erase(from.begin());
    is_waiting[best] = 0;
    order.push_back(best);
    const std::vector<int> clique = std::move(adjacency[best]);
    adjacency[best].clear();
    // The neighbours of `best` become a clique: adj(q) <- adj(q) U clique minus {best, q}; each
    // of them is now eligible (its diagonal has a Schur complement term).
    for (const int q : clique) {
      (is_waiting[q] ? waiting : eligible).erase({adjacency[q].size(), q});
      is_waiting[q] = 0;
      merged.clear();
      std::set_union(adjacency[q].begin(), adjacency[q].end(), clique.begin(), clique.end(),
                     std::back_inserter(merged));
      merged.erase(
          std::remove_if(merged.begin(), merged.end(), [&](int v) { return v == q || v == best; }),
          merged.end());
      adjacency[q].swap(merged);
      eligible.emplace(adjacency[q].size(), q);
    }
  }
  return order;
}

namespace {

// Matching of placed delayed nodes to distinct placed non-delayed neighbours (Kuhn's augmenting
// paths), built up as an order is walked.
class PrefixMatching {
 public:
  PrefixMatching(const SymmetricGraph& graph, const std::vector<char>& delayed)
      : graph_(graph),
        delayed_(delayed),
        mate_(static_cast<std::size_t>(graph.size), -1),
        stamp_(static_cast<std::size_t>(graph.size), 0),
        placed_(static_cast<std::size_t>(graph.size), 0) {}
  bool isDelayed(int i) const {
    return i < static_cast<int>(delayed_.size()) && delayed_[i] != 0;
  }
  bool placed(int i) const { return placed_[i] != 0; }
  void place(int i) { placed_[i] = 1; }
  // Matches the delayed node c to a placed non-delayed neighbour, re-matching others along an
  // augmenting path; false (nothing changed) if there is none.
  bool augment(int c) {
    ++current_;
    return search(c);
  }

 private:
  bool search(int c) {
    for (int p = graph_.start[c]; p < graph_.start[c + 1]; ++p) {
      const int v = graph_.adjacent[p];
      if (!placed_[v] || isDelayed(v) || stamp_[v] == current_) continue;
      stamp_[v] = current_;
      if (mate_[v] == -1 || search(mate_[v])) {
        mate_[v] = c;
        return true;
      }
    }
    return false;
  }
  const SymmetricGraph& graph_;
  const std::vector<char>& delayed_;
  std::vector<int> mate_;  // non-delayed node -> the delayed node matched to it
  std::vector<int> stamp_;
  std::vector<char> placed_;
  int current_ = 0;
};

bool hasNonDelayedNeighbour(const SymmetricGraph& graph, const PrefixMatching& m, int i) {
  for (int p = graph.start[i]; p < graph.start[i + 1]; ++p) {
    if (!m.isDelayed(graph.adjacent[p])) return true;
  }
  return false;
}

}  // namespace

std::vector<int> delayNodesAfterANeighbour(const SymmetricGraph& graph,
                                           const std::vector<char>& delayed,
                                           const std::vector<int>& order) {
  const int n = graph.size;
  PrefixMatching matching(graph, delayed);
  std::vector<int> position(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) position[order[k]] = k;
  // waiting on v: nodes to try again right after v is placed (singly linked lists).
  std::vector<int> first_waiting(static_cast<std::size_t>(n), -1);
  std::vector<int> last_waiting(static_cast<std::size_t>(n), -1);
  std::vector<int> next_waiting(static_cast<std::size_t>(n), -1);
  std::vector<int> isolated, queue, result;
  result.reserve(static_cast<std::size_t>(n));
  auto wait = [&](int node, int on) {
    next_waiting[node] = -1;
    if (first_waiting[on] == -1) {
      first_waiting[on] = node;
    } else {
      next_waiting[last_waiting[on]] = node;
    }
    last_waiting[on] = node;
  };
  for (int k = 0; k < n; ++k) {
    queue.assign(1, order[k]);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int node = queue[q];
      bool go = !matching.isDelayed(node);
      const bool matchable = !go && hasNonDelayedNeighbour(graph, matching, node);
      if (matchable) {
        go = matching.augment(node);
      } else if (!go) {
        // Only delayed neighbours: one of them placed is all that helps.
        for (int p = graph.start[node]; p < graph.start[node + 1] && !go; ++p) {
          go = matching.placed(graph.adjacent[p]);
        }
      }
      if (!go) {
        // Wait for the next neighbour in `order` not visited yet (non-delayed if it has such
        // neighbours): its placement makes the node matchable.
        int next = -1;
        for (int p = graph.start[node]; p < graph.start[node + 1]; ++p) {
          const int v = graph.adjacent[p];
          if (matching.placed(v) || position[v] <= k || (matchable && matching.isDelayed(v))) {
            continue;
          }
          if (next == -1 || position[v] < position[next]) next = v;
        }
        if (next != -1) {
          wait(node, next);
          continue;
        }
        if (graph.start[node + 1] == graph.start[node]) {
          isolated.push_back(node);
          continue;
        }
        // No order can help this one (its neighbours are placed and matched elsewhere, or
        // waiting themselves): it goes now.
      }
      matching.place(node);
      result.push_back(node);
      for (int w = first_waiting[node]; w != -1; w = next_waiting[w]) queue.push_back(w);
      first_waiting[node] = -1;
    }
  }
  for (const int node : isolated) result.push_back(node);
  return result;
}

int delayedNodesWithoutAMatchedNeighbour(const SymmetricGraph& graph,
                                         const std::vector<char>& delayed,
                                         const std::vector<int>& order) {
  PrefixMatching matching(graph, delayed);
  int count = 0;
  for (const int node : order) {
    if (matching.isDelayed(node) && !matching.augment(node)) ++count;
    matching.place(node);
  }
  return count;
}

int delayedNodesWithoutAnEarlierNeighbour(const SymmetricGraph& graph,
                                          const std::vector<char>& delayed,
                                          const std::vector<int>& order) {
  const int n = graph.size;
  std::vector<int> position(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) position[order[k]] = k;
  int count = 0;
  for (int i = 0; i < n && i < static_cast<int>(delayed.size()); ++i) {
    if (delayed[i] == 0) continue;
    bool earlier = false;
    for (int p = graph.start[i]; p < graph.start[i + 1] && !earlier; ++p) {
      earlier = position[graph.adjacent[p]] < position[i];
    }
    count += earlier ? 0 : 1;
  }
  return count;
}

std::vector<int> approximateMinimumDegreeOrder(const SymmetricGraph& graph,
                                               const std::vector<char>& delayed) {
  const int n = graph.size;
  if (n == 0) return {};
  std::vector<int> permutation(static_cast<std::size_t>(n));
  // The graph is a valid AMD input as it is: columns sorted, no duplicates, no diagonal, both
  // triangles.
  const int status = amd_order(n, graph.start.data(), graph.adjacent.data(), permutation.data(),
                               nullptr, nullptr);
  if (status != AMD_OK) return minimumDegreeOrder(graph, delayed);
  return delayNodesAfterANeighbour(graph, delayed, permutation);
}

const char* toString(Ordering ordering) {
  return ordering == Ordering::kApproximateMinimumDegree ? "amd" : "md";
}

bool parseOrdering(const char* name, Ordering* ordering) {
  if (std::strcmp(name, "md") == 0) {
    *ordering = Ordering::kMinimumDegree;
  } else if (std::strcmp(name, "amd") == 0) {
    *ordering = Ordering::kApproximateMinimumDegree;
  } else {
    return false;
  }
  return true;
}

std::vector<int> eliminationOrder(const SymmetricGraph& graph, const std::vector<char>& delayed,
                                  Ordering ordering) {
  return ordering == Ordering::kApproximateMinimumDegree
             ? approximateMinimumDegreeOrder(graph, delayed)
             : minimumDegreeOrder(graph, delayed);
}

std::int64_t eliminationTree(int n, const int* ap, const int* ai, int* work, int* column_counts,
                             int* parent) {
  for (int i = 0; i < n; ++i) {
    work[i] = -1;
    column_counts[i] = 0;
    parent[i] = -1;
  }
  for (int k = 0; k < n; ++k) {
    work[k] = k;
    for (int p = ap[k]; p < ap[k + 1]; ++p) {
      int i = ai[p];
      if (i > k) return -1;
      // Walk up the tree from i until a node already visited for row k: each node on the way
      // gets an entry L(k, i).
      while (work[i] != k) {
        if (parent[i] == -1) parent[i] = k;
        ++column_counts[i];
        work[i] = k;
        i = parent[i];
      }
    }
  }
  std::int64_t total = 0;
  for (int i = 0; i < n; ++i) total += column_counts[i];
  return total;
}

void rowPatterns(int n, const int* ap, const int* ai, const int* lp, const int* parent, int* li,
                 int* row_start, int* row_column, int* row_slot) {
  std::vector<char> marked(static_cast<std::size_t>(n), 0);
  std::vector<int> pattern(static_cast<std::size_t>(n));  // row k's columns, topological order
  std::vector<int> stack(static_cast<std::size_t>(n));    // path buffer while walking the tree
  std::vector<int> next_slot(lp, lp + n);                 // next free position in each column
  int q = 0;
  for (int k = 0; k < n; ++k) {
    // Walk the elimination tree from each entry of column k of the upper triangle (= row k of
    // the lower): the nodes met below k are the columns of row k of L.
    row_start[k] = q;
    int pattern_size = 0;
    for (int p = ap[k]; p < ap[k + 1]; ++p) {
      const int i = ai[p];
      if (i == k || marked[i]) continue;
      int depth = 0;
      for (int node = i; node != -1 && node < k && !marked[node]; node = parent[node]) {
        marked[node] = 1;
        stack[depth++] = node;
      }
      while (depth > 0) pattern[pattern_size++] = stack[--depth];
    }
    // Read backwards, each column comes after its descendants: the elimination order.
    for (int t = pattern_size - 1; t >= 0; --t) {
      const int c = pattern[t];
      const int slot = next_slot[c]++;
      li[slot] = k;
      row_column[q] = c;
      row_slot[q] = slot;
      ++q;
      marked[c] = 0;
    }
  }
  row_start[n] = q;
}

Inertia factorize(int n, const int* ap, const int* ai, const double* ax, const int* lp,
                  const int* li, const int* row_start, const int* row_column, const int* row_slot,
                  double zero_pivot_tolerance, double* lx, double* d, double* d_inverse,
                  double* fwork) {
  double* y = fwork;  // n: the sparse row being eliminated
  for (int i = 0; i < n; ++i) y[i] = 0.0;
  Inertia inertia;
  for (int k = 0; k < n; ++k) {
    // Scatter column k of the upper triangle (= row k of the lower).
    double diagonal = 0.0;
    for (int p = ap[k]; p < ap[k + 1]; ++p) {
      const int i = ai[p];
      if (i == k) {
        diagonal += ax[p];
      } else {
        y[i] += ax[p];
      }
    }
    const double ax_diagonal = diagonal;
    double magnitude = 0.0;  // |a_kk| + sum |l_kc y_c|: what d_k is computed from
    // Eliminate row k's columns in the order of rowPatterns: L(k, c) is final once every
    // column it depends on is done.
    for (int q = row_start[k]; q < row_start[k + 1]; ++q) {
      const int c = row_column[q];
      const double y_c = y[c];
      const int end = row_slot[q];
      for (int p = lp[c]; p < end; ++p) y[li[p]] -= lx[p] * y_c;
      const double l_kc = y_c * d_inverse[c];
      lx[end] = l_kc;
      diagonal -= y_c * l_kc;
      magnitude += std::abs(y_c * l_kc);
      y[c] = 0.0;
    }
    d[k] = diagonal;
    // Zero when nothing is left or when cancellation has eaten all but a fraction
    // zero_pivot_tolerance of the terms: the pivot then carries no reliable digit.
    magnitude += std::abs(ax_diagonal);
    if (!(std::abs(diagonal) > zero_pivot_tolerance * magnitude) || !std::isfinite(diagonal)) {
      ++inertia.zero;
      d_inverse[k] = 0.0;
    } else {
      d_inverse[k] = 1.0 / diagonal;
      if (diagonal > 0.0) {
        ++inertia.positive;
      } else {
        ++inertia.negative;
      }
    }
  }
  return inertia;
}

void solveInPlace(int n, const int* lp, const int* li, const double* lx, const double* d_inverse,
                  double* x) {
  for (int k = 0; k < n; ++k) {
    const double x_k = x[k];
    for (int p = lp[k]; p < lp[k + 1]; ++p) x[li[p]] -= lx[p] * x_k;
  }
  for (int k = 0; k < n; ++k) x[k] *= d_inverse[k];
  for (int k = n - 1; k >= 0; --k) {
    double sum = x[k];
    for (int p = lp[k]; p < lp[k + 1]; ++p) sum -= lx[p] * x[li[p]];
    x[k] = sum;
  }
}

bool analyseSymbolic(int n, int entries, const int* rows, const int* cols, int base,
                     const std::vector<int>& order, SymbolicFactor* symbolic) {
  if (n < 0 || entries < 0 || static_cast<int>(order.size()) != n) return false;
  std::vector<int> position(static_cast<std::size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    if (order[k] < 0 || order[k] >= n || position[order[k]] >= 0) return false;
    position[order[k]] = k;
  }
  // Entry e lands in column max(p_i, p_j), row min(p_i, p_j) of the permuted upper triangle.
  std::vector<int> entry_row(static_cast<std::size_t>(entries));
  std::vector<int> entry_col(static_cast<std::size_t>(entries));
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0);
  for (int e = 0; e < entries; ++e) {
    const int i = rows[e] - base;
    const int j = cols[e] - base;
    if (i < 0 || j < 0 || i >= n || j >= n) return false;
    entry_row[e] = std::min(position[i], position[j]);
    entry_col[e] = std::max(position[i], position[j]);
    ++start[entry_col[e] + 1];
  }
  for (int k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<int> column_rows(static_cast<std::size_t>(entries));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int e = 0; e < entries; ++e) column_rows[fill[entry_col[e]]++] = entry_row[e];
  SymbolicFactor result;
  result.ap.assign(static_cast<std::size_t>(n) + 1, 0);
  result.ai.reserve(static_cast<std::size_t>(entries));
  for (int k = 0; k < n; ++k) {
    const auto first = column_rows.begin() + start[k];
    const auto last = column_rows.begin() + start[k + 1];
    std::sort(first, last);
    result.ai.insert(result.ai.end(), first, std::unique(first, last));
    result.ap[k + 1] = static_cast<int>(result.ai.size());
  }
  result.entry_slot.resize(static_cast<std::size_t>(entries));
  for (int e = 0; e < entries; ++e) {
    const auto first = result.ai.begin() + result.ap[entry_col[e]];
    const auto last = result.ai.begin() + result.ap[entry_col[e] + 1];
    result.entry_slot[e] =
        static_cast<int>(std::lower_bound(first, last, entry_row[e]) - result.ai.begin());
  }
  std::vector<int> counts(static_cast<std::size_t>(n));
  result.parent.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> work(static_cast<std::size_t>(n));
  const std::int64_t nonzeros = eliminationTree(n, result.ap.data(), result.ai.data(), work.data(),
                                                counts.data(), result.parent.data());
  if (nonzeros < 0 || nonzeros > 0x7fffffff) return false;
  result.lp.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int k = 0; k < n; ++k) result.lp[k + 1] = result.lp[k] + counts[k];
  const std::size_t factor_nonzeros = static_cast<std::size_t>(nonzeros);
  result.li.resize(factor_nonzeros);
  result.row_start.resize(static_cast<std::size_t>(n) + 1);
  result.row_column.resize(factor_nonzeros);
  result.row_slot.resize(factor_nonzeros);
  rowPatterns(n, result.ap.data(), result.ai.data(), result.lp.data(), result.parent.data(),
              result.li.data(), result.row_start.data(), result.row_column.data(),
              result.row_slot.data());
  *symbolic = std::move(result);
  return true;
}

bool SparseLdlt::analyse(int n, const std::vector<int>& rows, const std::vector<int>& cols,
                         const std::vector<char>& delayed, Ordering ordering) {
  const int entries = static_cast<int>(rows.size());
  if (cols.size() != rows.size()) return false;
  SymmetricGraph graph;
  if (!buildGraph(n, entries, rows.data(), cols.data(), 0, &graph)) return false;
  std::vector<int> order = eliminationOrder(graph, delayed, ordering);
  SymbolicFactor symbolic;
  if (!analyseSymbolic(n, entries, rows.data(), cols.data(), 0, order, &symbolic)) return false;
  n_ = n;
  order_ = std::move(order);
  symbolic_ = std::move(symbolic);
  const std::size_t size = static_cast<std::size_t>(n);
  lx_.assign(static_cast<std::size_t>(symbolic_.factorNonzeros()), 0.0);
  ax_.assign(symbolic_.ai.size(), 0.0);
  d_.assign(size, 0.0);
  d_inverse_.assign(size, 0.0);
  fwork_.assign(size, 0.0);
  return true;
}

Inertia SparseLdlt::factorize(const std::vector<double>& values, double zero_pivot_tolerance) {
  std::fill(ax_.begin(), ax_.end(), 0.0);
  const std::vector<int>& slot = symbolic_.entry_slot;
  for (std::size_t e = 0; e < slot.size() && e < values.size(); ++e) ax_[slot[e]] += values[e];
  return linsolve::factorize(n_, symbolic_.ap.data(), symbolic_.ai.data(), ax_.data(),
                             symbolic_.lp.data(), symbolic_.li.data(), symbolic_.row_start.data(),
                             symbolic_.row_column.data(), symbolic_.row_slot.data(),
                             zero_pivot_tolerance, lx_.data(), d_.data(), d_inverse_.data(),
                             fwork_.data());
}

std::vector<double> SparseLdlt::solve(const std::vector<double>& b) const {
  std::vector<double> permuted(static_cast<std::size_t>(n_));
  for (int k = 0; k < n_; ++k) permuted[k] = b[order_[k]];
  solveInPlace(n_, symbolic_.lp.data(), symbolic_.li.data(), lx_.data(), d_inverse_.data(),
               permuted.data());
  std::vector<double> x(static_cast<std::size_t>(n_));
  for (int k = 0; k < n_; ++k) x[order_[k]] = permuted[k];
  return x;
}

std::vector<double> SparseLdlt::absoluteFactorProduct(const std::vector<double>& v) const {
  // w = |L|^T v, then |D| w, then |L| w, all in the permuted numbering (L has a unit diagonal).
  std::vector<double> w(static_cast<std::size_t>(n_));
  for (int k = 0; k < n_; ++k) w[k] = std::abs(v[order_[k]]);
  const std::vector<int>& lp = symbolic_.lp;
  const std::vector<int>& li = symbolic_.li;
  for (int k = 0; k < n_; ++k) {
    double sum = w[k];
    for (int p = lp[k]; p < lp[k + 1]; ++p) sum += std::abs(lx_[p]) * w[li[p]];
    w[k] = sum;
  }
  for (int k = 0; k < n_; ++k) w[k] *= std::abs(d_[k]);
  for (int k = n_ - 1; k >= 0; --k) {
    for (int p = lp[k]; p < lp[k + 1]; ++p) w[li[p]] += std::abs(lx_[p]) * w[k];
  }
  std::vector<double> result(static_cast<std::size_t>(n_));
  for (int k = 0; k < n_; ++k) result[order_[k]] = w[k];
  return result;
}

}  // namespace dnmpc::linsolve
