// Pole placement in C++ alone: eig(A - B K) equals the poles for m = 1, 2 and n, with
// real, complex and repeated poles; m = 1 agrees with Ackermann's formula (K is unique
// there); each precondition throws its error code.
#include "check.hpp"
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/place.hpp"


using cd = std::complex<double>;
using mt::Mat;
using CVec = Eigen::VectorXcd;

// Largest distance from a requested pole to its eigenvalue of Acl (greedy nearest),
// computed independently of the library's own matching.
static double mismatch(const Mat& Acl, const CVec& poles) {
  CVec mu = mt::eigenvalues(Acl, "Acl");
  std::vector<bool> used(mu.size(), false);
  double worst = 0.0;
  for (long i = 0; i < poles.size(); ++i) {
    long best = -1;
    for (long k = 0; k < mu.size(); ++k)
      if (!used[k] && (best < 0 || std::abs(mu(k) - poles(i)) < std::abs(mu(best) - poles(i))))
        best = k;
    used[best] = true;
    worst = std::max(worst, std::abs(mu(best) - poles(i)));
  }
  return worst;
}

static bool throws(mt::ErrorCode code, const std::function<void()>& fn) {
  try {
    fn();
  } catch (const mt::Error& e) {
    if (e.code() != code) std::printf("  unexpected code, message: %s\n", e.what());
    return e.code() == code;
  }
  return false;
}

static CVec poles_of(std::initializer_list<cd> list) {
  CVec p(static_cast<long>(list.size()));
  long i = 0;
  for (cd z : list) p(i++) = z;
  return p;
}

MT_TEST_MAIN {
  std::srand(11);
  const cd i1(0, 1);

  // MIMO, real and complex poles. The tolerance 1e-10 allows cond(X) up to ~1e4 times the
  // rounding level of these O(1) matrices; the measured mismatch is ~1e-15.
  {
    Mat A = 0.5 * Mat::Random(6, 6), B = Mat::Random(6, 2);
    CVec p = poles_of({0.1, -0.2, 0.3 + 0.4 * i1, 0.3 - 0.4 * i1, 0.5 + 0.1 * i1, 0.5 - 0.1 * i1});
    mt::PlaceResult r = mt::solve_place(A, B, p);
    CHECK(r.K.rows() == 2 && r.K.cols() == 6);
    CHECK(mismatch(A - B * r.K, p) < 1e-10);
    CHECK(r.max_error <= r.tolerance);
    CHECK(r.sweeps >= 1);
    // Ordering of the placed poles: real ascending, then pairs with Im < 0 first.
    CHECK(r.poles(0) == cd(-0.2) && r.poles(1) == cd(0.1));
    CHECK(r.poles(2).imag() < 0 && r.poles(3) == std::conj(r.poles(2)));
    // The reported eigenvalues are matched to the poles entry by entry.
    CHECK((r.eigenvalues - r.poles).cwiseAbs().maxCoeff() == r.max_error);
  }

  // Single input: K is unique, so it must equal Ackermann's K = e_n' C^-1 phi(A).
  {
    const long n = 4;
    Mat A = Mat::Random(n, n), B = Mat::Random(n, 1);
    CVec p = poles_of({0.2 + 0.5 * i1, 0.2 - 0.5 * i1, -0.4, 0.7});
    Mat K = mt::place(A, B, p);
    Mat C(n, n);
    C.col(0) = B;
    for (long k = 1; k < n; ++k) C.col(k) = A * C.col(k - 1);
    // phi(A) = prod (A - p_k I), real since the poles are closed under conjugation.
    Eigen::MatrixXcd phi = Eigen::MatrixXcd::Identity(n, n);
    for (long k = 0; k < n; ++k)
      phi = phi * (A.cast<cd>() - p(k) * Eigen::MatrixXcd::Identity(n, n));
    Mat en = Mat::Zero(1, n);
    en(0, n - 1) = 1.0;
    Mat Kack = en * C.inverse() * phi.real();
    CHECK(phi.imag().norm() < 1e-12 * phi.real().norm());
    // Relative 1e-8: cond(C) of this 4 x 4 system is ~1e2-1e3, Ackermann loses that much.
    CHECK((K - Kack).norm() <= 1e-8 * Kack.norm());
    CHECK(mismatch(A - B * K, p) < 1e-10);
  }

  // m = n: X = I, K = B^-1 (A - D), no sweeps, condition 1.
  {
    Mat A = Mat::Random(3, 3), B = Mat::Random(3, 3) + 3.0 * Mat::Identity(3, 3);
    CVec p = poles_of({0.5, 0.1 + 0.2 * i1, 0.1 - 0.2 * i1});
    mt::PlaceResult r = mt::solve_place(A, B, p);
    CHECK(r.sweeps == 0);
    CHECK(std::abs(r.condition - 1.0) < 1e-12);
    CHECK(mismatch(A - B * r.K, p) < 1e-12);
  }

  // A pole repeated rank(B) = 2 times (semisimple: two independent eigenvectors).
  {
    Mat A = Mat::Random(4, 4), B = Mat::Random(4, 2);
    CVec p = poles_of({0.5, 0.5, -0.3, 0.2});
    Mat K = mt::place(A, B, p);
    CHECK(mismatch(A - B * K, p) < 1e-10);
    // Semisimple: rank(A - B K - 0.5 I) = n - 2.
    const mt::Vec s = mt::singular_values(Mat(A - B * K - 0.5 * Mat::Identity(4, 4)));
    CHECK(s(2) < 1e-10 && s(1) > 1e-3);
  }

  // Preconditions.
  {
    Mat A = Mat::Random(4, 4), B = Mat::Random(4, 2);
    CVec p = poles_of({0.1, 0.2, 0.3, 0.4});
    using mt::ErrorCode;
    CHECK(throws(ErrorCode::kShape, [&] { mt::place(A, B, p.head(3)); }));
    CHECK(throws(ErrorCode::kShape, [&] { mt::place(A, B.topRows(3), p); }));
    CHECK(throws(ErrorCode::kShape, [&] { mt::place(A.leftCols(3), B, p); }));
    CVec pn = p;
    pn(1) = cd(std::nan(""), 0.0);
    CHECK(throws(ErrorCode::kNotFinite, [&] { mt::place(A, B, pn); }));
    Mat An = A;
    An(2, 2) = INFINITY;
    CHECK(throws(ErrorCode::kNotFinite, [&] { mt::place(An, B, p); }));
    CHECK(throws(ErrorCode::kAssumption,
                 [&] { mt::place(A, B, poles_of({0.1, 0.2, 0.3 + i1, 0.3 + i1})); }));
    CHECK(throws(ErrorCode::kAssumption, [&] { mt::place(A, B, poles_of({0.1, 0.1, 0.1, 0.4})); }));
    Mat Bdef(4, 2);
    Bdef << B.col(0), 2.0 * B.col(0);
    CHECK(throws(ErrorCode::kAssumption, [&] { mt::place(A, Bdef, p); }));
    // Uncontrollable mode 0.9 (x3 decoupled from the input): placeable only if requested.
    Mat Au = Mat::Zero(3, 3);
    Au << 1, 1, 0, 0, 1, 0, 0, 0, 0.9;
    Mat Bu(3, 1);
    Bu << 0, 1, 0;
    CHECK(throws(ErrorCode::kAssumption, [&] { mt::place(Au, Bu, poles_of({0.1, 0.2, 0.3})); }));
    CVec pu = poles_of({0.1, 0.2, 0.9});
    CHECK(mismatch(Au - Bu * mt::place(Au, Bu, pu), pu) < 1e-12);
    mt::PlaceOptions bad;
    bad.max_sweeps = -1;
    CHECK(throws(ErrorCode::kInvalidOption, [&] { mt::place(A, B, p, bad); }));
    // An impossible verification cap: the rounding-level mismatch exceeds it.
    mt::PlaceOptions strict;
    strict.verify_cap = 1e-30;
    CHECK(throws(ErrorCode::kNotVerified, [&] { mt::place(A, B.leftCols(1), p, strict); }));
  }


  return mt_test::report();
}
