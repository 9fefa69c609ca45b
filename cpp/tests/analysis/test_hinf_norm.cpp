// The discrete-time H-infinity norm (level set on the symplectic pencil, levels certified by
// their bounded-real Riccati equation) against closed forms and dense frequency sweeps, the
// removal of unit-circle modes the transfer function does not see, and the refusal of those
// it does.
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <string>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/analysis/frequency_response.hpp"
#include "minimax_track/analysis/hinf_norm.hpp"
#include "minimax_track/analysis/level_set.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

using mt::Mat;
using mt_test::error_of;
using mt_test::random_stable;
using mt_test::scalar;

namespace {

constexpr double kPi = 3.14159265358979323846;

// max sigma over a dense grid refined by golden section around the best grid point: a
// lower bound of the norm accurate to ~1e-12 for smooth peaks (it brackets the maximum).
double dense_max(const Mat& A, const Mat& B, const Mat& C, const Mat& D) {
  mt::FrequencyResponse G(A, B, C, D);
  const int k = 5000;  // spacing 6e-4 rad/sample: several points across the sharpest peak here
  int best = 0;
  double sbest = -1.0;
  for (int i = 0; i <= k; ++i) {
    const double s = G.sigma_max(kPi * i / k);
    if (s > sbest) sbest = s, best = i;
  }
  double a = kPi * std::max(0, best - 1) / k, b = kPi * std::min(k, best + 1) / k;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 100; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (G.sigma_max(x1) > G.sigma_max(x2)) b = x2; else a = x1;
  }
  return std::max(sbest, G.sigma_max(0.5 * (a + b)));
}

}  // namespace

MT_TEST_MAIN {
  // The frequency response from the Schur form against C (zI - A)^-1 B + D by a complex LU
  // of zI - A. Both are backward stable: they agree to about n eps cond(zI - A) relative to
  // |D| + |C| |(zI - A)^-1 B| (50 n eps cond: the constant covers the Schur form's own
  // backward error, a few n eps, and the products' sums).
  {
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> freq(0.0, kPi);
    for (int trial = 0; trial < 40; ++trial) {
      const int n = trial % 23, m = trial % 7, p = (trial / 2) % 6;
      const Mat A = random_stable(n, gen, 0.2 + 0.75 * (trial % 4) / 3.0);
      const Mat B = mt_test::gaussian(n, m, gen), C = mt_test::gaussian(p, n, gen);
      const Mat D = mt_test::gaussian(p, m, gen);
      const mt::FrequencyResponse G(A, B, C, D);
      for (int k = 0; k < 3; ++k) {
        const double w = k == 0 ? 0.0 : freq(gen);
        const std::complex<double> z = std::polar(1.0, w);
        mt::CMat Z = -A.cast<std::complex<double>>();
        Z.diagonal().array() += z;
        const mt::CMat Bc = B.cast<std::complex<double>>();
        // (No solve with an empty side: Eigen's triangular solve then binds a reference to
        // its null data, which UBSan reports.)
        const mt::CMat X = n && m ? mt::ComplexLu(Z).solve(Bc) : mt::CMat::Zero(n, m);
        const mt::CMat ref = C.cast<std::complex<double>>() * X + D.cast<std::complex<double>>();
        const double cond = n ? Z.norm() * mt::ComplexLu(Z).inverse().norm() : 1.0;
        const double scale = D.norm() + C.norm() * X.norm();
        const mt::CMat got = G.at(w);
        CHECK(got.rows() == p && got.cols() == m);
        CHECK((got - ref).norm() <=
              50.0 * (n + 1) * std::numeric_limits<double>::epsilon() * cond * scale + 1e-300);
        // sigma_max_above: sigma_max itself above the level, a value at or below it below.
        // Levels 1e-6 relative away from sigma_max decide the same whatever the rounding of
        // the Gram matrix (~eps |G|^2): below by |G|_F or by the Cholesky test, above exactly.
        const double s = G.sigma_max(w);
        for (double f : {0.0, 0.3, 0.999999, 1.000001, 3.0}) {
          const double level = f * s, a = G.sigma_max_above(w, level);
          if (s > level && f < 1.0) CHECK(a == s);
          else CHECK(a <= level);
        }
      }
    }
    // On a pole of the circle the response is not finite and sigma_max is +Inf.
    Mat A = Mat::Zero(2, 2);
    A.diagonal() << 1.0, 0.5;
    const mt::FrequencyResponse G(A, Mat::Ones(2, 1), Mat::Ones(1, 2), scalar(0.0));
    CHECK(!G.at(0.0).allFinite());
    CHECK(std::isinf(G.sigma_max(0.0)));
    CHECK(std::isfinite(G.sigma_max(1.0)));
  }
  // 1 / (z - a): |G| = 1 / |e^{jw} - a|, largest at w = 0 for a > 0 and at pi for a < 0.
  // The start frequencies (0 and pi) hold the peak, so the first level is certified by its
  // Riccati equation: no pencil, no sweep.
  for (double a : {0.5, -0.5, 0.9}) {
    auto r = mt::hinf_norm(scalar(a), scalar(1.0), scalar(1.0), scalar(0.0));
    CHECK(std::abs(r.norm - 1.0 / (1.0 - std::abs(a))) < 1e-12 * r.norm);
    CHECK(std::abs(r.peak_frequency - (a > 0 ? 0.0 : kPi)) < 1e-12);
    CHECK(r.upper >= r.norm && r.sweep_max <= r.upper);
    CHECK(r.verified_by == "riccati" && r.iterations == 1 && r.pencil_solves == 0);
  }
  // A resonance (poles 0.995 e^{+-j}): the peak is near w = 1 and sharp; the result must
  // bracket the dense maximum within rtol (1e-8) and never exceed it by more than that.
  {
    const double r0 = 0.995, th = 1.0;
    Mat A(2, 2);
    A << 2 * r0 * std::cos(th), -r0 * r0, 1.0, 0.0;
    Mat B(2, 1), C(1, 2);
    B << 1, 0;
    C << 0.3, -0.1;
    auto r = mt::hinf_norm(A, B, C, scalar(0.05));
    const double ref = dense_max(A, B, C, scalar(0.05));
    CHECK(r.norm >= ref * (1 - 2e-8) && r.norm <= ref * (1 + 1e-12));
    CHECK(std::abs(r.peak_frequency - th) < 1e-2);
    // The peak is off the pole's angle (a probe beside it is higher): climbed to its top
    // between the start frequencies beside it, the first level is proven by the Riccati test.
    CHECK(r.pencil_solves == 0 && r.iterations == 1 && r.verified_by == "riccati");
  }
  // The Riccati test of a level: certified just above the norm (by more than the 2e-8 the
  // result promises, so a level the norm's own rounding cannot reach), refused below it,
  // where the pencil has crossings. The doubling must not converge through a crossing.
  {
    std::mt19937 gen(5);
    for (int trial = 0; trial < 30; ++trial) {
      const int n = 1 + trial % 12, m = 1 + trial % 3, p = 1 + (trial / 2) % 3;
      const Mat A = random_stable(n, gen, 0.3 + 0.69 * (trial % 6) / 5.0);
      const Mat B = mt_test::gaussian(n, m, gen), C = mt_test::gaussian(p, n, gen);
      const Mat D = (trial % 2 ? 0.1 : 0.0) * mt_test::gaussian(p, m, gen);
      const double norm = mt::hinf_norm(A, B, C, D).norm;
      const mt::LevelSet above = mt::level_set(A, B, C, D, norm * (1 + 1e-6));
      CHECK(mt::no_crossing_certified(above, 1e-10));
      CHECK(mt::crossings(above).empty());
      // ... and just below the peak, where the two crossings are close (their distance
      // ~ sqrt(1 - level / norm)): still no stabilising solution.
      for (double below_by : {1e-4, 1e-7, 5e-8}) {
        const mt::LevelSet below = mt::level_set(A, B, C, D, norm * (1 - below_by));
        CHECK(!mt::no_crossing_certified(below, 1e-10));
        CHECK(!mt::crossings(below).empty());
      }
    }
  }
  // Random MIMO systems with D, against the dense sweep; each result names its proof: the
  // Riccati test (no sweep run) or the pencil and the sweep, which decide alone without the
  // Riccati test.
  {
    std::mt19937 gen(7);
    mt::HinfOptions pencil_only;
    pencil_only.riccati_test = false;
    for (int trial = 0; trial < 20; ++trial) {
      const int n = 2 + trial % 9, m = 1 + trial % 3, p = 1 + (trial / 3) % 3;
      Mat A = random_stable(n, gen, 0.3 + 0.65 * (trial % 5) / 4.0);
      Mat B = mt_test::gaussian(n, m, gen), C = mt_test::gaussian(p, n, gen), D = 0.2 * mt_test::gaussian(p, m, gen);
      auto r = mt::hinf_norm(A, B, C, D);
      const double ref = dense_max(A, B, C, D);
      CHECK(r.norm >= ref * (1 - 2e-8));
      CHECK(r.norm <= ref * (1 + 1e-10));
      CHECK(std::abs(mt::FrequencyResponse(A, B, C, D).sigma_max(r.peak_frequency) - r.norm) <=
            1e-13 * r.norm);
      CHECK(r.input_direction.size() == m && std::abs(r.input_direction.norm() - 1) < 1e-12);
      CHECK(r.verified_by == "riccati" || r.verified_by == "sweep");
      CHECK(r.verified_by != "riccati" || r.sweep_points == 0);
      CHECK(r.verified_by != "sweep" || (r.sweep_points > 0 && r.sweep_max <= r.upper));
      CHECK(r.pencil_solves <= r.iterations);
      // Each pencil step climbs every interval above its level: one pencil at most here.
      CHECK(r.verified_by == "riccati" && r.pencil_solves <= 1);
      const mt::HinfNorm t = mt::hinf_norm(A, B, C, D, pencil_only);
      CHECK(t.verified_by == "sweep" && t.pencil_solves == t.iterations);
      CHECK(t.norm >= ref * (1 - 2e-8) && t.norm <= ref * (1 + 1e-10));
    }
  }
  // More random systems: most are proven at the first level (the start's best climbed to its
  // top); where the climb found a lower peak, the pencil finds the other and its climbed
  // level is proven next. Each agrees with the pencil-and-sweep result to 2 rtol.
  {
    std::mt19937 gen(3);
    mt::HinfOptions pencil_only;
    pencil_only.riccati_test = false;
    int first = 0, after_pencil = 0;
    for (int trial = 0; trial < 150; ++trial) {
      const int n = 2 + trial % 11, m = 1 + trial % 3, p = 1 + (trial / 3) % 3;
      const Mat A = random_stable(n, gen, 0.3 + 0.69 * (trial % 7) / 6.0);
      const Mat B = mt_test::gaussian(n, m, gen), C = mt_test::gaussian(p, n, gen);
      const Mat D = (trial % 2 ? 0.1 : 0.0) * mt_test::gaussian(p, m, gen);
      const mt::HinfNorm r = mt::hinf_norm(A, B, C, D), t = mt::hinf_norm(A, B, C, D, pencil_only);
      CHECK(std::abs(r.norm - t.norm) <= 2.5e-8 * t.norm);
      CHECK(r.norm <= t.upper * (1 + 1e-15) && t.norm <= r.upper * (1 + 1e-15));
      if (r.verified_by == "riccati" && r.pencil_solves == 0) ++first;
      if (r.verified_by == "riccati" && r.pencil_solves == 1) ++after_pencil;
    }
    CHECK(first >= 120 && after_pencil >= 1);
  }
  // A unit-circle mode the input does not reach is removed: diag(0.5, 1) with B = e0.
  {
    Mat A = Mat::Zero(2, 2), B(2, 1), C(1, 2);
    A.diagonal() << 0.5, 1.0;
    B << 1, 0;
    C << 1, 1;
    auto r = mt::hinf_norm(A, B, C, scalar(0.0));
    CHECK(std::abs(r.norm - 2.0) < 1e-12);
    CHECK(r.removed_modes == 1);
    // ... and one the output does not see, with an unstable mode (2) too.
    Mat A3 = Mat::Zero(3, 3), B3 = Mat::Ones(3, 1), C3(1, 3);
    A3.diagonal() << 0.5, 1.0, 2.0;
    C3 << 1, 0, 0;
    auto r3 = mt::hinf_norm(A3, B3, C3, scalar(0.0));
    CHECK(std::abs(r3.norm - 2.0) < 1e-12 && r3.removed_modes == 2);
  }
  // A mode on the circle that the transfer function sees is refused, named with its state.
  {
    Mat A = Mat::Zero(2, 2), B = Mat::Ones(2, 1), C = Mat::Ones(1, 2);
    A.diagonal() << 0.5, 1.0;
    mt::ErrorCode code{};
    std::string msg = error_of([&] { mt::hinf_norm(A, B, C, scalar(0.0)); }, &code);
    CHECK(code == mt::ErrorCode::kAssumption);
    CHECK(msg.find("lambda = 1 along x1") != std::string::npos);
    // A Jordan block at 1 whose eigenvector B reaches: PBH calls the mode unreachable (it
    // is, in part), but the transfer function has the pole. The staircase keeps it.
    Mat J(2, 2), e0(2, 1), c(1, 2);
    J << 1, 1, 0, 1;
    e0 << 1, 0;
    c << 1, 0;
    code = {};
    msg = error_of([&] { mt::hinf_norm(J, e0, c, scalar(0.0)); }, &code);
    CHECK(code == mt::ErrorCode::kAssumption);
  }
  // Degenerate sizes: no states (the norm of D), no inputs, a zero transfer function.
  {
    Mat D(2, 2);
    D << 3, 0, 0, 4;
    CHECK(std::abs(mt::hinf_norm(Mat(0, 0), Mat(0, 2), Mat(2, 0), D).norm - 4.0) < 1e-15);
    CHECK(mt::hinf_norm(scalar(0.5), Mat(1, 0), scalar(1.0), Mat(1, 0)).norm == 0.0);
    CHECK(mt::hinf_norm(scalar(0.5), scalar(0.0), scalar(1.0), scalar(0.0)).norm == 0.0);
    // A rotation (modes on the circle) with no output: every state is unobserved, so the
    // seen part is empty and the norm is that of D (the fuzz found a crash here).
    const double c = std::cos(0.3), s = std::sin(0.3);
    Mat R(2, 2);
    R << c, -s, s, c;
    CHECK(mt::hinf_norm(R, Mat::Ones(2, 1), Mat(0, 2), Mat(0, 1)).norm == 0.0);
    CHECK(mt::hinf_norm(R, Mat(2, 0), Mat::Ones(1, 2), Mat(1, 0)).removed_modes == 2);
  }
  // The level set needs gamma > sigma_max(D) (gamma^2 I - D'D > 0); the norm is >= |D|, so
  // a first lower bound below |D| must start the iteration just above |D| instead.
  {
    // |G| = |-1 + 0.3 / (e^{jw} + 0.9)| is 0.84 at w = 0 and 4 at w = pi.
    const mt::HinfNorm h = mt::hinf_norm(scalar(-0.9), scalar(0.3), scalar(1.0), scalar(-1.0));
    CHECK(std::abs(h.norm - 4.0) < 1e-12 && std::abs(h.peak_frequency - kPi) < 1e-12);
    // e = yr - r style: D = -I with a tracking loop (G(1) = 0), peak above 1 between.
    Mat A(2, 2), B(2, 1), C(1, 2);
    A << 0.5, 0.2, -0.2, 0.5;
    B << 1, 0;
    C << 0.25, 0.25;
    const double g1 = (C * (Mat::Identity(2, 2) - A).inverse() * B)(0, 0);
    const mt::HinfNorm t = mt::hinf_norm(A, B, C / g1, scalar(-1.0));
    CHECK(t.norm >= 1.0 && std::abs(t.norm - dense_max(A, B, C / g1, scalar(-1.0))) < 1e-9 * t.norm);
  }
  // Bad input: NaN, wrong shapes, options out of range.
  {
    mt::ErrorCode code{};
    error_of([&] { mt::hinf_norm(scalar(NAN), scalar(1), scalar(1), scalar(0)); }, &code);
    CHECK(code == mt::ErrorCode::kNotFinite);
    error_of([&] { mt::hinf_norm(scalar(0.5), Mat::Ones(2, 1), scalar(1), scalar(0)); }, &code);
    CHECK(code == mt::ErrorCode::kShape);
    mt::HinfOptions opt;
    opt.rtol = 0.0;
    error_of([&] { mt::hinf_norm(scalar(0.5), scalar(1), scalar(1), scalar(0), opt); }, &code);
    CHECK(code == mt::ErrorCode::kInvalidOption);
  }
  return mt_test::report();
}
