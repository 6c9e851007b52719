#pragma once
// Sparsity declared once, values written through checked block handles.
//
// A derivative matrix (constraint Jacobian, Lagrangian Hessian) is declared
// at setup as a list of dense or diagonal blocks. The triplet structure Ipopt
// asks for is generated from that list once; each evaluation writes values
// through the handles returned at declaration. A write whose shape differs
// from its declaration throws InvariantError (Release builds too), so a value
// can never land outside the declared pattern.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/check.h"

namespace tracer::nmpc {

class BlockSparsity {
 public:
  enum class Shape { kDense, kDiagonal };
  struct Handle {
    int index = -1;
  };

  /// Declares a dense rows×cols block with top-left entry (row0, col0).
  Handle AddDense(int row0, int col0, int rows, int cols);
  /// Declares the diagonal of a size×size block with top-left entry (row0, col0).
  Handle AddDiagonal(int row0, int col0, int size);

  int num_nonzeros() const { return num_nonzeros_; }
  /// Row and column of every nonzero, in value order (blocks in declaration
  /// order, dense blocks row-major).
  void Structure(int* rows, int* cols) const;

  /// Writes a dense block; `values` is the full nonzero buffer.
  template <class Derived>
  void Write(Handle h, const Eigen::MatrixBase<Derived>& block, double* values) const {
    const Block& b = Checked(h, Shape::kDense, block.rows(), block.cols());
    double* out = values + b.offset;
    for (int r = 0; r < b.rows; ++r)
      for (int c = 0; c < b.cols; ++c) *out++ = block(r, c);
  }
  /// Writes a diagonal block from its diagonal entries.
  template <class Derived>
  void WriteDiagonal(Handle h, const Eigen::MatrixBase<Derived>& diagonal, double* values) const {
    const Block& b = Checked(h, Shape::kDiagonal, diagonal.size(), diagonal.size());
    for (int i = 0; i < b.rows; ++i) values[b.offset + i] = diagonal(i);
  }
  /// Writes every entry of a diagonal block with the same value.
  void WriteDiagonalConstant(Handle h, double value, double* values) const;

 private:
  struct Block {
    Shape shape;
    int row0, col0, rows, cols, offset;
  };
  const Block& Checked(Handle h, Shape shape, Eigen::Index rows, Eigen::Index cols) const;

  std::vector<Block> blocks_;
  int num_nonzeros_ = 0;
};

}  // namespace tracer::nmpc
