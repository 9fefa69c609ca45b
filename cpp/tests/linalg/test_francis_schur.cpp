// francis_schur: S = U T U' with U orthogonal and T in LAPACK's standard real Schur form,
// on random matrices of every size up to 40 and on the cases a QR iteration finds hard
// (eigenvalues all on one circle, nilpotent, extreme scales, badly balanced), and its
// eigenvalues against Eigen's RealSchur and against eigenvalues known by construction.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include "check.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/francis_schur.hpp"
#include "support.hpp"

using mt::Mat;

namespace {

constexpr double kEps = 2.220446049250313e-16;

// Householder reflectors are backward stable: ||U T U' - S|| and ||U'U - I|| stay within a
// small multiple of n eps (measured: at most 4.8 n eps over 20000 matrices of the kinds
// below); 20 n eps leaves room for other compilers' rounding without hiding a wrong sweep,
// which leaves an O(1) error.
bool factors_ok(const Mat& S, const Mat& T, const Mat& U) {
  const long n = S.rows();
  const double tol = 20.0 * double(std::max<long>(n, 1)) * kEps;
  const double scale = S.stableNorm();  // S.norm() underflows at 1e-200
  return (U * T * U.transpose() - S).stableNorm() <= tol * scale &&
         (U.transpose() * U - Mat::Identity(n, n)).norm() <= tol;
}

// Exact zeros below the subdiagonal; each nonzero T(i+1, i) a standardised 2 x 2 block (equal
// diagonal, off-diagonal entries of opposite signs) not followed by another.
bool standard_form(const Mat& T) {
  const long n = T.rows();
  for (long j = 0; j < n; ++j)
    for (long i = j + 2; i < n; ++i)
      if (T(i, j) != 0.0) return false;
  for (long i = 0; i + 1 < n; ++i) {
    if (T(i + 1, i) == 0.0) continue;
    if (i + 2 < n && T(i + 2, i + 1) != 0.0) return false;
    if (T(i, i) != T(i + 1, i + 1) || std::signbit(T(i, i + 1)) == std::signbit(T(i + 1, i)))
      return false;
    ++i;
  }
  return true;
}

std::vector<std::complex<double>> sorted(const mt::CVec& v) {
  std::vector<std::complex<double>> s(v.data(), v.data() + v.size());
  std::sort(s.begin(), s.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return s;
}

// Largest distance between the sorted eigenvalues of two Schur forms.
double eigenvalue_gap(const Mat& T1, const Mat& T2) {
  const auto a = sorted(mt::schur_eigenvalues(T1)), b = sorted(mt::schur_eigenvalues(T2));
  double gap = 0.0;
  for (size_t i = 0; i < a.size(); ++i) gap = std::max(gap, std::abs(a[i] - b[i]));
  return gap;
}

// One of the hard kinds, n x n.
Mat kind_of(int kind, long n, std::mt19937& gen) {
  Mat S = mt_test::gaussian(n, n, gen);
  switch (kind) {
    case 1: return Mat(S.triangularView<Eigen::Upper>());        // already triangular
    case 2: return S.array().round().matrix();                  // integers: repeated eigenvalues
    case 3:                                                      // cyclic shift: all on |z| = 1
      S.setZero();
      for (long i = 0; i + 1 < n; ++i) S(i + 1, i) = 1.0;
      S(0, n - 1) = 1.0;
      return S;
    case 4:                                                      // nilpotent Jordan block
      S.setZero();
      for (long i = 0; i + 1 < n; ++i) S(i, i + 1) = 1.0;
      return S;
    case 5: return S * 1e-200;
    case 6: return S * 1e200;
    case 7: {                                                    // badly balanced
      Mat D = Mat::Zero(n, n);
      for (long i = 0; i < n; ++i) D(i, i) = std::pow(10.0, double(i % 7) - 3.0);
      return D * S * D.inverse();
    }
    default: return S;
  }
}

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(20261225);
  // Every size to 40, every kind: factors, form, T without U the same, eigenvalues as Eigen's.
  double worst_gap = 0.0;
  int fails = 0, bad_factors = 0, bad_form = 0, t_differs = 0;
  for (int kind = 0; kind < 8; ++kind) {
    for (long n = 1; n <= 40; ++n) {
      const Mat S = kind_of(kind, n, gen);
      Mat T, U, T_only;
      if (!mt::francis_schur(S, T, &U) || !mt::francis_schur(S, T_only, nullptr)) {
        ++fails;
        continue;
      }
      if (!factors_ok(S, T, U)) ++bad_factors;
      if (!standard_form(T)) ++bad_form;
      if (T != T_only) ++t_differs;  // U never feeds back into the sweeps
      // Well-conditioned kinds only (a Jordan block's or repeated eigenvalues move by
      // eps^(1/k) under rounding, in both iterations alike): the largest distance, relative
      // to ||S||, between the sorted eigenvalues of the two.
      if (kind == 0 || kind == 1 || kind == 5 || kind == 6) {
        Mat Te, Ue;
        CHECK(mt::eigen_real_schur(S, Te, Ue));
        const double scale = S.stableNorm();
        worst_gap = std::max(worst_gap, eigenvalue_gap(T, Te) / scale);
      }
    }
  }
  CHECK(fails == 0);
  CHECK(bad_factors == 0);
  CHECK(bad_form == 0);
  CHECK(t_differs == 0);
  CHECK(worst_gap < 1e-10);  // measured 4.6e-15: both are backward stable

  // Known eigenvalues: S = Q D Q' with D block diagonal (1 x 1 real, 2 x 2 rotations-scaled
  // complex pairs) and Q orthogonal, so S is normal and its eigenvalues are perfectly
  // conditioned: they must come out to a few eps of ||S||.
  {
    const long n = 11;
    Mat D = Mat::Zero(n, n);
    std::vector<std::complex<double>> exact;
    for (long i = 0; i < n;) {
      if (i + 1 < n && i % 3 == 0) {
        const double re = 0.3 * double(i) - 1.0, im = 0.5 + 0.1 * double(i);
        D(i, i) = D(i + 1, i + 1) = re;
        D(i, i + 1) = im;
        D(i + 1, i) = -im;
        exact.push_back({re, im});
        exact.push_back({re, -im});
        i += 2;
      } else {
        D(i, i) = 2.0 - 0.37 * double(i);
        exact.push_back(D(i, i));
        i += 1;
      }
    }
    const Mat Q = Eigen::HouseholderQR<Mat>(mt_test::gaussian(n, n, gen)).householderQ();
    const Mat S = Q * D * Q.transpose();
    Mat T, U;
    CHECK(mt::francis_schur(S, T, &U));
    mt::CVec e(n);
    for (long i = 0; i < n; ++i) e(i) = exact[size_t(i)];
    const auto got = sorted(mt::schur_eigenvalues(T)), want = sorted(e);
    double gap = 0.0;
    for (long i = 0; i < n; ++i) gap = std::max(gap, std::abs(got[size_t(i)] - want[size_t(i)]));
    CHECK(gap <= 50.0 * kEps * S.norm());
  }

  // 2 x 2 blocks in every case of the standardisation: c = 0, b = 0 (a swap), already
  // standard, real eigenvalues, a complex pair, nearly equal real eigenvalues.
  {
    const double cases[][4] = {{1, 2, 0, 3},  {1, 0, 2, 3},      {0.5, 1, -2, 0.5},
                               {4, 1, 2, 1},  {1, -3, 2, 0.5},   {1, 1e-9, 1e-9, 1 + 1e-17},
                               {0, 0, 0, 0},  {2, -1e-300, 1e-300, 2}};
    for (const auto& c : cases) {
      Mat S(2, 2);
      S << c[0], c[1], c[2], c[3];
      Mat T, U;
      CHECK(mt::francis_schur(S, T, &U));
      CHECK(factors_ok(S, T, U) && standard_form(T));
      // The trace and the determinant are invariants of the similarity.
      CHECK(std::abs(T.trace() - S.trace()) <= 4 * kEps * (S.norm() + 1e-300));
      CHECK(std::abs(T.determinant() - S.determinant()) <= 8 * kEps * S.squaredNorm() + 1e-300);
    }
  }

  // Trivial sizes and matrices.
  {
    Mat T, U;
    CHECK(mt::francis_schur(Mat(0, 0), T, &U) && T.size() == 0 && U.size() == 0);
    CHECK(mt::francis_schur(mt_test::scalar(-3.5), T, &U) && T(0, 0) == -3.5 && U(0, 0) == 1.0);
    CHECK(mt::francis_schur(Mat::Zero(6, 6), T, &U) && T.isZero(0) && factors_ok(Mat::Zero(6, 6), T, U));
    const Mat I = Mat::Identity(7, 7);
    CHECK(mt::francis_schur(I, T, &U) && factors_ok(I, T, U) && (T - I).norm() <= 1e-15);
  }

  // Couplings too small to square (a review found the reflectors losing orthogonality below
  // ~1e-154 and the sweeps stalling below ~1e-162, when squares were taken unscaled): the
  // reflector's norm is relative to its largest entry, and these converge to full accuracy.
  for (double t : {1e-158, 1e-160, 1e-161, 1e-170, 1e-300}) {
    Mat S(3, 3);
    S << 1, 2, 3, t, 4, 5, 0.7 * t, 6, 7;
    Mat T, U;
    CHECK(mt::francis_schur(S, T, &U) && factors_ok(S, T, U) && standard_form(T));
    Mat H(4, 4);  // Hessenberg with equal diagonals: the test rightly does not deflate t
    H << 1, -1.0059551609090671, -0.34198035589195175, -0.044724137304382364,
        -1.1474341817543734, 1, -0.58089399858103907, -0.15151489262227369,
        0, t, 1, -1.1895173859892083,
        0, 0, 1.1666820150708253, 1;
    CHECK(mt::francis_schur(H, T, &U) && factors_ok(H, T, U) && standard_form(T));
  }
  // The ends of the exponent range: the input's power-of-2 scaling (2^-e itself overflowed for
  // max |entry| >= 2^1023 and for subnormal matrices, giving NaN reported as success).
  {
    Mat T, U;
    Mat S = Mat::Zero(2, 2);
    S(0, 0) = 1e308;
    S(1, 1) = 1.0;
    CHECK(mt::francis_schur(S, T, &U) && factors_ok(S, T, U) && mt::all_finite(T));
    for (double tiny : {1e-310, 3e-320}) {
      const Mat G = mt_test::gaussian(4, 4, gen) * tiny;
      // Subnormal entries are rounded to a multiple of 2^-1074 (the smallest subnormal) when
      // T is scaled back: U T U' matches G to the usual 20 n eps plus a few such units.
      CHECK(mt::francis_schur(G, T, &U) && mt::all_finite(T) && mt::all_finite(U));
      CHECK((U.transpose() * U - Mat::Identity(4, 4)).norm() <= 80 * kEps);
      const double unit = std::numeric_limits<double>::denorm_min();
      CHECK((U * T * U.transpose() - G).stableNorm() <= 80 * kEps * G.stableNorm() + 64 * unit);
    }
    // A Schur form beyond the largest double: refused (T would hold Inf), not returned.
    const Mat Big = mt_test::gaussian(5, 5, gen) * 1.7e308;
    CHECK(!mt::francis_schur(Big, T, &U) || (mt::all_finite(T) && factors_ok(Big, T, U)));
    // schur_eigenvalues of a complex pair near the largest double (r + q overflowed).
    Mat B(2, 2);
    B << 1e308, -1.7e308, 1.7e308, -1e308;
    const mt::CVec ev = mt::schur_eigenvalues(B);
    CHECK(std::abs(std::abs(ev(0).imag()) - std::sqrt(1.7 * 1.7 - 1.0) * 1e308) <= 1e-15 * 1e308);
    CHECK(ev(0).real() == 0.0 && ev(1) == std::conj(ev(0)));
  }

  // NaN or Inf: refused at once, not swept to the iteration cap.
  {
    Mat S = mt_test::gaussian(9, 9, gen), T, U;
    S(4, 2) = NAN;
    CHECK(!mt::francis_schur(S, T, &U));
    S(4, 2) = -INFINITY;
    CHECK(!mt::francis_schur(S, T, nullptr));
  }

  // real_schur uses it up to its size limit and falls back above it: both give valid forms.
  for (long n : {14L, 150L}) {
    const Mat S = mt_test::gaussian(n, n, gen);
    Mat T, U;
    CHECK(mt::real_schur(S, T, U));
    CHECK(factors_ok(S, T, U));
  }
  return mt_test::report();
}
