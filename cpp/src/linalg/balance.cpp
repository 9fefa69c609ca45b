#include "minimax_track/linalg/balance.hpp"

#include <cmath>

namespace mt {

Vec balancing_scales(const Mat& A) {
  const long n = A.rows();
  Vec d = Vec::Ones(n);
  Mat Ab = A;
  for (int sweep = 0; sweep < 100; ++sweep) {  // converges in a few sweeps; capped anyway
    bool changed = false;
    for (long i = 0; i < n; ++i) {
      const double aii = Ab(i, i) * Ab(i, i);
      double c = std::sqrt(std::max(0.0, Ab.col(i).squaredNorm() - aii));
      double r = std::sqrt(std::max(0.0, Ab.row(i).squaredNorm() - aii));
      if (c == 0.0 || r == 0.0) continue;
      const double before = c + r;
      double f = 1.0;
      while (c < 0.5 * r && f < 1e150) c *= 2.0, r *= 0.5, f *= 2.0;
      while (c >= 2.0 * r && f > 1e-150) c *= 0.5, r *= 2.0, f *= 0.5;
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

}  // namespace mt
