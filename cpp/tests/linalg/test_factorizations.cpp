// LU and Cholesky behind plain classes (linalg/factorizations.hpp), each solve checked by its
// residual, the transposed and vector solves against the plain ones, and the storage order
// that keeps Eigen's rounding (the *_rhs_transposed results are row-major, as Eigen's
// temporaries were). That the call sites round exactly as the Eigen expressions they replaced
// was checked by hashing the designs' results before and after; a bit-for-bit comparison here
// would instantiate each Eigen factorisation again, ~11 s of this file's compile time.
#include <cmath>
#include <complex>
#include <limits>
#include <random>

#include "check.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "support.hpp"

using mt::CMat;
using mt::Mat;

namespace {

// Backward-stable solves of matrices of size 9: residuals of a few n eps ||A|| ||X||, far
// below 1e-12 (~500 n eps). Two solutions of one system differ by up to cond(A) times that:
// the comparisons between them scale it by the measured condition estimate.
constexpr double kFactorTol = 1e-12;

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(11);
  const long n = 9;
  const Mat A = mt_test::gaussian(n, n, gen) + 6.0 * Mat::Identity(n, n);
  const Mat B = mt_test::gaussian(n, 3, gen), Bt = B.transpose();

  // LU: A X = B, A X = B' for B given as 3 x n, the inverse, and the factors' product.
  const mt::Lu lu(A);
  CHECK(lu.rcond() > 1e-3 && lu.rcond() <= 1.0);  // the diagonal shift keeps A well conditioned
  const double forward = kFactorTol / lu.rcond();
  const Mat X = lu.solve(B);
  CHECK((A * X - B).norm() <= kFactorTol * A.norm() * X.norm());
  static_assert(decltype(lu.solve_rhs_transposed(Bt))::IsRowMajor, "Eigen's temporary order");
  CHECK((lu.solve_rhs_transposed(Bt) - X).norm() <= forward * X.norm());  // the same system
  CHECK((lu.solve_vector(B.col(1)) - X.col(1)).norm() <= forward * X.norm());
  CHECK((A * lu.inverse() - Mat::Identity(n, n)).norm() <= kFactorTol * A.norm() * lu.inverse().norm());
  // U's diagonal: |det A| = prod |u_ii| = prod |lambda_i| (as place_knv0 uses it).
  double log_det = 0.0, log_eig = 0.0;
  for (long i = 0; i < n; ++i) log_det += std::log(std::abs(lu.factors()(i, i)));
  const mt::CVec ev = mt::eigenvalues(A, "A");
  for (long i = 0; i < n; ++i) log_eig += std::log(std::abs(ev(i)));
  CHECK(std::abs(log_det - log_eig) <= kFactorTol * std::abs(log_eig));

  // A singular matrix: the reciprocal condition estimate is at most eps (what dare_control
  // tests against).
  Mat S = A;
  S.col(2) = S.col(0);
  CHECK(mt::Lu(S).rcond() <= std::numeric_limits<double>::epsilon());

  // Complex LU, as the Schur-vector solves use it.
  const CMat Z = A.cast<std::complex<double>>() * std::complex<double>(0.6, 0.8) +
                 std::complex<double>(0.0, 1.0) * mt_test::gaussian(n, n, gen);
  const mt::ComplexLu zlu(Z);
  const CMat Zb = B.cast<std::complex<double>>();
  CHECK((Z * zlu.solve(Zb) - Zb).norm() <= kFactorTol * Z.norm() * zlu.solve(Zb).norm());
  const CMat Zbt = Zb.transpose();
  CHECK(zlu.rcond() > 1e-4);
  CHECK((zlu.solve_rhs_transposed(Zbt) - zlu.solve(Zb)).norm() <=
        kFactorTol / zlu.rcond() * zlu.solve(Zb).norm());

  // Cholesky of a positive definite W = A A' + I, and of an indefinite matrix.
  const Mat W = A * A.transpose() + Mat::Identity(n, n);
  const mt::Cholesky chol(W);
  CHECK(chol.ok());
  CHECK((W * chol.solve(B) - B).norm() <= kFactorTol * W.norm() * chol.solve(B).norm());
  const double wforward = kFactorTol / mt::Lu(W).rcond();
  static_assert(decltype(chol.solve_rhs_transposed(Bt))::IsRowMajor, "Eigen's temporary order");
  CHECK((chol.solve_rhs_transposed(Bt) - chol.solve(B)).norm() <= wforward * chol.solve(B).norm());
  CHECK((chol.solve_vector(B.col(0)) - chol.solve(B).col(0)).norm() <= wforward * chol.solve(B).norm());
  const Mat U = chol.upper();
  CHECK((U.transpose() * U - W).norm() <= kFactorTol * W.norm());
  const Mat Lb = chol.solve_lower(B);
  CHECK((U.transpose() * Lb - B).norm() <= kFactorTol * U.norm() * Lb.norm());
  CHECK((chol.solve_lower_rhs_transposed(Bt) - Lb).norm() <= wforward * Lb.norm());
  CHECK((chol.upper_times(B) - U * B).norm() <= kFactorTol * U.norm() * B.norm());
  Mat indefinite = W;
  indefinite(4, 4) = -1.0;
  CHECK(!mt::Cholesky(indefinite).ok());

  // LDLT of the positive definite W (and of -W: Eigen's LDLT takes semidefinite matrices of
  // either sign).
  const Mat Yw = mt::ldlt_solve(W, B);
  CHECK((W * Yw - B).norm() <= kFactorTol * W.norm() * Yw.norm());
  CHECK((mt::ldlt_solve(-W, B) + Yw).norm() <= wforward * Yw.norm());
  return mt_test::report();
}
