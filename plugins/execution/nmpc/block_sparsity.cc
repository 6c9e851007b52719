#include "plugins/execution/nmpc/block_sparsity.h"

namespace tracer::nmpc {

BlockSparsity::Handle BlockSparsity::AddDense(int row0, int col0, int rows, int cols) {
  TRACER_CHECK(row0 >= 0 && col0 >= 0 && rows > 0 && cols > 0);
  blocks_.push_back({Shape::kDense, row0, col0, rows, cols, num_nonzeros_});
  num_nonzeros_ += rows * cols;
  return {static_cast<int>(blocks_.size()) - 1};
}

BlockSparsity::Handle BlockSparsity::AddDiagonal(int row0, int col0, int size) {
  TRACER_CHECK(row0 >= 0 && col0 >= 0 && size > 0);
  blocks_.push_back({Shape::kDiagonal, row0, col0, size, size, num_nonzeros_});
  num_nonzeros_ += size;
  return {static_cast<int>(blocks_.size()) - 1};
}

void BlockSparsity::Structure(int* rows, int* cols) const {
  for (const Block& b : blocks_) {
    int k = b.offset;
    if (b.shape == Shape::kDense) {
      for (int r = 0; r < b.rows; ++r)
        for (int c = 0; c < b.cols; ++c, ++k) {
          rows[k] = b.row0 + r;
          cols[k] = b.col0 + c;
        }
    } else {
      for (int i = 0; i < b.rows; ++i, ++k) {
        rows[k] = b.row0 + i;
        cols[k] = b.col0 + i;
      }
    }
  }
}

void BlockSparsity::WriteDiagonalConstant(Handle h, double value, double* values) const {
  TRACER_CHECK(h.index >= 0 && h.index < static_cast<int>(blocks_.size()));
  const Block& b = blocks_[h.index];
  const Block& checked = Checked(h, Shape::kDiagonal, b.rows, b.rows);
  for (int i = 0; i < checked.rows; ++i) values[checked.offset + i] = value;
}

const BlockSparsity::Block& BlockSparsity::Checked(Handle h, Shape shape, Eigen::Index rows,
                                                   Eigen::Index cols) const {
  TRACER_CHECK_MSG(h.index >= 0 && h.index < static_cast<int>(blocks_.size()),
                   "unknown sparsity block " << h.index);
  const Block& b = blocks_[h.index];
  TRACER_CHECK_MSG(b.shape == shape && b.rows == rows && b.cols == cols,
                   "write of a " << rows << "x" << cols << (shape == Shape::kDense ? " dense" : " diagonal")
                                 << " block into declared " << b.rows << "x" << b.cols
                                 << (b.shape == Shape::kDense ? " dense" : " diagonal") << " block "
                                 << h.index << " at (" << b.row0 << ", " << b.col0 << ")");
  return b;
}

}  // namespace tracer::nmpc
