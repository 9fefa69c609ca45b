// A small dense matrix stored for fast matrix-vector products in the simulation loop.
// At the loop's sizes (tens of rows) Eigen's general GEMV spends most of its time on
// remainder handling; storing the columns padded to a multiple of 4 rows, in panels of at
// most 32 rows, lets a kernel keep a panel's whole result in registers. On x86-64 with
// GCC or Clang the kernel is compiled twice (AVX2+FMA and baseline) and chosen at load
// time from the CPU's features, so the binary stays portable.
#pragma once

#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

class PackedMatrix {
 public:
  PackedMatrix() = default;
  explicit PackedMatrix(const Mat& M);

  long rows() const { return rows_; }
  long cols() const { return cols_; }
  /// y[0 .. rows()) = M x, nothing else written. x has cols() entries; y must not overlap x.
  /// The order of the sums is fixed by the shape alone, so results do not depend on memory
  /// alignment or threads (the AVX2 and baseline kernels may differ by rounding: FMA).
  void apply(const double* x, double* y) const;
  /// y[l] = M x[l] for l < lanes, each bit for bit what apply(x[l], y[l]) writes: the
  /// lanes (simulations run in lockstep) share the loads of M, in groups of up to 4. No
  /// y[l] may overlap any x[l'] or another y[l'].
  void apply_lanes(const double* const* x, double* const* y, int lanes) const;

 private:
  static constexpr long kPanelBlocks = 8;  // 8 blocks of 4 rows: 8 of the 16 AVX registers
  long rows_ = 0, cols_ = 0, blocks_ = 0;
  // Panels of kPanelBlocks blocks of rows (the last one smaller), one after the other, each
  // column-major with leading dimension 4 x its blocks.
  std::vector<double> data_;
};

}  // namespace mt
