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
  return mt_test::report();
}
