// The Riccati machinery below solve_dare, in C++ alone (and so under the sanitizers):
// the Stein solver, the Lyapunov stability certificate, the extended-pencil Schur method
// and the automatic fallback when doubling breaks down or R is singular.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/stability.hpp"
#include "minimax_track/riccati/dare.hpp"
#include "minimax_track/riccati/dare_diagnose.hpp"
#include "minimax_track/riccati/dare_schur.hpp"
#include "minimax_track/riccati/stein.hpp"

using mt::Mat;
using mt_test::scalar;

namespace {
double rel(const Mat& a, const Mat& b) { return (a - b).norm() / b.norm(); }

// max_ij |res_ij| / size_ij for X = A'XA - A'XB (I + B'XB)^-1 B'XA + Q (R = I), size the sum of
// the terms' magnitudes: a relative residual that no diagonal scaling of the states changes.
double componentwise_residual(const Mat& A, const Mat& B, const Mat& Q, const Mat& X) {
  const long m = B.cols();
  const Mat W = (Mat::Identity(m, m) + B.transpose() * X * B).inverse(), AXB = A.transpose() * X * B;
  const Mat res = A.transpose() * X * A - X - AXB * W * AXB.transpose() + Q;
  const Mat size = A.cwiseAbs().transpose() * X.cwiseAbs() * A.cwiseAbs() + X.cwiseAbs() +
                   AXB.cwiseAbs() * W.cwiseAbs() * AXB.cwiseAbs().transpose() + Q.cwiseAbs();
  return res.cwiseAbs().cwiseQuotient(size).maxCoeff();
}
}  // namespace

MT_TEST_MAIN {
  // Stein: S'WS - W = C and S W S' - W = C solved to rounding for a non-normal stable S.
  {
    Mat S(3, 3);
    S << 0.5, 2.0, 0.0, 0.0, -0.3, 1.0, 0.1, 0.0, 0.8;
    Mat C(3, 3);
    C << 1, 2, 3, 2, 5, 1, 3, 1, 4;
    mt::SteinSolver stein(S);
    Mat W = stein.solve(C), Z = stein.solve_adjoint(C);
    CHECK(rel(S.transpose() * W * S - W, C) < 1e-13);
    CHECK(rel(S * Z * S.transpose() - Z, C) < 1e-13);
  }
  // Stability: a nilpotent Jordan block is certified stable; a unit eigenvalue, or one a
  // rounding step inside the circle, is not.
  {
    Mat N = Mat::Zero(6, 6);
    N.diagonal(1).setConstant(3.0);
    CHECK(mt::check_stable(N).stable);
    Mat U = Mat::Identity(2, 2);
    U(0, 0) = 1.0 - 1e-16;
    CHECK(!mt::check_stable(U).stable);
    U(0, 0) = 0.999;
    mt::StabilityCheck c = mt::check_stable(U);
    CHECK(!c.stable);  // the other eigenvalue is 1
    CHECK(std::abs(c.radius - 1.0) < 1e-15);
  }
  // Breakdown at the start: A = 3, B = 1, Q = -1, R = 1 (I + G H = 0); X = (7 + sqrt 45) / 2.
  {
    mt::DareResult res = mt::solve_dare(scalar(3.0), scalar(1.0), scalar(-1.0), scalar(1.0));
    CHECK(std::abs(res.X(0, 0) - 0.5 * (7.0 + std::sqrt(45.0))) < 1e-14 * 7.0);
    CHECK(res.method == "schur");
    CHECK(res.fallback_reason.find("broke down") != std::string::npos);
    CHECK(res.stabilizing);
  }
  // Singular R: the extended pencil gives the solution; doubling is not even tried.
  {
    Mat A(2, 2), B(2, 2);
    A << 0.9, 0.3, -0.2, 1.1;
    B << 1.0, 0.0, 0.5, 1.0;
    Mat R = Mat::Zero(2, 2);
    R(0, 0) = 1.0;
    mt::PencilSolution ps = mt::dare_pencil(A, B, Mat::Identity(2, 2), R, Mat());
    mt::DareResult res = mt::solve_dare(A, B, Mat::Identity(2, 2), R);
    CHECK(res.method == "schur");
    CHECK(res.residual < 1e-14);
    CHECK(rel(ps.X, res.X) < 1e-10);
    CHECK(res.condition >= 1.0);
  }
  // An unexcited unit mode (A = I): no stabilising solution, named, never returned.
  {
    Mat A = Mat::Identity(2, 2), B(2, 1), Q(2, 2);
    B << 0.1, -0.5;
    Q << 0.01, -0.01, -0.01, 0.01;  // (0.1, -0.1)(0.1, -0.1)': misses (1, 1)
    bool named = false;
    try {
      mt::solve_dare(A, B, Q, scalar(1.0));
    } catch (const mt::Error& e) {
      named = e.code() == mt::ErrorCode::kAssumption &&
              std::string(e.what()).find("Q does not see") != std::string::npos;
    }
    CHECK(named);
  }
  // Empty state and bad options are input errors, not crashes.
  {
    bool shape = false, option = false;
    try {
      mt::solve_dare(Mat(0, 0), Mat(0, 1), Mat(0, 0), scalar(1.0));
    } catch (const mt::Error& e) {
      shape = e.code() == mt::ErrorCode::kShape;
    }
    mt::DareOptions opt;
    opt.tol = NAN;
    try {
      mt::solve_dare(scalar(0.5), scalar(1.0), scalar(1.0), scalar(1.0), Mat(), opt);
    } catch (const mt::Error& e) {
      option = e.code() == mt::ErrorCode::kInvalidOption;
    }
    CHECK(shape && option);
  }
  // DareOptions::stall_doublings: a doubling whose A_k never falls (a rotation on the unit
  // circle with G = 0: A_k = A^(2^k) keeps its norm and H_k grows without end) stops at the
  // threshold, saying so; off (0) it runs on (and X is then refused as not stabilising); a converging solve
  // (A_k falling from the first doubling) is not stopped even at threshold 1; bad values are
  // option errors.
  {
    Mat A(2, 2);
    A << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
    // (The early stop is thrown as DoublingStalled, the cap as a plain Error: the gamma
    // search re-checks only the former. A cap below the threshold is the cap.)
    auto message = [&](int stall, const Mat& Am, int cap = 200) {
      mt::DareOptions opt;
      opt.stall_doublings = stall;
      opt.max_iter = cap;
      try {
        mt::solve_dare_sda(Am, Mat::Zero(2, 2), Mat::Identity(2, 2), opt);
      } catch (const mt::DoublingStalled& e) {
        return std::string("stalled ") + mt::code_name(e.code()) + ": " + e.what();
      } catch (const mt::Error& e) {
        return std::string(mt::code_name(e.code())) + ": " + e.what();
      }
      return std::string("solved");
    };
    const std::string stopped = message(12, A), capped = message(0, A), short_cap = message(12, A, 8);
    CHECK(stopped.find("stalled no_convergence: Riccati doubling stopped early after 12 doublings") == 0);
    CHECK(capped != "solved" && capped.find("stopped early") == std::string::npos);
    CHECK(short_cap.find("no_convergence: Riccati doubling did not converge in 8") == 0);
    CHECK(message(1, 0.5 * A) == "solved");
    CHECK(message(-1, A).find("invalid_option: stall_doublings must be in [0, 200], got -1") == 0);
    CHECK(message(201, A).find("invalid_option") == 0);
  }
  // The diagnosis of a failed solve on a badly balanced A (D A D^-1 with D over 1e-50 ..
  // 1e50): its unbalanced Schur form gave eigenvalues of 1e12-1e40 for a spectral radius of
  // 0.5, which the PBH test then named "not stabilisable" (an InputError about good input).
  // On the balanced system no unstable mode exists, so nothing is named.
  {
    std::mt19937 gen(31);
    std::uniform_int_distribution<int> exponent(-50, 50);
    for (int trial = 0; trial < 10; ++trial) {
      const long n = 4 + trial, m = 1 + trial % 3;
      const Mat A0 = mt_test::random_stable(n, gen, 0.5);
      mt::Vec g(n);
      for (long i = 0; i < n; ++i) g(i) = std::pow(10.0, exponent(gen));
      const Mat A = g.asDiagonal() * A0 * g.cwiseInverse().asDiagonal();
      const Mat B = mt_test::gaussian(n, m, gen) * 1e-40;
      CHECK(mt::diagnose_problem(A, B, Mat::Identity(n, n), Mat::Identity(m, m), Mat(), 1e-8).empty());
    }
    // A mode that is truly unreachable and unstable is still named, balanced or not.
    Mat A = Mat::Zero(3, 3);
    A << 2.0, 0.0, 0.0, 1e30, 0.3, 0.0, 0.0, 1e-30, 0.1;  // graded, lower bidiagonal
    Mat B = Mat::Zero(3, 1);
    B(2, 0) = 1.0;  // x2 feeds nothing back: x0 (lambda = 2) and x1 (0.3) are unreachable
    const std::string cause = mt::diagnose_problem(A, B, Mat::Identity(3, 3), mt_test::scalar(1.0), Mat(), 1e-8);
    CHECK(cause.find("(A, B) is not stabilisable: 1 mode(s)") == 0 && cause.find("lambda = 2") != std::string::npos);
  }
  // Graded coordinates (a fuzz: A = D A0 D^-1 with D over 1e-50 .. 1e50, B Gaussian times
  // 1e-150 .. 1e150): the balancing's D^-1 grades B as well, and modes along its small rows
  // looked unreached there, so 46 of 400 such systems were named "not stabilisable" (an
  // InputError) though a Gaussian B reaches every mode. A mode is now named only if its w
  // also fails the test in A's own states. Truly unreached modes, permuted and graded the
  // same way, are still named every time; before, the pencil's rank test of [B; -S; R]
  // relative to the stack's norm took the blame in 21 and 80 of 300 ("rank 1 < m = 2" beside
  // R = I, and R + B'XB = I at X = 0), a wrong reason given for a right verdict.
  {
    std::mt19937 gen(7);
    std::uniform_int_distribution<int> grade(-50, 50), bscale(-150, 150);
    auto graded = [&](long n) {
      mt::Vec g(n);
      for (long i = 0; i < n; ++i) g(i) = std::pow(10.0, grade(gen));
      return g;
    };
    for (int trial = 0; trial < 60; ++trial) {
      const long n = 2 + trial % 9, m = 1 + (trial / 9) % n;
      const Mat A0 = mt_test::random_stable(n, gen, 1.2);  // scaled to spectral radius 1.2
      const mt::Vec g = graded(n);
      const Mat A = g.asDiagonal() * A0 * g.cwiseInverse().asDiagonal();
      const Mat B = mt_test::gaussian(n, m, gen) * std::pow(10.0, bscale(gen));
      const std::string cause = mt::diagnose_problem(A, B, Mat::Identity(n, n), Mat::Identity(m, m), Mat(), 1e-8);
      CHECK(cause.find("not stabilisable") == std::string::npos);
    }
    for (int trial = 0; trial < 40; ++trial) {
      // [A11 A12; 0 A22], B = [B1; 0]: A22's modes (radius 1.3) are unreached.
      const long n = 3 + trial % 8, k = 1 + trial % (n - 1), m = 1 + trial % (n - k);
      Mat A0 = mt_test::gaussian(n, n, gen);
      A0.bottomLeftCorner(k, n - k).setZero();
      A0.topLeftCorner(n - k, n - k) = mt_test::random_stable(n - k, gen, 0.8);
      A0.bottomRightCorner(k, k) = mt_test::random_stable(k, gen, 1.3);
      Mat B0 = Mat::Zero(n, m);
      B0.topRows(n - k) = mt_test::gaussian(n - k, m, gen);
      const mt::Vec g = graded(n);
      const Mat A = g.asDiagonal() * A0 * g.cwiseInverse().asDiagonal();
      const Mat B = g.asDiagonal() * B0 * std::pow(10.0, bscale(gen) / 2);
      const std::string cause = mt::diagnose_problem(A, B, Mat::Identity(n, n), Mat::Identity(m, m), Mat(), 1e-8);
      CHECK(cause.find("(A, B) is not stabilisable") == 0);
      std::string pencil = "solved";
      try {
        mt::dare_pencil(A, B, Mat::Identity(n, n), Mat::Identity(m, m), Mat());
      } catch (const mt::Error& e) {
        pencil = e.what();
      }
      CHECK(pencil.find("[B; -S; R] has rank") == std::string::npos);
    }
  }
  // States in units far apart: A = g A0 g^-1, B = g B0 with g over 1e-6 .. 1e6 (a Gaussian
  // plant), Q = I, R = I. Neither method solved most of them as given (cond(I + G H) ~
  // 1e20-1e34, the Cayley transform singular to working precision), and the two they solved
  // had condition estimates of 1e14-1e17; the balanced equation (dare_balance.hpp) is solved
  // and verified where it is well scaled. Checked independently in the plant's coordinates
  // x0 = g^-1 x: X0 = g X g has a componentwise relative residual at rounding level (a
  // measure no diagonal scaling changes; 1e-10 is a million times what was measured) and
  // closes a stable loop A0 - B0 K0, K0 = K g, whose eigenvalues are accurate there.
  {
    std::mt19937 gen(17);
    std::uniform_real_distribution<double> grade(-6.0, 6.0);
    int rescaled = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const long n = 4 + trial % 5, m = 1 + trial % 2;
      const Mat A0 = mt_test::random_stable(n, gen, 1.05), B0 = mt_test::gaussian(n, m, gen);
      mt::Vec g(n);
      for (long i = 0; i < n; ++i) g(i) = std::pow(10.0, grade(gen));
      const Mat A = g.asDiagonal() * A0 * g.cwiseInverse().asDiagonal(), B = g.asDiagonal() * B0;
      mt::DareResult r;
      try {
        r = mt::solve_dare(A, B, Mat::Identity(n, n), Mat::Identity(m, m), Mat(), mt::DareOptions());
      } catch (const mt::Error&) {
        CHECK(false);  // no stabilising solution found
        continue;
      }
      rescaled += r.fallback_reason.find("solved with the states rescaled") != std::string::npos;
      const Mat X0 = g.asDiagonal() * r.X * g.asDiagonal(), K0 = r.gain * g.asDiagonal();
      const Mat Q0 = g.cwiseAbs2().asDiagonal();
      CHECK(componentwise_residual(A0, B0, Q0, X0) <= 1e-10);
      CHECK(mt::spectral_radius(A0 - B0 * K0) < 1.0);
    }
    CHECK(rescaled >= 6);  // most of them need the balancing (measured: all 12)
    // The doubling's own form (the gamma search's trials): a breakdown as given, and
    // solve_dare_sda_rescaled's balanced solve, mapped back, with the same checks.
    const long n = 6, m = 2;
    const Mat A0 = mt_test::random_stable(n, gen, 1.05), B0 = mt_test::gaussian(n, m, gen);
    mt::Vec g(n);
    for (long i = 0; i < n; ++i) g(i) = std::pow(10.0, -6.0 + 12.0 * double(i) / double(n - 1));
    const Mat A = g.asDiagonal() * A0 * g.cwiseInverse().asDiagonal(), B = g.asDiagonal() * B0;
    const Mat G = B * B.transpose(), H = Mat::Identity(n, n);
    bool broke = false;
    try {
      mt::solve_dare_sda(A, G, H);
    } catch (const mt::Error& e) {
      broke = e.code() == mt::ErrorCode::kBreakdown;
    }
    CHECK(broke);
    mt::Vec scales;
    const mt::DareResult r = mt::solve_dare_sda_rescaled(A, G, H, mt::DareOptions(), scales);
    CHECK(scales.size() == n && r.stabilizing);
    const Mat X = scales.cwiseInverse().asDiagonal() * r.X * scales.cwiseInverse().asDiagonal();
    const Mat X0 = g.asDiagonal() * X * g.asDiagonal(), Q0 = g.cwiseAbs2().asDiagonal();
    CHECK(componentwise_residual(A0, B0, Q0, X0) <= 1e-10);
  }
  // The Schur method's rank test of [B; -S; R] at large scales: squared column norms of
  // R = 1e200 overflowed and a full-rank [B; R] came out as rank 0 ("R + B'XB is singular for
  // every X", an InputError about a solvable equation; 25 of 300 fuzz cases). Scaled by a
  // power of 2 first, it is rank 2. The equation: X = Q / (1 - 0.25), the control term
  // ~1e-200; the doubling solves it, and the pencil must not call it rank-deficient.
  {
    std::mt19937 gen(5);
    const Mat A = 0.5 * Mat::Identity(3, 3), B = mt_test::gaussian(3, 2, gen);
    const Mat R = 1e200 * Mat::Identity(2, 2);
    std::string what = "solved";
    try {
      const mt::PencilSolution ps = mt::dare_pencil(A, B, Mat::Identity(3, 3), R, Mat());
      CHECK((ps.X - Mat::Identity(3, 3) / 0.75).norm() <= 1e-12);
    } catch (const mt::Error& e) {
      what = e.what();
    }
    CHECK(what == "solved");
    const mt::DareResult res = mt::solve_dare(A, B, Mat::Identity(3, 3), R, Mat(), mt::DareOptions());
    CHECK((res.X - Mat::Identity(3, 3) / 0.75).norm() <= 1e-12);
  }
  // The condition estimate is scale-free in (B, R) -> (s B, s^2 R): the same X and the same
  // condition (Eigen's norm() of R = 1e200 overflowed, and the estimate came out Inf).
  {
    mt::DareOptions opt;
    opt.estimate_condition = true;
    const Mat A = mt_test::scalar(0.5), Q = mt_test::scalar(1.0);
    const mt::DareResult one = mt::solve_dare(A, mt_test::scalar(1.0), Q, mt_test::scalar(1.0), Mat(), opt);
    for (double s : {1e100, 1e150, 1e-150}) {
      const mt::DareResult big = mt::solve_dare(A, mt_test::scalar(s), Q, mt_test::scalar(s * s), Mat(), opt);
      CHECK(std::abs(big.X(0, 0) - one.X(0, 0)) <= 1e-14 * one.X(0, 0));
      CHECK(std::abs(big.condition - one.condition) <= 1e-12 * one.condition);
    }
  }
  if (!mt_test::failures()) std::printf("test_riccati: all checks passed\n");
  return mt_test::report();
}
