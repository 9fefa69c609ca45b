// WideMatrix: y = M x for row counts 1..9 (full and partial groups of 4 rows) and column
// counts around the vector groups of 8, exactly rows() entries written, the same bits from
// an unaligned input and on a repeat.
#include "check.hpp"

#include <cmath>
#include <vector>

#include "minimax_track/sim/wide_matrix.hpp"

using mt::Mat;
using mt::Vec;

MT_TEST_MAIN {
  const double kCanary = 12345.0;
  int shapes = 0;
  for (long rows = 1; rows <= 9; ++rows) {
    for (long cols : {0L, 1L, 7L, 8L, 9L, 17L, 644L}) {
      const Mat M = Mat::Random(rows, cols);
      const Vec x = Vec::Random(cols);
      const mt::WideMatrix W(M);
      CHECK(W.rows() == rows && W.cols() == cols);
      std::vector<double> out(std::size_t(rows + 8), kCanary), in(std::size_t(cols + 1));
      for (long j = 0; j < cols; ++j) in[std::size_t(j + 1)] = x(j);
      W.apply(in.data() + 1, out.data() + 4);  // input off 32-byte alignment
      const Vec ref = M * x;
      // Another summation order of at most 644 products of numbers below 1: a few ulps of
      // the sums per product.
      double err = 0;
      for (long i = 0; i < rows; ++i) err = std::fmax(err, std::fabs(out[std::size_t(i + 4)] - ref(i)));
      CHECK(err <= 1e-15 * std::fmax(1.0, double(cols)));
      for (int i = 0; i < 4; ++i) CHECK(out[std::size_t(i)] == kCanary);
      for (long i = rows + 4; i < rows + 8; ++i) CHECK(out[std::size_t(i)] == kCanary);
      Vec aligned = x, again = Vec::Zero(rows);
      W.apply(aligned.data(), again.data());
      for (long i = 0; i < rows; ++i) CHECK(again(i) == out[std::size_t(i + 4)]);
      ++shapes;
    }
  }
  CHECK(shapes == 63);
  return mt_test::report();
}
