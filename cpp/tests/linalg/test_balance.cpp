// balancing_scales: D^-1 A D of a matrix graded over 1e-100 .. 1e100 comes back to entries of
// order one (its eigenvalues then computable to working accuracy), including states whose
// off-diagonal part is far below their diagonal entry.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "check.hpp"
#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "support.hpp"

using mt::Mat;
using mt::Vec;

MT_TEST_MAIN {
  std::mt19937 gen(11);
  for (int trial = 0; trial < 20; ++trial) {
    const long n = 3 + trial % 6;
    const Mat A = mt_test::random_stable(n, gen, 0.5);
    Vec g(n);
    std::uniform_int_distribution<int> exponent(-50, 50);
    for (long i = 0; i < n; ++i) g(i) = std::pow(10.0, exponent(gen));
    const Mat S = g.asDiagonal() * A * g.cwiseInverse().asDiagonal();  // eigenvalues of A
    const Vec d = mt::balancing_scales(S);
    // Powers of two: the similarity is exact.
    for (long i = 0; i < n; ++i) {
      int e = 0;
      CHECK(std::frexp(d(i), &e) == 0.5);
    }
    const Mat Sb = d.cwiseInverse().asDiagonal() * S * d.asDiagonal();
    // Balanced to within the factors of 2 of the scales and A's own spread (entries of a
    // Gaussian 0.5-radius matrix are O(1)): 1e3 leaves room, 1e100 was the failure (the rows
    // whose off-diagonal norm cancelled against the diagonal were never scaled).
    CHECK(Sb.cwiseAbs().maxCoeff() <= 1e3 * A.cwiseAbs().maxCoeff());
    // And the spectral radius of the balanced matrix is A's, to a few eps of ||A||.
    CHECK(std::abs(mt::spectral_radius(Sb) - 0.5) <= 1e-12);
  }
  // A diagonal matrix (no off-diagonal entries) and an empty one are left alone.
  CHECK(mt::balancing_scales(Mat::Identity(4, 4) * 3.0).isOnes(0));
  CHECK(mt::balancing_scales(Mat(0, 0)).size() == 0);
  // The scales stay finite (each sweep's step was capped at 1e150, their product was not):
  // the tridiagonal matrix with r above and 1/r below its diagonal (similar to the one with
  // ones, eigenvalues 2 cos(k pi / 6): 0, +-1, +-sqrt(3)) drove d to Inf and D^-1 A D to NaN at
  // r = 1e150, n = 5. Now d stays within 1e+-290 (as LAPACK's dgebal) and the eigenvalues
  // come out right (to 1e-12: rounding of the balanced matrix, whose entries are about 1).
  for (double r : {1e100, 1e150}) {
    const long n = 5;
    Mat T = Mat::Zero(n, n);
    for (long i = 0; i + 1 < n; ++i) T(i, i + 1) = r, T(i + 1, i) = 1.0 / r;
    const Vec d = mt::balancing_scales(T);
    CHECK(d.allFinite() && d.maxCoeff() <= 1e290 && d.minCoeff() >= 1e-290);
    mt::CVec ev = mt::eigenvalues(T, "T");
    std::vector<double> re;
    for (long i = 0; i < n; ++i) {
      CHECK(std::abs(ev(i).imag()) <= 1e-12);
      re.push_back(ev(i).real());
    }
    std::sort(re.begin(), re.end());
    const double want[5] = {-std::sqrt(3.0), -1.0, 0.0, 1.0, std::sqrt(3.0)};
    for (long i = 0; i < n; ++i) CHECK(std::abs(re[i] - want[i]) <= 1e-12);
  }
  return mt_test::report();
}
