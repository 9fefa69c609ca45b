// The small helpers of linalg.hpp: all_finite's fast path (a sum) and its fallback.
#include <cmath>
#include <limits>

#include "check.hpp"
#include "minimax_track/linalg/linalg.hpp"

using mt::Mat;

MT_TEST_MAIN {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Mat A = Mat::Constant(3, 4, 0.5);
  CHECK(mt::all_finite(A) && mt::all_finite(Mat(0, 0)));
  // Finite entries whose sum overflows: the entries decide, not the sum.
  CHECK(mt::all_finite(Mat::Constant(3, 3, 1e308)));
  for (double bad : {nan, inf, -inf}) {
    Mat B = A;
    B(2, 3) = bad;
    CHECK(!mt::all_finite(B));
  }
  // +Inf and -Inf: the sum is NaN, still refused.
  Mat C = A;
  C(0, 0) = inf;
  C(1, 1) = -inf;
  CHECK(!mt::all_finite(C));
  // frobenius_norm: norm() where its squares stay in range (the same bits), stableNorm()
  // where they overflow or underflow.
  {
    const Mat M = Mat::Constant(2, 3, 0.5);
    CHECK(mt::frobenius_norm(M) == M.norm());
    const double exact = std::sqrt(6.0) * 0.5;
    for (double s : {1e200, 1e-200, 1e300}) {
      const double v = mt::frobenius_norm(M * s);
      CHECK(std::isfinite(v) && std::abs(v / s - exact) <= 1e-15 * exact);
    }
    CHECK(mt::frobenius_norm(Mat::Zero(3, 3)) == 0.0 && mt::frobenius_norm(Mat(0, 0)) == 0.0);
  }
  return mt_test::report();
}
