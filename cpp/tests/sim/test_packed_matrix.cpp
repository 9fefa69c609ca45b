// PackedMatrix: y = M x for every shape the kernels dispatch on (1..8 blocks per panel,
// several panels, odd row counts, zero columns), exactly rows() entries written, and the
// same result from an unaligned input; apply_lanes gives each lane apply's bits exactly.
#include "check.hpp"

#include <cmath>
#include <vector>

#include "minimax_track/sim/packed_matrix.hpp"

using mt::Mat;
using mt::Vec;

MT_TEST_MAIN {
  const double kCanary = 12345.0;
  int shapes = 0;
  for (long rows = 1; rows <= 75; rows += (rows < 36 ? 1 : 13)) {
    for (long cols : {0L, 1L, 2L, 3L, 7L, 31L, 52L}) {
      const Mat M = Mat::Random(rows, cols);
      const Vec x = Vec::Random(cols);
      const mt::PackedMatrix P(M);
      CHECK(P.rows() == rows && P.cols() == cols);
      // Output with canaries on both sides: nothing outside [0, rows) may change.
      std::vector<double> out(std::size_t(rows + 8), kCanary);
      // Input at an odd offset (not 32-byte aligned): the kernels must not assume alignment.
      std::vector<double> in(std::size_t(cols + 1));
      for (long j = 0; j < cols; ++j) in[std::size_t(j + 1)] = x(j);
      P.apply(in.data() + 1, out.data() + 4);
      const Vec ref = M * x;
      // Tolerance: a different summation order (partial sums, FMA) of at most 52 products
      // of numbers below 1 in magnitude differs by a few ulps of the column sums.
      double err = 0;
      for (long i = 0; i < rows; ++i) err = std::fmax(err, std::fabs(out[std::size_t(i + 4)] - ref(i)));
      CHECK(err <= 1e-13 * std::fmax(1.0, double(cols)));
      for (int i = 0; i < 4; ++i) CHECK(out[std::size_t(i)] == kCanary);
      for (long i = rows + 4; i < rows + 8; ++i) CHECK(out[std::size_t(i)] == kCanary);
      // The same bits again, and from an aligned copy of the input into an output at
      // another offset: nothing may depend on where the data lies.
      std::vector<double> again(std::size_t(rows + 8), kCanary);
      P.apply(in.data() + 1, again.data() + 4);
      for (long i = 0; i < rows; ++i) CHECK(again[std::size_t(i + 4)] == out[std::size_t(i + 4)]);
      Vec aligned = x;  // Eigen's heap storage is 16-byte aligned
      Vec shifted = Vec::Constant(rows + 1, kCanary);
      P.apply(aligned.data(), shifted.data() + 1);
      for (long i = 0; i < rows; ++i) CHECK(shifted(i + 1) == out[std::size_t(i + 4)]);
      CHECK(shifted(0) == kCanary);
      // Lanes: 1..7 (groups of 4, 2 and a single one), each lane at its own odd offset, must
      // write exactly apply's bits and nothing outside its rows (the simulator's lockstep
      // Monte Carlo relies on realisation i being the same run either way).
      for (int lanes = 1; lanes <= 7; ++lanes) {
        std::vector<std::vector<double>> xin(lanes), yout(lanes);
        std::vector<const double*> xs(lanes);
        std::vector<double*> ys(lanes);
        for (int l = 0; l < lanes; ++l) {
          const Vec xl = Vec::Random(cols);
          xin[l].assign(std::size_t(cols + l + 1), 0.0);
          for (long j = 0; j < cols; ++j) xin[l][std::size_t(j + l + 1)] = xl(j);
          yout[l].assign(std::size_t(rows + 8), kCanary);
          xs[l] = xin[l].data() + l + 1;
          ys[l] = yout[l].data() + 3;
        }
        P.apply_lanes(xs.data(), ys.data(), lanes);
        for (int l = 0; l < lanes; ++l) {
          std::vector<double> one(std::size_t(rows), 0.0);
          P.apply(xs[l], one.data());
          for (long i = 0; i < rows; ++i) CHECK(ys[l][i] == one[std::size_t(i)]);
          for (int i = 0; i < 3; ++i) CHECK(yout[l][std::size_t(i)] == kCanary);
          for (long i = rows + 3; i < rows + 8; ++i) CHECK(yout[l][std::size_t(i)] == kCanary);
        }
      }
      ++shapes;
    }
  }
  CHECK(shapes > 200);
  return mt_test::report();
}
