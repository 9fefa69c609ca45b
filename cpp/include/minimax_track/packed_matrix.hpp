// A small dense matrix stored for fast matrix-vector products in the simulation loop.
// At the loop's sizes (tens of rows) Eigen's general GEMV spends most of its time on
// remainder handling; storing the columns padded to a multiple of 4 rows lets a kernel keep
// the whole result in registers. On x86-64 with GCC/Clang the kernel is compiled twice
// (AVX2 and baseline) and chosen at load time, so the binary stays portable.
#pragma once

#include <vector>

#include "minimax_track/linalg.hpp"

namespace mt {

class PackedMatrix {
 public:
  PackedMatrix() = default;
  explicit PackedMatrix(const Mat& M);

  long rows() const { return rows_; }
  long cols() const { return cols_; }
  /// rows() rounded up to a multiple of 4: the size of the output buffer of apply().
  long padded_rows() const { return 4 * blocks_; }

  /// y[0 .. padded_rows()) = M x (the padding entries get 0). x has cols() entries.
  /// Sums run over the columns in order, so results do not depend on memory alignment or
  /// threads (the AVX2 and baseline kernels may differ by rounding: FMA).
  void apply(const double* x, double* y) const;

 private:
  long rows_ = 0, cols_ = 0, blocks_ = 0;
  std::vector<double> data_;  // column-major, leading dimension 4 * blocks_
};

}  // namespace mt
