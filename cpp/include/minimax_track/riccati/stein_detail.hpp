// Internals of SteinSolver (riccati/stein*.cpp), not part of the API: the sweeps' size limit
// and the two loops every sweep is made of.
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {
namespace stein_detail {

// Ranges of at most this many rows and columns are swept block by block; larger ones are
// split in halves whose coupling is a matrix product (gemm). At and below it (the quadrotor's
// n = 14) the solve is the plain sweep.
constexpr long kSweepRows = 32;

// y += alpha x over len entries: the sweeps' updates as plain loops over contiguous column
// segments. As Eigen products of dynamic size, each (rest x 2) x (2 x 1) update went to
// Eigen's GEMM with its packing (at n = 100 that was most of a solve).
inline void axpy(double* y, const double* x, double alpha, long len) {
  for (long k = 0; k < len; ++k) y[k] += alpha * x[k];
}

// (Y M)(row, col) over the q <= 2 entries Y(row, c .. c+q) M(c .. c+q, col): a solved block
// times a diagonal block, summed in the order of the Eigen product it replaces.
inline double block_product(const Mat& Y, long row, long c, const Mat& M, long col, long q) {
  double s = Y(row, c) * M(c, col);
  if (q == 2) s += Y(row, c + 1) * M(c + 1, col);
  return s;
}

}  // namespace stein_detail
}  // namespace mt
