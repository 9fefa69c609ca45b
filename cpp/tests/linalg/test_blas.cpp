// The kernels of blas.hpp without a loaded library (Eigen's; the Python tests run them with
// scipy-openblas loaded and compare): every transpose case of gemm, the LU, the real and
// complex Schur forms, the generalized eigenvalues, and load_blas's errors, which must leave the state as it was.
#include <cmath>
#include <complex>
#include <random>
#include <string>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"

using mt::Mat;

MT_TEST_MAIN {
  std::mt19937 gen(5);
  const Mat A = mt_test::gaussian(7, 5, gen), B = mt_test::gaussian(5, 6, gen);
  // 1e-13: products of a few O(1) numbers, in possibly another order
  {
    Mat C;
    mt::gemm(A, false, B, false, C);
    CHECK(C.rows() == 7 && C.cols() == 6 && (C - A * B).norm() < 1e-13);
    const Mat At = A.transpose(), Bt = B.transpose();
    mt::gemm(At, true, B, false, C);
    CHECK((C - A * B).norm() < 1e-13);
    mt::gemm(A, false, Bt, true, C);
    CHECK((C - A * B).norm() < 1e-13);
    mt::gemm(At, true, Bt, true, C);
    CHECK((C - A * B).norm() < 1e-13);
    Mat D = Mat::Ones(7, 6);
    mt::gemm_add(A, false, B, false, D);
    CHECK((D - Mat::Ones(7, 6) - A * B).norm() < 1e-13);
    const Mat wide = mt_test::gaussian(5, 12, gen);  // a block with a leading dimension
    mt::gemm(A, false, wide.rightCols(6), false, C);
    CHECK((C - A * wide.rightCols(6)).norm() < 1e-13);
  }
  // LU: solve, pivot ratio, condition (1-norm estimate within a factor 3 of the exact one)
  {
    const Mat W = mt_test::gaussian(6, 6, gen) + 4.0 * Mat::Identity(6, 6);
    mt::LuFactor lu;
    lu.compute(W);
    const Mat R = mt_test::gaussian(6, 3, gen);
    Mat X;
    lu.solve(R, X);
    CHECK((W * X - R).norm() < 1e-12);
    CHECK(lu.pivot_ratio() >= 1.0 && std::isfinite(lu.pivot_ratio()));
    const Mat Wi = W.inverse();
    const double exact = W.cwiseAbs().colwise().sum().maxCoeff() *
                         Wi.cwiseAbs().colwise().sum().maxCoeff();
    CHECK(lu.condition_estimate() <= exact * 1.000001 && lu.condition_estimate() >= exact / 3);
    lu.compute(Mat::Zero(3, 3));
    CHECK(std::isinf(lu.pivot_ratio()) && std::isinf(lu.condition_estimate()));
  }
  // Real Schur form: S = U T U', U orthogonal, T quasi-triangular
  {
    const Mat S = mt_test::gaussian(8, 8, gen);
    Mat T, U;
    CHECK(mt::real_schur(S, T, U));
    CHECK((U * T * U.transpose() - S).norm() < 1e-12 * S.norm() * 8);
    CHECK((U.transpose() * U - Mat::Identity(8, 8)).norm() < 1e-13);
    double below = 0.0;
    for (long j = 0; j < 8; ++j)
      for (long i = j + 2; i < 8; ++i) below = std::max(below, std::abs(T(i, j)));
    CHECK(below == 0.0);
  }
  // Complex Schur form of a real matrix: S = U T U^H, U unitary, T upper triangular
  {
    const Mat S = mt_test::gaussian(9, 9, gen);
    Eigen::MatrixXcd T, U;
    CHECK(mt::complex_schur(S, T, U));
    CHECK((U * T * U.adjoint() - S.cast<std::complex<double>>()).norm() < 1e-12 * S.norm() * 9);
    CHECK((U.adjoint() * U - Eigen::MatrixXcd::Identity(9, 9)).norm() < 1e-13);
    CHECK(T.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm() == 0.0);
    // NaN: refused at once (LAPACK's QR sweeps spun on one for 27 s, Eigen's for 3.5 s)
    Mat bad = S;
    bad(3, 4) = NAN;
    Mat Tr, Ur;
    CHECK(!mt::complex_schur(bad, T, U) && !mt::real_schur(bad, Tr, Ur));
  }
  // Generalized eigenvalues: each finite lambda makes F - lambda E singular (its smallest
  // singular value ~ eps of the pencil's norm), and a singular E gives an infinite one
  // (beta = 0) for its null direction.
  {
    const Mat F = mt_test::gaussian(7, 7, gen);
    Mat E = mt_test::gaussian(7, 7, gen);
    E.col(2).setZero();  // E e_2 = 0 with F e_2 != 0: lambda = Inf
    mt::CVec alpha;
    mt::Vec beta;
    CHECK(mt::generalized_eigenvalues(F, E, alpha, beta));
    CHECK(alpha.size() == 7 && beta.size() == 7);
    int infinite = 0;
    const double scale = F.norm() + E.norm();
    for (long i = 0; i < 7; ++i) {
      if (std::abs(beta(i)) <= 1e-12 * scale) { ++infinite; continue; }
      const std::complex<double> lambda = alpha(i) / beta(i);
      const Eigen::MatrixXcd P = F.cast<std::complex<double>>() - lambda * E.cast<std::complex<double>>();
      const double smin = mt::singular_values(P).minCoeff();
      CHECK(smin <= 1e-12 * scale * (1.0 + std::abs(lambda)));
    }
    CHECK(infinite == 1);
    Mat bad = F;
    bad(1, 1) = NAN;
    CHECK(!mt::generalized_eigenvalues(bad, E, alpha, beta));
  }
  // load_blas: a missing file and a library without BLAS symbols are named; nothing changes
  {
    mt::ErrorCode code{};
    std::string msg = mt_test::error_of([] { mt::load_blas("/nonexistent/libblas.so", "", 40); }, &code);
    CHECK(code == mt::ErrorCode::kInvalidOption && msg.find("/nonexistent/libblas.so") != std::string::npos);
    msg = mt_test::error_of([] { mt::load_blas("libc.so.6", "", 40); }, &code);
    CHECK(code == mt::ErrorCode::kInvalidOption && msg.find("no symbol dgemm_") != std::string::npos);
    msg = mt_test::error_of([] { mt::load_blas("libc.so.6", "", 0); }, &code);
    CHECK(code == mt::ErrorCode::kInvalidOption && msg.find("min_size") != std::string::npos);
    CHECK(!mt::blas_info().loaded && mt::blas_info().library.empty());
  }
  return mt_test::report();
}
