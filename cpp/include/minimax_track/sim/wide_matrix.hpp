// A matrix of few rows and many columns (the preview law's FIR on the window of references,
// m x (Np+1) r) stored for fast matrix-vector products. PackedMatrix's column kernels load
// a column and broadcast one entry of x per multiply-add; with a single block of rows that
// is two loads per multiply-add and the loop runs at the load ports' pace. Here each row is
// stored contiguously and four rows share every load of x: y_i = sum of row_i . x in vectors
// of 4 columns, two partial sums per row (8 independent chains for 4 rows), so a row block
// costs 5 loads per 4 multiply-adds. Compiled for AVX2+FMA and baseline x86-64 like
// PackedMatrix and chosen at load time. Rows start on 64-byte boundaries (a vector load
// that straddles two cache lines costs two: measured 2.7x on the whole product).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// Index of the first 64-byte aligned double at or after p (p 8-byte aligned): so that a
/// buffer of 8 extra doubles can start its data on a cache line.
inline long aligned_offset(const double* p) {
  return long((64 - reinterpret_cast<std::uintptr_t>(p) % 64) % 64 / sizeof(double));
}

class WideMatrix {
 public:
  WideMatrix() = default;
  explicit WideMatrix(const Mat& M);

  long rows() const { return rows_; }
  long cols() const { return cols_; }
  /// y[0 .. rows()) = M x, nothing else written. x has cols() entries; y must not overlap x.
  /// The order of the sums is fixed by the shape alone (as PackedMatrix's).
  void apply(const double* x, double* y) const;

 private:
  long rows_ = 0, cols_ = 0, ld_ = 0, offset_ = 0;
  // Row-major from data_[offset_] (64-byte aligned when allocated; a copy keeps the offset,
  // so it stays right, if perhaps slower), leading dimension ld_ = cols_ rounded up to 8.
  std::vector<double> data_;
};

}  // namespace mt
