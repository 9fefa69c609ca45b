// The decompositions behind plain functions (linalg/decompositions.hpp): each result checked
// by its defining identity, and a failed iteration reported as kNoConvergence by name.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "check.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "support.hpp"

using mt::CMat;
using mt::Mat;
using mt::Vec;

namespace {

// Identities of backward-stable decompositions of O(1) matrices of size <= 9: their
// residuals are a few n eps ||A||, far below 1e-12.
constexpr double kTol = 1e-12;

bool ascending(const Vec& v) {
  for (long i = 1; i < v.size(); ++i)
    if (v(i) < v(i - 1)) return false;
  return true;
}

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(7);
  const Mat A = mt_test::gaussian(7, 7, gen);

  // Eigenvalues and eigenvectors: A V = V diag(values), unit columns, the same values.
  const mt::EigenPairs ep = mt::eigen_pairs(A, "A");
  const CMat Ac = A.cast<std::complex<double>>();
  CHECK((Ac * ep.vectors - ep.vectors * ep.values.asDiagonal()).norm() <= kTol * A.norm());
  for (long j = 0; j < 7; ++j) CHECK(std::abs(ep.vectors.col(j).norm() - 1.0) <= kTol);
  // eigenvalues() is another QR iteration (francis_schur's): the same set, each to kTol,
  // and spectral_radius its largest modulus exactly.
  const mt::CVec values = mt::eigenvalues(A, "A");
  CHECK(values.size() == 7);
  for (long i = 0; i < 7; ++i)
    CHECK((ep.values.array() - values(i)).abs().minCoeff() <= kTol * A.norm());
  CHECK(mt::spectral_radius(A) == values.cwiseAbs().maxCoeff());

  // Symmetric and Hermitian: ascending, orthonormal vectors, S = V diag V'.
  const Mat S = A + A.transpose();
  const mt::SymmetricEigen se = mt::symmetric_eigen(S, true, "S");
  CHECK(ascending(se.values));
  CHECK((se.vectors * se.values.asDiagonal() * se.vectors.transpose() - S).norm() <=
        kTol * S.norm());
  CHECK((se.vectors.transpose() * se.vectors - Mat::Identity(7, 7)).norm() <= kTol);
  CHECK(mt::symmetric_eigen(S, false, "S").vectors.size() == 0);  // values only
  const CMat H = Ac * Ac.adjoint() + CMat(Ac * std::complex<double>(0, 1)) -
                 CMat(Ac.adjoint() * std::complex<double>(0, 1));
  const mt::HermitianEigen he = mt::hermitian_eigen(H, true, "H");
  CHECK(ascending(he.values));
  CHECK((he.vectors * he.values.asDiagonal() * he.vectors.adjoint() - H).norm() <=
        kTol * H.norm());

  // Tridiagonal: the same spectrum as the dense tridiagonal matrix.
  const Vec diag = Vec::LinSpaced(6, -1.0, 2.0), sub = Vec::Constant(5, 0.5);
  Mat Tri = diag.asDiagonal();
  for (long i = 0; i < 5; ++i) Tri(i + 1, i) = Tri(i, i + 1) = sub(i);
  const mt::SymmetricEigen te = mt::tridiagonal_eigen(diag, sub, true, "T");
  CHECK((te.values - mt::symmetric_eigen(Tri, false, "T").values).norm() <= kTol);
  CHECK((Tri * te.vectors - te.vectors * te.values.asDiagonal()).norm() <= kTol);

  // SVD: A = U diag V^T, descending; thin and full shapes as asked, nothing else computed.
  const Mat W = mt_test::gaussian(5, 3, gen);
  const mt::Svd thin = mt::svd(W, Eigen::ComputeThinU | Eigen::ComputeThinV);
  CHECK(thin.U.rows() == 5 && thin.U.cols() == 3 && thin.V.rows() == 3);
  CHECK((thin.U * thin.values.asDiagonal() * thin.V.transpose() - W).norm() <= kTol * W.norm());
  CHECK(thin.values(0) >= thin.values(1) && thin.values(1) >= thin.values(2));
  const mt::Svd full = mt::svd(W, Eigen::ComputeFullU);
  CHECK(full.U.rows() == 5 && full.U.cols() == 5 && full.V.size() == 0);
  CHECK((full.values - mt::singular_values(W)).norm() == 0.0);
  const CMat Wc = W.cast<std::complex<double>>() * std::complex<double>(0.6, 0.8);  // |z| = 1
  const mt::ComplexSvd cs = mt::svd(Wc, Eigen::ComputeThinU | Eigen::ComputeThinV);
  CHECK((cs.U * cs.values.asDiagonal() * cs.V.adjoint() - Wc).norm() <= kTol * W.norm());
  CHECK((mt::singular_values(Wc) - thin.values).norm() <= kTol * W.norm());  // a unit scalar

  // Schur forms (the fallbacks of blas.hpp's): S = U T U^T, T quasi-triangular / triangular.
  Mat T, U;
  CHECK(mt::eigen_real_schur(A, T, U));
  CHECK((U * T * U.transpose() - A).norm() <= kTol * A.norm());
  double below = 0.0;  // quasi-triangular: nothing below the first subdiagonal
  for (long j = 0; j < 7; ++j)
    for (long i = j + 2; i < 7; ++i) below = std::max(below, std::abs(T(i, j)));
  CHECK(below == 0.0);
  // The complex form from the real one: T exactly triangular, U unitary, the same
  // eigenvalues (A has complex pairs), and a 2 x 2 block with real eigenvalues (not
  // standardised, as neither library leaves one) made triangular too.
  CMat Tc, Uc;
  mt::complex_from_real_schur(T, U, Tc, Uc);
  CHECK((Uc * Tc * Uc.adjoint() - Ac).norm() <= kTol * A.norm());
  CHECK((Uc.adjoint() * Uc - CMat::Identity(7, 7)).norm() <= kTol);
  CHECK(Tc.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm() == 0.0);
  const Eigen::VectorXcd from_real = mt::eigenvalues(A, "A");
  long pairs = 0;
  for (long i = 0; i < 7; ++i) {
    pairs += std::abs(Tc(i, i).imag()) > 1e-3;
    double nearest = INFINITY;
    for (long j = 0; j < 7; ++j) nearest = std::min(nearest, std::abs(Tc(i, i) - from_real(j)));
    CHECK(nearest <= kTol * A.norm());
  }
  CHECK(pairs >= 2);  // the test exercised the rotations
  Mat Tb(3, 3), Ub = Mat::Identity(3, 3);
  Tb << 1.0, 2.0, 0.5, 3.0, -1.0, 0.25, 0.0, 0.0, 4.0;  // eigenvalues +-sqrt(7) and 4
  mt::complex_from_real_schur(Tb, Ub, Tc, Uc);
  CHECK((Uc * Tc * Uc.adjoint() - Tb.cast<std::complex<double>>()).norm() <= kTol * Tb.norm());
  CHECK(Tc(1, 0) == 0.0 && std::abs(std::abs(Tc(0, 0).real()) - std::sqrt(7.0)) <= kTol);
  CHECK(std::abs(Tc(0, 0).imag()) <= kTol && std::abs(Tc(1, 1).real() + Tc(0, 0).real()) <= kTol);

  // NaN: the QR iterations stop at their cap and say so, naming the matrix and its size.
  Mat bad = A;
  bad(2, 3) = std::numeric_limits<double>::quiet_NaN();
  mt::ErrorCode code{};
  std::string msg = mt_test::error_of([&] { mt::eigenvalues(bad, "A - B K"); }, &code);
  CHECK(code == mt::ErrorCode::kNoConvergence);
  CHECK(msg.find("A - B K") != std::string::npos && msg.find("size 7") != std::string::npos);
  code = {};
  msg = mt_test::error_of([&] { mt::symmetric_eigen(bad + bad.transpose(), false, "Q2"); },
                          &code);
  CHECK(code == mt::ErrorCode::kNoConvergence && msg.find("Q2") != std::string::npos);
  CHECK(std::isinf(mt::spectral_radius(bad)));  // no claim of stability
  // A badly scaled matrix (states 1e16 apart: D A0 D^-1, D over 1e-8 .. 1e8) is balanced
  // first, as LAPACK's dgeev does: its eigenvalues are A0's to rounding of ||A0||. Unbalanced,
  // the Schur form's error is eps ||D A0 D^-1|| ~ 1e-1, and a predictor loop's came out as
  // 529 for a spectral radius below 1.
  for (int trial = 0; trial < 6; ++trial) {
    const long n = 5 + trial;
    const Mat A0 = mt_test::random_stable(n, gen, 0.9);
    mt::Vec g(n);
    for (long i = 0; i < n; ++i) g(i) = std::pow(10.0, -8.0 + 16.0 * double(i) / double(n - 1));
    const Mat A1 = g.asDiagonal() * A0 * g.cwiseInverse().asDiagonal();
    const mt::CVec want = mt::eigenvalues(A0, "A0"), got = mt::eigenvalues(A1, "A1");
    // each eigenvalue of A1 is one of A0's, to 1e-10 ||A0|| (measured: rounding, ~1e-15)
    double worst = 0.0;
    for (long i = 0; i < n; ++i) worst = std::max(worst, (want.array() - got(i)).abs().minCoeff());
    CHECK(worst <= 1e-10 * A0.norm());
    CHECK(mt::spectral_radius(A1) < 0.9 + 1e-10);
  }
  return mt_test::report();
}
