#include "plugins/execution/nmpc/sparse_ldlt.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <list>
#include <numeric>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "core/common/check.h"

namespace tracer::nmpc {
namespace {

// Reverse Cuthill-McKee order of an undirected graph given as adjacency
// lists without self loops: order[position] = node. Each component starts
// at a node of minimum degree; neighbours are queued by increasing degree.
std::vector<int> ReverseCuthillMcKee(const std::vector<std::vector<int>>& adj) {
  const int n = static_cast<int>(adj.size());
  std::vector<int> order;
  order.reserve(n);
  std::vector<char> seen(n, 0);
  std::vector<int> by_degree(n);
  std::iota(by_degree.begin(), by_degree.end(), 0);
  const auto fewer_neighbours = [&](int a, int b) { return adj[a].size() < adj[b].size(); };
  std::stable_sort(by_degree.begin(), by_degree.end(), fewer_neighbours);
  std::vector<int> next;
  for (int root : by_degree) {
    if (seen[root]) continue;
    std::size_t head = order.size();
    order.push_back(root);
    seen[root] = 1;
    while (head < order.size()) {
      const int v = order[head++];
      next.clear();
      for (int w : adj[v])
        if (!seen[w]) {
          seen[w] = 1;
          next.push_back(w);
        }
      std::stable_sort(next.begin(), next.end(), fewer_neighbours);
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  std::reverse(order.begin(), order.end());
  return order;
}

std::atomic<long> g_cache_hits{0};

// Dot product with four partial sums (the back substitution's inner loop):
// independent accumulators keep the adds from serialising.
inline double Dot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s1) + (s2 + s3);
}

// Multiply-adds of a right-looking factorisation in the column envelope of
// the order `order` (order[position] = node), fill closure included.
long ColumnEnvelopeFlops(const std::vector<std::vector<int>>& adj, const std::vector<int>& order) {
  const int n = static_cast<int>(order.size());
  std::vector<int> pos(n);
  for (int k = 0; k < n; ++k) pos[order[k]] = k;
  long flops = 0;
  int last = 0;
  for (int j = 0; j < n; ++j) {
    int l = std::max(j, last);
    for (int w : adj[order[j]]) l = std::max(l, pos[w]);
    last = l;
    const long len = l - j;
    flops += len * (len + 1) / 2;
  }
  return flops;
}

// y −= a x. The factor's columns never overlap, and saying so lets the
// compiler vectorise the innermost loop of the factorisation; an AVX2/FMA
// clone is picked at load time on CPUs that have it (x86-64 builds only).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void SubtractScaled(double a, const double* __restrict x, double* __restrict y, int n) {
  for (int i = 0; i < n; ++i) y[i] -= a * x[i];
}

// How the nodes of one pattern split into primal and dual, and where their
// diagonal entries are: the first step of a symbolic analysis.
struct NodeSplit {
  std::vector<int> diag_entry;    // node -> value index of its diagonal
  std::vector<int> primal_index;  // node -> index among the primals, or -1
  std::vector<int> dual_index;    // node -> index among the duals, or -1
  int n_primal = 0;
};

// The off-diagonal structure by block, in dual and primal indices.
struct BlockEntries {
  std::vector<std::vector<std::pair<int, int>>> couplings;  // per primal: (dual index, value index)
  std::vector<std::array<int, 3>> dd_entries;               // dual i, dual j, value index
};

// Adjacency lists (without self loops) of S = K_DD − K_DP H⁻¹ K_PD over the
// dual indices: the dual-dual entries, and every pair of duals coupled to a
// common primal (eliminating that primal fills their entry).
std::vector<std::vector<int>> SchurGraph(int n_dual, const BlockEntries& blocks) {
  std::vector<std::vector<int>> adj(n_dual);
  for (const auto& t : blocks.dd_entries)
    if (t[0] != t[1]) {
      adj[t[0]].push_back(t[1]);
      adj[t[1]].push_back(t[0]);
    }
  for (const auto& c : blocks.couplings)
    for (const auto& a : c)
      for (const auto& b : c)
        if (a.first != b.first) adj[a.first].push_back(b.first);
  for (auto& l : adj) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return adj;
}

// Two candidate orders of the dual nodes (order[position] = dual index); keep
// the one whose column envelope costs fewer flops. (1) By the first primal
// each multiplier touches: a problem written stage by stage (as this NMPC
// is) then interleaves each stage's multipliers, which makes S block-banded.
// (2) Reverse Cuthill-McKee on S's graph, for problems ordered otherwise.
// `no_primal` sorts the duals coupled to no primal last.
std::vector<int> DualOrder(const std::vector<std::vector<int>>& adj, const BlockEntries& blocks, int no_primal) {
  const int n_dual = static_cast<int>(adj.size());
  const int n_primal = static_cast<int>(blocks.couplings.size());
  std::vector<int> first_primal(n_dual, no_primal);
  for (int j = 0; j < n_primal; ++j)
    for (const auto& c : blocks.couplings[j]) first_primal[c.first] = std::min(first_primal[c.first], j);
  std::vector<int> by_stage(n_dual);
  std::iota(by_stage.begin(), by_stage.end(), 0);
  std::stable_sort(by_stage.begin(), by_stage.end(),
                   [&](int a, int b) { return first_primal[a] < first_primal[b]; });
  std::vector<int> rcm = ReverseCuthillMcKee(adj);
  return ColumnEnvelopeFlops(adj, by_stage) <= ColumnEnvelopeFlops(adj, rcm) ? std::move(by_stage) : std::move(rcm);
}

}  // namespace

// ---------------------------------------------------------------------------
// Primal-first elimination + dual Schur complement in envelope form.

// Symbolic analysis; immutable once built, shared by every factorisation of
// the same pattern and node classification.
struct SparseLdlt::SchurStructure {
  // Key.
  std::vector<int> col_ptr, row_idx;
  std::vector<char> primal;

  int n_dual = 0;
  std::vector<int> primal_node, primal_diag;  // node and diagonal value index of each primal
  std::vector<int> dual_node;                 // envelope position -> node
  // Couplings K(dual, primal), grouped by primal p in
  // [coupling_begin[p], coupling_begin[p + 1]) by decreasing dual position:
  // position, value index, and the envelope offset of the position's
  // column (so that S(pos_u, pos_v), pos_u ≥ pos_v, is
  // env[coupling_col[v] + pos_u]).
  std::vector<int> coupling_begin, coupling_pos, coupling_val, coupling_col;
  // Dual-dual entries: envelope index and value index.
  std::vector<int> dd_index, dd_val;
  // Column envelope of the lower triangle: column j holds rows j .. last[j]
  // contiguously from col_start[j]; last[] is non-decreasing, which makes it
  // closed under the fill of a right-looking factorisation.
  std::vector<int> last, col_start;
  long envelope = 0;

  int Index(int i, int j) const { return col_start[j] + (i - j); }  // i ≥ j

  // False when the primal block is not diagonal (or there are no duals).
  bool Build(int n, const int* cp, const int* ri, const double* values) {
    col_ptr.assign(cp, cp + n + 1);
    row_idx.assign(ri, ri + cp[n]);
    NodeSplit split;
    if (!SplitNodes(n, cp, ri, values, &split)) return false;
    BlockEntries blocks;
    if (!SplitEntries(n, cp, ri, split, &blocks)) return false;
    // Pattern of S = K_DD − K_DP H⁻¹ K_PD and an envelope-reducing order.
    const std::vector<std::vector<int>> adj = SchurGraph(n_dual, blocks);
    const std::vector<int> order = DualOrder(adj, blocks, n);
    std::vector<int> pos(n_dual);
    for (int k = 0; k < n_dual; ++k) pos[order[k]] = k;
    LayOutEnvelope(adj, order, pos);
    IndexPrimals(n, split, pos, &blocks.couplings);
    IndexDualEntries(blocks.dd_entries, pos);
    return true;
  }

  // Classifies the nodes by the sign of their diagonal (> 0: primal). False
  // when a diagonal entry is missing or no node is dual.
  bool SplitNodes(int n, const int* cp, const int* ri, const double* values, NodeSplit* s) {
    s->diag_entry.assign(n, -1);
    for (int j = 0; j < n; ++j)
      for (int e = cp[j]; e < cp[j + 1]; ++e)
        if (ri[e] == j) s->diag_entry[j] = e;
    primal.assign(n, 0);
    for (int j = 0; j < n; ++j) {
      if (s->diag_entry[j] < 0) return false;
      primal[j] = values[s->diag_entry[j]] > 0.0;
    }
    s->primal_index.assign(n, -1);
    s->dual_index.assign(n, -1);
    s->n_primal = 0;
    n_dual = 0;
    for (int j = 0; j < n; ++j) (primal[j] ? s->primal_index[j] = s->n_primal++ : s->dual_index[j] = n_dual++);
    return n_dual > 0;
  }

  // Sorts the entries into primal-dual couplings and dual-dual entries. False
  // when the primal block is not diagonal: then eliminating the primals
  // first is no longer a division by each primal's pivot.
  bool SplitEntries(int n, const int* cp, const int* ri, const NodeSplit& s, BlockEntries* b) const {
    b->couplings.resize(s.n_primal);
    for (int j = 0; j < n; ++j)
      for (int e = cp[j]; e < cp[j + 1]; ++e) {
        const int i = ri[e];
        if (primal[i] && primal[j]) {
          if (i != j) return false;  // non-diagonal primal block
        } else if (primal[i] != primal[j]) {
          const int p = primal[i] ? i : j, d = primal[i] ? j : i;
          b->couplings[s.primal_index[p]].push_back({s.dual_index[d], e});
        } else {
          b->dd_entries.push_back({s.dual_index[i], s.dual_index[j], e});
        }
      }
    return true;
  }

  // Column envelope of S in the order `order` (pos its inverse), closed under
  // fill: last[j] = max(last row of S's column j, last[j − 1]).
  void LayOutEnvelope(const std::vector<std::vector<int>>& adj, const std::vector<int>& order,
                      const std::vector<int>& pos) {
    last.resize(n_dual);
    for (int j = 0; j < n_dual; ++j) {
      int l = j;
      for (int w : adj[order[j]]) l = std::max(l, pos[w]);
      last[j] = j > 0 ? std::max(l, last[j - 1]) : l;
    }
    col_start.resize(n_dual + 1);
    col_start[0] = 0;
    for (int j = 0; j < n_dual; ++j) col_start[j + 1] = col_start[j] + (last[j] - j + 1);
    envelope = col_start[n_dual];
  }

  // The node of every envelope position, and each primal's node, diagonal
  // and couplings, the latter by decreasing position as Factorize's
  // elimination needs them (it then only touches lower entries).
  void IndexPrimals(int n, const NodeSplit& s, const std::vector<int>& pos,
                    std::vector<std::vector<std::pair<int, int>>>* couplings) {
    dual_node.assign(n_dual, -1);
    for (int j = 0; j < n; ++j)
      if (!primal[j]) dual_node[pos[s.dual_index[j]]] = j;
    primal_node.clear();
    primal_diag.clear();
    coupling_begin.assign(1, 0);
    coupling_pos.clear();
    coupling_val.clear();
    coupling_col.clear();
    for (int j = 0; j < n; ++j) {
      if (!primal[j]) continue;
      primal_node.push_back(j);
      primal_diag.push_back(s.diag_entry[j]);
      auto& c = (*couplings)[s.primal_index[j]];
      std::sort(c.begin(), c.end(), [&](const auto& a, const auto& b) { return pos[a.first] > pos[b.first]; });
      for (const auto& e : c) {
        const int p = pos[e.first];
        coupling_pos.push_back(p);
        coupling_val.push_back(e.second);
        coupling_col.push_back(col_start[p] - p);
      }
      coupling_begin.push_back(static_cast<int>(coupling_pos.size()));
    }
  }

  // Envelope index of every dual-dual entry (in the lower triangle).
  void IndexDualEntries(const std::vector<std::array<int, 3>>& dd_entries, const std::vector<int>& pos) {
    dd_index.clear();
    dd_val.clear();
    for (const auto& t : dd_entries) {
      const int a = pos[t[0]], b = pos[t[1]];
      dd_index.push_back(Index(std::max(a, b), std::min(a, b)));
      dd_val.push_back(t[2]);
    }
  }

  bool SameKey(int n, const int* cp, const int* ri, const double* values) const {
    if (static_cast<int>(col_ptr.size()) != n + 1 || !std::equal(col_ptr.begin(), col_ptr.end(), cp)) return false;
    if (!std::equal(row_idx.begin(), row_idx.end(), ri)) return false;
    for (int j = 0; j < n; ++j) {
      // The diagonal is the first entry of a lower-triangle column.
      if ((values[cp[j]] > 0.0) != static_cast<bool>(primal[j])) return false;
    }
    return true;
  }
};

// Process-wide cache of analyses. Ipopt starts a new linear solver for every
// solve, but the KKT pattern of this NMPC only changes with the contact
// schedule, which repeats every gait cycle.
class SparseLdlt::StructureCache {
 public:
  using Ptr = std::shared_ptr<const SchurStructure>;
  static StructureCache& Instance() {
    static StructureCache cache;
    return cache;
  }
  Ptr Find(int n, const int* cp, const int* ri, const double* values) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if ((*it)->SameKey(n, cp, ri, values)) {
        entries_.splice(entries_.begin(), entries_, it);  // most recently used first
        return entries_.front();
      }
    return nullptr;
  }
  void Insert(Ptr p) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.push_front(std::move(p));
    if (entries_.size() > kCapacity) entries_.pop_back();
  }

 private:
  static constexpr std::size_t kCapacity = 128;  // > distinct patterns of a gait cycle
  std::mutex mutex_;
  std::list<Ptr> entries_;
};

struct SparseLdlt::SchurNumeric {
  std::shared_ptr<const SchurStructure> s;
  std::vector<double> env;  // envelope of S, then of L (unit lower) with D on the diagonal
  std::vector<double> inv_d_primal;
  std::vector<double> coupling_values;
  mutable std::vector<double> work;

  explicit SchurNumeric(std::shared_ptr<const SchurStructure> structure) : s(std::move(structure)) {
    env.assign(s->envelope, 0.0);
    inv_d_primal.assign(s->primal_node.size(), 0.0);
    coupling_values.assign(s->coupling_pos.size(), 0.0);
    work.assign(s->n_dual, 0.0);
  }

  bool Factorize(const double* values, int* num_positive, int* num_negative) {
    const SchurStructure& st = *s;
    int pos_count = 0, neg_count = 0;
    std::fill(env.begin(), env.end(), 0.0);
    for (std::size_t k = 0; k < st.dd_index.size(); ++k) env[st.dd_index[k]] += values[st.dd_val[k]];
    // Eliminate the primal nodes: S(a, c) −= K(a, p) K(c, p) / d_p. Couplings
    // are sorted by decreasing position, so (u, v ≥ u) is a lower entry.
    for (std::size_t p = 0; p < st.primal_node.size(); ++p) {
      const double d = values[st.primal_diag[p]];
      if (!(std::isfinite(d) && d != 0.0)) return false;
      (d > 0.0 ? pos_count : neg_count)++;
      const double inv = 1.0 / d;
      inv_d_primal[p] = inv;
      const int b = st.coupling_begin[p], e = st.coupling_begin[p + 1];
      for (int u = b; u < e; ++u) coupling_values[u] = values[st.coupling_val[u]];
      for (int u = b; u < e; ++u) {
        const double ku = coupling_values[u] * inv;
        if (ku == 0.0) continue;  // e.g. the decoupled coefficients of a swing leg
        const int pu = st.coupling_pos[u];
        for (int v = u; v < e; ++v) env[st.coupling_col[v] + pu] -= ku * coupling_values[v];
      }
    }
    // Right-looking LDLᵀ of S in its column envelope: column j updates the
    // columns k of its nonzero rows, each over the contiguous rows k..last[j].
    double* const env_data = env.data();
    for (int j = 0; j < st.n_dual; ++j) {
      double* col_j = env_data + st.col_start[j];  // col_j[i] = entry (j + i, j)
      const double d = col_j[0];
      if (!(std::isfinite(d) && d != 0.0)) return false;
      (d > 0.0 ? pos_count : neg_count)++;
      const double inv = 1.0 / d;
      const int len = st.last[j] - j;
      for (int k = 1; k <= len; ++k) {
        const double lk = col_j[k] * inv;
        if (lk == 0.0) continue;
        // Column j+k holds rows j+k .. last[j+k] ⊇ j+k .. last[j].
        SubtractScaled(lk, col_j + k, env_data + st.col_start[j + k], len - k + 1);
      }
      for (int k = 1; k <= len; ++k) col_j[k] *= inv;
    }
    *num_positive = pos_count;
    *num_negative = neg_count;
    return true;
  }

  void Solve(double* rhs) const {
    const SchurStructure& st = *s;
    const int n_dual = st.n_dual;
    // y = b_D − K_DP H⁻¹ b_P
    for (int k = 0; k < n_dual; ++k) work[k] = rhs[st.dual_node[k]];
    for (std::size_t p = 0; p < st.primal_node.size(); ++p) {
      const double t = rhs[st.primal_node[p]] * inv_d_primal[p];
      for (int u = st.coupling_begin[p]; u < st.coupling_begin[p + 1]; ++u)
        work[st.coupling_pos[u]] -= coupling_values[u] * t;
    }
    // L D Lᵀ z = y, L stored by columns.
    const double* const env_data = env.data();
    for (int j = 0; j < n_dual; ++j) {
      const double* col_j = env_data + st.col_start[j];
      const int len = st.last[j] - j;
      const double zj = work[j];
      for (int i = 1; i <= len; ++i) work[j + i] -= col_j[i] * zj;
    }
    for (int j = 0; j < n_dual; ++j) work[j] /= env_data[st.col_start[j]];
    for (int j = n_dual - 1; j >= 0; --j) {
      const double* col_j = env_data + st.col_start[j];
      const int len = st.last[j] - j;
      work[j] -= Dot(col_j + 1, work.data() + j + 1, len);
    }
    // x_P = H⁻¹ (b_P − K_PD z)
    for (std::size_t p = 0; p < st.primal_node.size(); ++p) {
      double acc = rhs[st.primal_node[p]];
      for (int u = st.coupling_begin[p]; u < st.coupling_begin[p + 1]; ++u)
        acc -= coupling_values[u] * work[st.coupling_pos[u]];
      rhs[st.primal_node[p]] = acc * inv_d_primal[p];
    }
    for (int k = 0; k < n_dual; ++k) rhs[st.dual_node[k]] = work[k];
  }
};

// ---------------------------------------------------------------------------
// Fallback: simplicial LDLᵀ in AMD order.
struct SparseLdlt::General {
  using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  std::vector<int> col_ptr, row_idx;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  Eigen::Map<const SpMat> Matrix(int n, const double* values) const {
    return {n, n, static_cast<int>(row_idx.size()), col_ptr.data(), row_idx.data(), values};
  }
};

SparseLdlt::SparseLdlt() = default;
SparseLdlt::~SparseLdlt() = default;

void SparseLdlt::Analyze(int n, const int* col_ptr, const int* row_idx, const double* values) {
  TRACER_CHECK(n > 0);
  n_ = n;
  general_.reset();
  schur_.reset();
  StructureCache& cache = StructureCache::Instance();
  std::shared_ptr<const SchurStructure> structure = cache.Find(n, col_ptr, row_idx, values);
  if (structure) {
    ++g_cache_hits;
  } else {
    auto built = std::make_shared<SchurStructure>();
    if (built->Build(n, col_ptr, row_idx, values)) {
      structure = built;
      cache.Insert(structure);
    }
  }
  if (structure) {
    method_ = Method::kPrimalSchur;
    schur_ = std::make_unique<SchurNumeric>(std::move(structure));
    return;
  }
  method_ = Method::kGeneralSparse;
  general_ = std::make_unique<General>();
  general_->col_ptr.assign(col_ptr, col_ptr + n + 1);
  general_->row_idx.assign(row_idx, row_idx + col_ptr[n]);
  general_->ldlt.analyzePattern(general_->Matrix(n, values));
}

bool SparseLdlt::Factorize(const double* values) {
  if (method_ == Method::kPrimalSchur) return schur_->Factorize(values, &num_positive_, &num_negative_);
  general_->ldlt.factorize(general_->Matrix(n_, values));
  if (general_->ldlt.info() != Eigen::Success) return false;
  const auto& d = general_->ldlt.vectorD();
  num_positive_ = num_negative_ = 0;
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(d(i)) || d(i) == 0.0) return false;
    (d(i) > 0.0 ? num_positive_ : num_negative_)++;
  }
  return true;
}

void SparseLdlt::Solve(double* rhs) const {
  if (method_ == Method::kPrimalSchur) {
    schur_->Solve(rhs);
    return;
  }
  Eigen::Map<Eigen::VectorXd> b(rhs, n_);
  b = general_->ldlt.solve(b);
}

long SparseLdlt::envelope_size() const { return schur_ ? schur_->s->envelope : 0; }

long SparseLdlt::analysis_cache_hits() { return g_cache_hits.load(); }

}  // namespace tracer::nmpc
