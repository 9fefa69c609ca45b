// The small-matrix kernels (linalg/small_kernels.hpp): products against a long-double triple
// loop within the dot product's rounding bound, LU solves by their backward error, every
// transpose, accumulate, leading dimensions beyond the rows, sizes around the blocks of 4 and
// 12 rows and the kSmallMax limit; and that they decline when they must.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "check.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/isa.hpp"
#include "minimax_track/linalg/small_kernels.hpp"
#include "support.hpp"

using mt::Mat;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A k-term dot product computed with one rounding per FMA is within k eps (|a|.|b|) of the
// exact one (Higham, Accuracy and Stability, 3.1; gamma_k < 1.01 k eps here), and the long
// double reference is exact to far below that; the accumulate adds one rounding of |c|.
bool product_ok(long m, long n, long k, bool ta, bool tb, bool accumulate, std::mt19937& gen) {
  const long pad = 3;  // leading dimensions beyond the stored rows
  const Mat A = mt_test::gaussian((ta ? k : m) + pad, ta ? m : k, gen);
  const Mat B = mt_test::gaussian((tb ? n : k) + pad, tb ? k : n, gen);
  Mat C = mt_test::gaussian(m + pad, n, gen);
  const Mat C0 = C;
  const bool took = mt::small_gemm(m, n, k, A.data(), A.rows(), ta, B.data(), B.rows(), tb,
                                   C.data(), C.rows(), accumulate);
  if (!took) return false;
  for (long j = 0; j < n; ++j)
    for (long i = 0; i < m + pad; ++i) {
      if (i >= m) {
        if (C(i, j) != C0(i, j)) return false;  // rows beyond m untouched
        continue;
      }
      long double exact = accumulate ? C0(i, j) : 0.0L;
      double size = accumulate ? std::abs(C0(i, j)) : 0.0;
      for (long p = 0; p < k; ++p) {
        const double a = ta ? A(p, i) : A(i, p), b = tb ? B(j, p) : B(p, j);
        exact += (long double)a * b;
        size += std::abs(a * b);
      }
      const double bound = 1.01 * double(k + 1) * kEps * size;
      if (!(std::abs(double(exact - (long double)C(i, j))) <= bound)) return false;
    }
  return true;
}

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(11);
  const bool avx2 = mt::kernel_isa() == mt::KernelIsa::kAvx2Fma;

  const long sizes[] = {0, 1, 2, 3, 4, 5, 7, 11, 12, 13, 14, 16, 17, 25, 31, 64};
  int checked = 0;
  for (long m : sizes)
    for (long n : sizes)
      for (long k : {0L, 1L, 3L, 14L, 64L}) {
        if ((m * 7 + n * 3 + k) % 3 != 0 && m != 14) continue;  // a third of them, all at 14
        for (int variant = 0; variant < 8; ++variant) {
          const bool ta = variant & 1, tb = variant & 2, acc = variant & 4;
          if (!avx2) continue;  // the kernels decline; checked below
          CHECK(product_ok(m, n, k, ta, tb, acc, gen));
          ++checked;
        }
      }
  CHECK(!avx2 || checked > 500);  // the sampling above kept enough cases

  // Beyond kSmallMax (or with the baseline kernels) they decline and write nothing.
  {
    const long big = mt::kSmallMax + 1;
    const Mat A = Mat::Ones(big, 2), B = Mat::Ones(2, 2);
    Mat C = Mat::Constant(big, 2, 7.0);
    CHECK(!mt::small_gemm(big, 2, 2, A.data(), big, false, B.data(), 2, false, C.data(), big, false));
    CHECK((C.array() == 7.0).all());
    CHECK(mt::small_gemm(2, 2, 2, A.data(), big, false, B.data(), 2, false, C.data(), big, false) == avx2);
  }

  // LU solves: backward error ||W X - B|| <= 8 n eps ||W|| ||X|| (Wilkinson's bound for
  // partial pivoting with the small growth factors of Gaussian matrices, with room), and
  // the same X as Eigen's solve to the conditioning of W.
  for (long n : {1L, 2L, 3L, 4L, 5L, 7L, 13L, 14L, 16L, 17L, 33L, 64L}) {
    const Mat W = mt_test::gaussian(n, n, gen);
    Eigen::PartialPivLU<Mat> lu(W);
    Eigen::VectorXi source(n);
    for (int i = 0; i < int(n); ++i) source(lu.permutationP().indices()(i)) = i;
    for (long nrhs : {1L, 3L, 4L, 6L, 2 * n}) {
      const long ldb = n + 2;
      const Mat Bfull = mt_test::gaussian(ldb, nrhs, gen);
      const Mat B = Bfull.topRows(n);
      Mat X = Mat::Constant(n, nrhs, NAN);
      const bool took = mt::small_lu_solve(n, lu.matrixLU().data(), n, source.data(), nrhs,
                                           Bfull.data(), ldb, X.data(), n);
      CHECK(took == avx2);
      if (!took) continue;
      CHECK((W * X - B).norm() <= 8.0 * double(n) * kEps * W.norm() * X.norm());
      const double cond = W.norm() * lu.inverse().norm();
      CHECK((X - lu.solve(B)).norm() <= 8.0 * double(n) * kEps * cond * X.norm());
    }
  }
  // The LU factorisation: dgetrf's format, Eigen's row choices (Gaussian matrices have no
  // ties), P W = L U to a backward error of a few n eps |W| (8 n eps as above).
  for (long n : {1L, 2L, 5L, 14L, 17L, 33L, 64L}) {
    const Mat W = mt_test::gaussian(n + 3, n, gen);  // stored with leading dimension n + 3
    Mat lu = W;
    Eigen::VectorXi piv(n);
    const bool took = mt::small_lu_factor(n, lu.data(), n + 3, piv.data());
    CHECK(took == avx2);
    if (!took) continue;
    const Mat F = lu.topRows(n), Wn = W.topRows(n);
    const Mat L = Mat(F.triangularView<Eigen::UnitLower>()), U = Mat(F.triangularView<Eigen::Upper>());
    Mat PW = Wn;
    for (long k = 0; k < n; ++k) PW.row(k).swap(PW.row(piv(k) - 1));
    CHECK((PW - L * U).norm() <= 8.0 * double(n) * kEps * Wn.norm());
    Eigen::PartialPivLU<Mat> ref(Wn);
    Eigen::VectorXi source(n), mine(n);
    for (long i = 0; i < n; ++i) source(ref.permutationP().indices()(i)) = int(i), mine(i) = int(i);
    for (long k = 0; k < n; ++k) std::swap(mine(k), mine(piv(k) - 1));
    CHECK(source == mine);
    CHECK(L.cwiseAbs().maxCoeff() <= 1.0);  // partial pivoting: |l_ij| <= 1
  }
  {
    // A zero column: its pivot stays 0 in U and nothing below it is scaled (no NaN), as dgetrf.
    Mat Z = mt_test::gaussian(4, 4, gen);
    Z.col(1).setZero();
    Eigen::VectorXi piv(4);
    if (mt::small_lu_factor(4, Z.data(), 4, piv.data())) CHECK(Z(1, 1) == 0.0 && Z.allFinite());
  }
  {
    // A tie for the pivot: the first of the equal moduli, as idamax (no swap here).
    Mat T(2, 2);
    T << 1.0, 2.0, -1.0, 3.0;
    Eigen::VectorXi piv(2);
    if (mt::small_lu_factor(2, T.data(), 2, piv.data())) CHECK(piv(0) == 1 && T(1, 0) == -1.0);
  }
  CHECK(!mt::small_lu_factor(mt::kSmallMax + 1, nullptr, 1, nullptr));
  CHECK(!mt::small_lu_solve(mt::kSmallMax + 1, nullptr, 1, nullptr, 0, nullptr, 1, nullptr, 1));
  // Nothing to solve: taken (with AVX2) without touching the null pointers.
  CHECK(mt::small_lu_solve(0, nullptr, 1, nullptr, 3, nullptr, 1, nullptr, 1) == avx2);
  CHECK(mt::small_lu_solve(5, nullptr, 5, nullptr, 0, nullptr, 5, nullptr, 5) == avx2);
  CHECK(mt::small_gemm(0, 4, 3, nullptr, 1, false, nullptr, 3, false, nullptr, 1, false) == avx2);

  // Through the core's entry points: gemm / gemm_add and LuFactor (which use the kernels
  // when they take the sizes).
  {
    const Mat A = mt_test::gaussian(14, 9, gen), B = mt_test::gaussian(14, 9, gen);
    Mat C;
    mt::gemm(A, true, B, false, C);
    CHECK((C - A.transpose() * B).norm() <= 20 * kEps * A.norm() * B.norm());
    mt::gemm_add(A, true, B, false, C);
    CHECK((C - 2.0 * A.transpose() * B).norm() <= 40 * kEps * A.norm() * B.norm());
    // Factors stored with a leading dimension beyond n.
    const Mat Wp = mt_test::gaussian(17, 13, gen);
    Eigen::PartialPivLU<Mat> lu13(Wp.topRows(13));
    Mat stored = Mat::Zero(17, 13);
    stored.topRows(13) = lu13.matrixLU();
    Eigen::VectorXi source(13);
    for (int i = 0; i < 13; ++i) source(lu13.permutationP().indices()(i)) = i;
    const Mat R13 = mt_test::gaussian(13, 5, gen);
    Mat X13(13, 5);
    if (mt::small_lu_solve(13, stored.data(), 17, source.data(), 5, R13.data(), 13, X13.data(), 13))
      CHECK((Wp.topRows(13) * X13 - R13).norm() <= 8.0 * 13 * kEps * Wp.norm() * X13.norm());
    const Mat W = mt_test::gaussian(14, 14, gen), R = mt_test::gaussian(14, 28, gen);
    mt::LuFactor f;
    f.compute(W);
    Mat X;
    f.solve(R, X);
    CHECK(X.rows() == 14 && X.cols() == 28);
    CHECK((W * X - R).norm() <= 8.0 * 14 * kEps * W.norm() * X.norm());
  }
  return mt_test::report();
}
