// libtracer_nmpc_ldlt.so: the Pardiso entry points Ipopt 3.11 loads at run
// time (`linear_solver pardiso`), served by SparseLdlt. Only what Ipopt's
// PardisoSolverInterface uses is implemented:
//   phase 11   analysis (once per sparsity pattern)
//   phase 22   numerical factorisation; inertia in iparm[21] (+) / iparm[22] (−);
//              error −4 on a zero pivot (Ipopt then perturbs the matrix)
//   phase 33   solve; the solution overwrites b (Ipopt sets iparm[5] = 1)
//   phase −1   release
// The matrix arrives as the upper triangle in 1-based CSR, which read as
// compressed columns is the lower triangle: no transpose is needed.

#include <algorithm>
#include <cstring>
#include <vector>

#include "plugins/execution/nmpc/sparse_ldlt.h"

namespace {

struct Handle {
  tracer::nmpc::SparseLdlt ldlt;
  std::vector<int> col_ptr, row_idx;  // 0-based copies of ia/ja
  bool analysed = false;
};

Handle*& HandleOf(void** pt) { return *reinterpret_cast<Handle**>(pt); }

constexpr int kErrorInput = -1;
constexpr int kErrorMemory = -2;
constexpr int kErrorZeroPivot = -4;

}  // namespace

extern "C" {

__attribute__((visibility("default"))) void pardisoinit(void* pt, const int* /*mtype*/, const int* /*solver*/,
                                                        int* iparm, double* dparm, int* error) {
  std::memset(pt, 0, 64 * sizeof(void*));
  std::fill(iparm, iparm + 64, 0);
  if (dparm != nullptr) std::fill(dparm, dparm + 64, 0.0);
  if (error != nullptr) *error = 0;
}

__attribute__((visibility("default"))) void pardiso(void** pt, const int* /*maxfct*/, const int* /*mnum*/,
                                                    const int* mtype, const int* phase, const int* n,
                                                    const double* a, const int* ia, const int* ja,
                                                    const int* /*perm*/, const int* nrhs, int* iparm,
                                                    const int* /*msglvl*/, double* b, double* x, int* error,
                                                    double* /*dparm*/) {
  *error = 0;
  try {
    Handle*& h = HandleOf(pt);
    if (*phase == -1 || *phase == 0) {
      delete h;
      h = nullptr;
      return;
    }
    if (*mtype != -2) {  // real symmetric indefinite is all Ipopt asks for
      *error = kErrorInput;
      return;
    }
    if (h == nullptr) h = new Handle;
    const int dim = *n;
    const int p = *phase;
    if (p == 11 || p == 12 || p == 13) {
      h->col_ptr.resize(dim + 1);
      for (int i = 0; i <= dim; ++i) h->col_ptr[i] = ia[i] - 1;
      h->row_idx.resize(h->col_ptr[dim]);
      for (int k = 0; k < h->col_ptr[dim]; ++k) h->row_idx[k] = ja[k] - 1;
      h->ldlt.Analyze(dim, h->col_ptr.data(), h->row_idx.data(), a);
      h->analysed = true;
    }
    if (p == 12 || p == 13 || p == 22 || p == 23) {
      if (!h->analysed) {
        *error = kErrorInput;
        return;
      }
      if (!h->ldlt.Factorize(a)) {
        *error = kErrorZeroPivot;
        return;
      }
      iparm[13] = 0;  // no perturbed pivots
      iparm[21] = h->ldlt.num_positive_pivots();
      iparm[22] = h->ldlt.num_negative_pivots();
    }
    if (p == 13 || p == 23 || p == 33) {
      const bool overwrite_rhs = iparm[5] != 0;
      for (int r = 0; r < *nrhs; ++r) {
        double* col = b + static_cast<long>(r) * dim;
        if (overwrite_rhs) {
          h->ldlt.Solve(col);
        } else {
          double* out = x + static_cast<long>(r) * dim;
          std::copy(col, col + dim, out);
          h->ldlt.Solve(out);
        }
      }
      iparm[6] = 0;  // no iterative refinement steps
    }
  } catch (const std::bad_alloc&) {
    *error = kErrorMemory;
  } catch (...) {
    *error = kErrorInput;
  }
}

}  // extern "C"
