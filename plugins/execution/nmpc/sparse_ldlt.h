#pragma once
// Sparse LDLᵀ without pivoting for the symmetric quasi-definite KKT systems
// of an interior-point method,
//   K = [ H  Jᵀ ]   H ≻ 0 (primal: Hessian + barrier + δx),
//       [ J  −C ]   C ⪰ 0 (dual: constraint regularisation δc).
// Two methods, chosen at Analyze from the pattern and the signs of the
// diagonal:
//
//  * kPrimalSchur, when the primal block H is diagonal (a Gauss-Newton
//    Hessian of a least-squares cost): eliminate every primal node first,
//    S = −C − J H⁻¹ Jᵀ, then factor S right-looking in its column envelope.
//    The dual nodes are ordered by the first primal each touches (for a
//    problem written stage by stage this interleaves each stage's
//    multipliers) or by reverse Cuthill-McKee, whichever envelope costs
//    fewer flops. For an optimal-control problem S is block-banded in time
//    (multipliers of stage k couple only to stages k ± 1), so this is a
//    stage-structured factorisation in O(N·b²), found from the matrix alone.
//    No pivot is the bare regularisation δc (each is formed after all the
//    updates it depends on), so the accuracy matches a pivoting solver.
//  * kGeneralSparse otherwise: simplicial LDLᵀ in an approximate minimum
//    degree order (Eigen), which may pivot on small dual entries.
//
// Without pivoting the factorisation exists in any order when K is
// quasi-definite, and the signs of D give the inertia (Sylvester's law).

#include <memory>
#include <mutex>
#include <vector>

namespace tracer::nmpc {

class SparseLdlt {
 public:
  enum class Method { kPrimalSchur, kGeneralSparse };

  SparseLdlt();
  ~SparseLdlt();
  SparseLdlt(const SparseLdlt&) = delete;
  SparseLdlt& operator=(const SparseLdlt&) = delete;

  /// Pattern of the lower triangle in compressed-column form, 0-based, row
  /// indices sorted within each column, every diagonal entry present. The
  /// values classify nodes (diagonal > 0: primal); the pattern is copied.
  void Analyze(int n, const int* col_ptr, const int* row_idx, const double* values);

  /// Numerical factorisation of values laid out as in Analyze. Returns false
  /// when a pivot is zero or not finite.
  bool Factorize(const double* values);

  /// Solves K x = b in place (after a successful Factorize).
  void Solve(double* rhs) const;

  int dimension() const { return n_; }
  Method method() const { return method_; }
  /// Stored entries of the dual Schur complement's envelope (kPrimalSchur only).
  long envelope_size() const;
  /// Number of analyses served from the process-wide pattern cache so far.
  static long analysis_cache_hits();
  int num_positive_pivots() const { return num_positive_; }
  int num_negative_pivots() const { return num_negative_; }

 private:
  struct SchurStructure;  // result of the symbolic analysis, shared through a cache
  struct SchurNumeric;
  struct General;
  class StructureCache;
  int n_ = 0;
  Method method_ = Method::kGeneralSparse;
  std::unique_ptr<SchurNumeric> schur_;
  std::unique_ptr<General> general_;
  int num_positive_ = 0;
  int num_negative_ = 0;
};

}  // namespace tracer::nmpc
