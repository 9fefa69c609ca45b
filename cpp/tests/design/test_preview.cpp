// Preview gains (design/preview.hpp): Kp_j = Ru^-1 B' M2 T^j Q Hr against powers of T
// formed directly, the tail against its series, the ramp identity for every Np, Np = 0 is
// the paper's -KS2 bit for bit, the reach is where ||T^j|| crosses its threshold, and bad
// inputs throw.
#include <cmath>
#include <cstdio>

#include "check.hpp"
#include "plants.hpp"
#include "minimax_track/design/design.hpp"
#include "minimax_track/design/preview.hpp"
#include "minimax_track/linalg/error.hpp"

using mt::Mat;

MT_TEST_MAIN {
  const mt::Plant p = mt_test::double_integrator();
  const mt::Weights w = mt_test::double_integrator_weights();
  mt::DesignOptions opt;
  opt.gamma_margin = 1.5;  // away from the edge where KS2 explodes (test_design.cpp)
  const mt::Design D = mt::design(p, w, opt);
  const long n = p.n(), m = p.m(), r = p.r();
  const Mat W = w.Ru.llt().solve(p.B.transpose() * D.M2);
  const Mat QH = D.Q * D.Hr;

  for (long Np : {0L, 1L, 7L, 60L}) {
    const mt::PreviewGains pg = mt::preview_gains(D, p.B, w.Ru, Np);
    CHECK(pg.Np == Np && pg.Kp.rows() == m && pg.Kp.cols() == Np * r);
    CHECK(pg.ramp_residual <= opt.tol.identity);
    // Kp_j against T^j formed as a power (another order of products: rounding only).
    Mat Tj = Mat::Identity(n, n);
    double worst = 0;
    for (long j = 1; j <= Np; ++j) {
      Tj = (Tj * D.T).eval();
      const Mat ref = W * Tj * QH;
      worst = std::max(worst, (pg.Kp.middleCols((j - 1) * r, r) - ref).norm() / W.norm() / QH.norm());
    }
    CHECK(worst < 1e-12);
    // The tail against its series sum_{j>Np} T^j Q Hr (a, weight 1) and (j - Np) (b),
    // summed until the terms are below rounding.
    Mat Sa = Mat::Zero(n, r), Sb = Mat::Zero(n, r), X = D.T * Tj * QH;
    for (long i = 1; i < 100000 && X.norm() > 1e-18 * QH.norm(); ++i) {
      Sa += X;
      Sb += double(i) * X;
      X = (D.T * X).eval();
    }
    CHECK((pg.Ka - W * Sa).norm() <= 1e-10 * (W * Sa).norm());
    if (Np > 0) CHECK((pg.Kb - W * Sb).norm() <= 1e-10 * (W * Sb).norm());
    // The ramp identity, summed here again.
    Mat R = double(Np) * pg.Ka + pg.Kb + D.KS2;
    for (long j = 1; j <= Np; ++j) R += double(j) * pg.Kp.middleCols((j - 1) * r, r);
    CHECK(R.norm() <= 1e-9 * D.KS2.norm());
    if (Np == 0) CHECK((pg.Kb + D.KS2).norm() == 0.0);
    std::printf("Np = %ld: ramp residual %.3g, reach %ld\n", Np, pg.ramp_residual, pg.reach);
  }

  // The reach: the first crossing of rel x the peak, by direct powers.
  {
    const long reach = mt::preview_reach(D.T);
    Mat Tj = Mat::Identity(n, n);
    double peak = std::sqrt(double(n));
    long first = 0;
    for (long j = 1; j <= 4 * reach + 10 && !first; ++j) {
      Tj = (Tj * D.T).eval();
      peak = std::max(peak, Tj.norm());
      if (Tj.norm() <= mt::kPreviewReachTol * peak) first = j;
    }
    std::printf("reach %ld, first crossing by direct powers %ld\n", reach, first);
    // The search fixes its peak from the squares, so the two can differ only where the
    // norm sequence is flat around the threshold: by a step or two.
    CHECK(first > 0 && std::abs(first - reach) <= 2);
    // A diagonal T with ||T^j|| = 0.5^j sqrt(n)... relative to ||T^0||_F = sqrt(n): 0.5^j
    // <= 1e-6 first at j = 20.
    CHECK(mt::preview_reach(0.5 * Mat::Identity(3, 3)) == 20);
    CHECK(mt::preview_reach(Mat::Zero(2, 2)) == 1);
  }

  auto throws = [](mt::ErrorCode code, auto fn) {
    try { fn(); } catch (const mt::Error& e) { return e.code() == code; }
    return false;
  };
  CHECK(throws(mt::ErrorCode::kInvalidOption, [&] { mt::preview_gains(D, p.B, w.Ru, -1); }));
  CHECK(throws(mt::ErrorCode::kShape, [&] { mt::preview_gains(D, p.B.transpose(), w.Ru, 3); }));
  CHECK(throws(mt::ErrorCode::kInvalidOption, [&] { mt::preview_reach(Mat::Identity(2, 2)); }));
  CHECK(throws(mt::ErrorCode::kInvalidOption, [&] { mt::preview_gains(mt::Design{}, p.B, w.Ru, 3); }));
  return mt_test::report();
}
