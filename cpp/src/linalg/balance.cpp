#include "minimax_track/linalg/balance.hpp"

#include <algorithm>
#include <cmath>

namespace mt {

namespace {

// The 2-norm of v without its entry i, summed apart (not ||v||^2 - v_i^2: beside a diagonal
// entry of 0.1 an off-diagonal part of 1e-76 cancelled to 0 and the state was never scaled)
// and without over- or underflow. (stableNorm and hypot throughout were half of
// eigenvalues() at n = 14 for a badly scaled matrix.)
template <class V>
double off_diagonal_norm(const V& v, long i) {
  const double a = frobenius_norm(v.head(i)), b = frobenius_norm(v.tail(v.size() - i - 1));
  const double big = std::max(a, b);
  return big < 1e150 && big > 1e-150 ? std::sqrt(a * a + b * b) : std::hypot(a, b);
}

// LAPACK's dgebal stops at safe_min / eps ~ 2e-292 and its inverse; so does this, just inside.
constexpr double kMaxScale = 1e290;

}  // namespace

Vec balancing_scales(const Mat& A) {
  const long n = A.rows();
  Vec d = Vec::Ones(n);
  Mat Ab = A;
  for (int sweep = 0; sweep < 100; ++sweep) {  // converges in a few sweeps; capped anyway
    bool changed = false;
    for (long i = 0; i < n; ++i) {
      double c = off_diagonal_norm(Ab.col(i), i);
      double r = off_diagonal_norm(Ab.row(i), i);
      if (c == 0.0 || r == 0.0) continue;
      const double before = c + r;
      // The scale itself stays within kMaxScale over all sweeps (each step was capped, the
      // product was not: a tridiagonal matrix with 1e150 and 1e-150 off its diagonal drove
      // it to Inf and the balanced matrix to NaN).
      double f = 1.0;
      while (c < 0.5 * r && 2.0 * d(i) * f <= kMaxScale) c *= 2.0, r *= 0.5, f *= 2.0;
      while (c >= 2.0 * r && 0.5 * d(i) * f >= 1.0 / kMaxScale) c *= 0.5, r *= 2.0, f *= 0.5;
      if (c + r < 0.95 * before) {  // LAPACK's factor: stop on small gains
        d(i) *= f;
        Ab.col(i) *= f;
        Ab.row(i) /= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

Mat balanced(const Mat& A, Vec& d) {
  d = balancing_scales(A);
  Mat Ab = d.cwiseInverse().asDiagonal() * A * d.asDiagonal();
  if (all_finite(Ab)) return Ab;
  d.setOnes();
  return A;
}

double balanced_condition_estimate(const Mat& M) {
  const double given = condition_estimate(M);
  Vec d;
  const Mat Mb = balanced(M, d);
  return d.isOnes() ? given : std::min(given, condition_estimate(Mb));
}

}  // namespace mt
