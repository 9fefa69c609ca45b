// LU and Cholesky behind plain classes (linalg/factorizations.hpp): each solve checked by
// its residual, and each bit for bit against the Eigen expression it replaced (the wrappers
// only move where Eigen is compiled). A transposed right-hand side inside an expression is
// solved by Eigen into a row-major temporary, whose rounding differs from a column-major
// solve: the *_transposed solves keep it.
#include <cmath>
#include <complex>
#include <random>

#include "check.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "support.hpp"

using mt::CMat;
using mt::Mat;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowCMat = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

// Backward-stable solves of well-conditioned matrices of size 9 (diagonal shifted by 6):
// residuals of a few n eps ||A|| ||X||, far below 1e-12.
constexpr double kFactorTol = 1e-12;

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(11);
  const long n = 9;
  const Mat A = mt_test::gaussian(n, n, gen) + 6.0 * Mat::Identity(n, n);
  const Mat B = mt_test::gaussian(n, 3, gen), Bt = B.transpose();

  // LU: A X = B, A X = B' for B given as 3 x n, the inverse, and Eigen's own results.
  const mt::Lu lu(A);
  const Mat X = lu.solve(B);
  CHECK((A * X - B).norm() <= kFactorTol * A.norm() * X.norm());
  CHECK((X - Mat(A.partialPivLu().solve(B))).norm() == 0.0);
  CHECK((lu.solve_transposed(Bt) - RowMat(A.partialPivLu().solve(Bt.transpose()))).norm() == 0.0);
  CHECK((lu.solve_transposed(Bt) - X).norm() <= kFactorTol * X.norm());  // the same system
  CHECK((A * lu.inverse() - Mat::Identity(n, n)).norm() <= kFactorTol * A.norm() * lu.inverse().norm());
  CHECK(std::abs(lu.rcond() - A.partialPivLu().rcond()) == 0.0);
  CHECK((lu.factors() - A.partialPivLu().matrixLU()).norm() == 0.0);

  // A singular matrix: the reciprocal condition estimate is 0 (what callers test).
  Mat S = A;
  S.col(2) = S.col(0);
  CHECK(mt::Lu(S).rcond() <= 1e-15);

  // Complex LU, as the Schur-vector solves use it.
  const CMat Z = A.cast<std::complex<double>>() * std::complex<double>(0.6, 0.8) +
                 std::complex<double>(0.0, 1.0) * mt_test::gaussian(n, n, gen);
  const mt::ComplexLu zlu(Z);
  const CMat Zb = B.cast<std::complex<double>>();
  CHECK((Z * zlu.solve(Zb) - Zb).norm() <= kFactorTol * Z.norm() * zlu.solve(Zb).norm());
  CHECK((zlu.inverse() - CMat(Z.inverse())).norm() == 0.0);
  const CMat Zbt = Zb.transpose();
  CHECK((zlu.solve_transposed(Zbt) - RowCMat(Z.partialPivLu().solve(Zbt.transpose()))).norm() == 0.0);
  CHECK((zlu.solve_transposed(Zbt) - zlu.solve(Zb)).norm() <= kFactorTol * zlu.solve(Zb).norm());

  // Cholesky of a positive definite W = A A' + I, and of an indefinite matrix.
  const Mat W = A * A.transpose() + Mat::Identity(n, n);
  const mt::Cholesky chol(W);
  CHECK(chol.ok());
  CHECK((W * chol.solve(B) - B).norm() <= kFactorTol * W.norm() * chol.solve(B).norm());
  CHECK((chol.solve(B) - Mat(W.llt().solve(B))).norm() == 0.0);
  CHECK((chol.solve_transposed(Bt) - RowMat(W.llt().solve(Bt.transpose()))).norm() == 0.0);
  CHECK((chol.solve_lower_transposed(Bt) - RowMat(W.llt().matrixL().solve(Bt.transpose()))).norm() == 0.0);
  const Mat U = chol.upper();
  CHECK((U.transpose() * U - W).norm() <= kFactorTol * W.norm());
  CHECK((U.transpose() * chol.solve_lower(B) - B).norm() <= kFactorTol * U.norm() * B.norm() * 10);
  CHECK((chol.upper_times(B) - Mat(W.llt().matrixU() * B)).norm() == 0.0);
  Mat indefinite = W;
  indefinite(4, 4) = -1.0;
  CHECK(!mt::Cholesky(indefinite).ok());

  // LDLT of a symmetric positive semidefinite matrix with B in its range.
  const Mat V = mt_test::gaussian(n, 5, gen), Psd = V * V.transpose();  // rank 5
  const Mat Br = V * mt_test::gaussian(5, 2, gen);
  const Mat Y = mt::ldlt_solve(Psd, Br);
  CHECK((Psd * Y - Br).norm() <= 1e-10 * Psd.norm() * Y.norm());  // rank-deficient: looser
  CHECK((Y - Mat(Psd.ldlt().solve(Br))).norm() == 0.0);
  CHECK((mt::ldlt_solve_transposed(W, Bt) - RowMat(W.ldlt().solve(Bt.transpose()))).norm() == 0.0);
  return mt_test::report();
}
