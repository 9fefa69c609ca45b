#include "minimax_track/analysis/hinf_norm.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "minimax_track/analysis/circle_split.hpp"
#include "minimax_track/analysis/level_set.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/modes.hpp"

namespace mt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The verification sweep: a uniform grid offset from the starting frequencies, plus points
// around the angle of each resonant pole (within kResonant of the circle) at multiples of its
// distance to the circle; elsewhere the response is smooth on the grid's scale.
constexpr int kSweepMin = 64;
// Golden-section steps that shrink a sweep interval to ~1e-13 of itself (0.618^60).
constexpr int kGoldenSteps = 60;
constexpr double kResonant = 0.2;
// The Riccati test's backward error in H, relative to rtol: a hundredth of the level's margin
// 2 rtol. Below kSmallestResidual (rtol < 1e-11) rounding alone exceeds it: no test.
constexpr double kCertificateResidual = 1e-2;
constexpr double kSmallestResidual = 1e-13;
// Offset of the two probes beside the start's best (rad/sample).
constexpr double kProbe = 1e-5;

// Golden-section steps that climb an interval above a level to its top before the next
// level: sigma_max there to 0.382^24 ~ 1e-10 of its gap to the peak.
constexpr int kClimbSteps = 24;

// The frequency of the largest sigma_max in [a, b] by golden section, one evaluation per step
// (the top of a peak the interval holds; one of its local maxima if it holds several).
double golden_peak(const FrequencyResponse& G, double a, double b, int steps) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = G.sigma_max(x1), f2 = G.sigma_max(x2);
  for (int k = 0; k < steps; ++k) {
    if (f1 > f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - g * (b - a), f1 = G.sigma_max(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + g * (b - a), f2 = G.sigma_max(x2);
    }
  }
  return f1 > f2 ? x1 : x2;
}

// Frequencies of the first lower bound: 0, pi and the angle of every pole.
std::vector<double> start_frequencies(const CVec& poles) {
  std::vector<double> w{0.0, kPi};
  for (long i = 0; i < poles.size(); ++i) w.push_back(std::abs(std::arg(poles(i))));
  return w;
}

std::vector<double> sweep_frequencies(const CVec& poles, double w_peak) {
  const int k = std::max<int>(kSweepMin, int(poles.size()));
  std::vector<double> w;
  for (int i = 0; i < k; ++i) w.push_back(kPi * (i + 0.5) / k);
  for (long i = 0; i < poles.size(); ++i) {
    const double theta = std::abs(std::arg(poles(i))), d = 1.0 - std::abs(poles(i));
    if (d > kResonant || poles(i).imag() < 0.0) continue;
    for (double f : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0}) w.push_back(theta + f * d);
  }
  for (double f : {-1e-3, -1e-5, 1e-5, 1e-3}) w.push_back(w_peak + f);
  for (double& x : w) x = std::clamp(x, 0.0, kPi);
  return w;
}

// Refuses a mode on or outside the circle that the transfer function sees: the first
// channel (i, j) whose outer part does not vanish names its modes.
void check_outer_part(const CircleSplit& split, const HinfOptions& opt) {
  for (long j = 0; j < split.seen.cols(); ++j)
    for (long i = 0; i < split.seen.rows(); ++i) {
      if (split.seen(i, j) == 0) continue;
      throw Error(ErrorCode::kAssumption,
                  "hinf_norm needs a stable system: " +
                      describe_seen_modes(split, i, j, opt.rank_tol, opt.state_names) +
                      " is on or outside the unit circle (|lambda| >= 1 - " +
                      fmt(opt.tol.circle) + ") and is reached by input " + std::to_string(j) +
                      " and seen by output " + std::to_string(i) +
                      ", so the norm is infinite");
    }
}

}  // namespace

void validate(const HinfOptions& opt) {
  auto bad = [](const std::string& what, double v) {
    throw Error(ErrorCode::kInvalidOption, what + ", got " + fmt(v));
  };
  if (!(opt.rtol >= 1e-14 && opt.rtol <= 1e-2)) bad("rtol must be in [1e-14, 1e-2]", opt.rtol);
  if (!(opt.max_iter >= 1 && opt.max_iter <= 1000)) bad("max_iter must be in [1, 1000]", opt.max_iter);
  if (!(opt.rank_tol > 0.0 && opt.rank_tol <= 1e-2)) bad("rank_tol must be in (0, 1e-2]", opt.rank_tol);
  if (!(opt.tol.circle > 0.0 && opt.tol.circle < 1.0)) bad("tol.circle must be in (0, 1)", opt.tol.circle);
}

HinfNorm hinf_norm(const Mat& A0, const Mat& B0, const Mat& C0, const Mat& D,
                   const HinfOptions& opt) {
  validate(opt);
  check_system(A0, B0, C0, D);
  const long n = A0.rows();

  HinfNorm out;
  // Unit-circle and unstable modes are allowed only where the transfer function does not
  // see them: then the norm is that of the stable part (the split by invariant subspaces,
  // not reachability staircases, whose rank decisions fail on badly scaled loops).
  // A0's real Schur form: its eigenvalues decide whether to split, and the response reuses
  // it when nothing is split off (one QR iteration instead of two).
  Mat T0, U0;
  if (n > 0 && !real_schur(A0, T0, U0))
    throw Error(ErrorCode::kNoConvergence, "hinf_norm: the real Schur form of A did not converge");
  const double radius0 = n > 0 ? spectral_radius_of(schur_eigenvalues(T0)) : 0.0;
  Mat A = A0, B = B0, C = C0;
  auto response = [&] {
    if (!(radius0 >= 1.0 - opt.tol.circle)) return FrequencyResponse::from_schur(T0, U0, B, C, D);
    CircleSplit split = split_at_circle(A0, B0, C0, opt.tol.circle, opt.rank_tol);
    check_outer_part(split, opt);
    out.removed_modes = int(split.To.rows());
    A = std::move(split.Ts), B = std::move(split.Bs), C = std::move(split.Cs);
    return FrequencyResponse(A, B, C, D);
  };
  const FrequencyResponse G = response();
  const CVec poles = G.poles();

  double lb = 0.0, w_peak = 0.0;
  // Each search below only needs the frequencies above its best so far (sigma_max_above).
  auto raise_to = [&](double w) {
    const double s = G.sigma_max_above(w, lb);
    if (s > lb) lb = s, w_peak = w;
  };
  std::vector<double> start = start_frequencies(poles);
  for (double w : start) raise_to(w);
  // With the Riccati test, every level is tested where its lower bound has been climbed to the
  // top of its peak (a failed test runs ~40 doublings, as much as the pencil): here the
  // start's best, when a probe beside it is higher (the best often is the top already: 0, pi,
  // a lightly damped pole, the flat response of a minimax loop), between the start
  // frequencies beside it; after each pencil step, every interval above its level.
  const double certificate_residual = kCertificateResidual * opt.rtol;
  const bool riccati_test = opt.riccati_test && certificate_residual >= kSmallestResidual;
  bool at_top = true;
  for (double h : {-kProbe, kProbe}) {
    const double w = std::clamp(w_peak + h, 0.0, kPi), level = (1.0 + 2.0 * opt.rtol) * lb;
    if (riccati_test && at_top && G.sigma_max_above(w, level) > level) at_top = false;
  }
  if (!at_top) {
    std::sort(start.begin(), start.end());
    const auto below = std::lower_bound(start.begin(), start.end(), w_peak);
    const auto above = std::upper_bound(start.begin(), start.end(), w_peak);
    const double lo = below == start.begin() ? 0.0 : *std::prev(below);
    const double hi = above == start.end() ? kPi : *above;
    raise_to(golden_peak(G, lo, hi, kClimbSteps));
  }
  // A level below every nonzero gain the data can produce counts as zero (G = 0 identically
  // when B, C vanish on the observed part and D = 0).
  // The Schur form already holds the poles: no third eigen-decomposition of A.
  const double radius = spectral_radius_of(poles);
  const double zero_level =
      1e-14 * (D.stableNorm() + (B.stableNorm() * C.stableNorm()) / (1.0 - radius + 1e-300));
  // The norm is at least sigma_max(D) = |G(infinity)| (maximum modulus: G is analytic outside
  // the disc), while the level set needs gamma > sigma_max(D) (gamma^2 I - D'D > 0). A first
  // lower bound below sigma_max(D) (a peak the start frequencies missed, e.g. e = yr - r with
  // D = -I) therefore starts the iteration just above sigma_max(D).
  const double d_level =
      D.size() > 0 ? (1.0 + 2.0 * opt.rtol) * singular_values(D)(0) : 0.0;
  const double floor = std::max(zero_level, d_level);
  // The level the iteration tests next, and that a result is proven below.
  auto level_above = [&] { return std::max((1.0 + 2.0 * opt.rtol) * lb, floor); };

  // The result: lb attained at w_peak, and a level proven to bound the norm.
  auto result = [&](double upper, const char* verified_by) {
    out.norm = lb;
    out.upper = upper;
    out.peak_frequency = w_peak;
    out.verified_by = verified_by;
    G.sigma_max(w_peak, &out.input_direction, &out.output_direction);
    return out;
  };
  for (int attempt = 0; attempt < 2; ++attempt) {
    bool converged = false;
    while (out.iterations < opt.max_iter * (attempt + 1)) {
      check_cancelled();
      ++out.iterations;
      const double gamma = level_above();
      if (gamma == 0.0 || A.rows() == 0) { converged = true; break; }
      const LevelSet level = level_set(A, B, C, D, gamma);
      // The Riccati test first (a verified stabilising solution proves no crossing: the
      // level bounds the norm, no sweep needed); the pencil's crossings when it fails.
      if (riccati_test && no_crossing_certified(level, certificate_residual))
        return result(gamma, "riccati");
      ++out.pencil_solves;
      const std::vector<double> w = crossings(level);
      // Midpoints of the crossing intervals raise the bound. With the Riccati test, each
      // interval above the level holds a peak and is climbed to its top, so that the next
      // level is likely within 2 rtol of the norm, which the test can prove (one Riccati
      // solve instead of another pencil and the sweep).
      double best = 0.0, w_best = 0.0;
      for (size_t i = 0; i + 1 < w.size(); ++i) {
        const double mid = 0.5 * (w[i] + w[i + 1]);
        const double s = G.sigma_max_above(mid, riccati_test ? gamma : best);
        if (s > best) best = s, w_best = mid;
        if (!riccati_test || !(s > gamma)) continue;
        const double x = golden_peak(G, w[i], w[i + 1], kClimbSteps);
        const double top = G.sigma_max_above(x, best);
        if (top > best) best = top, w_best = x;
      }
      if (best <= gamma) { converged = true; break; }  // no crossing left (or only false ones)
      lb = best, w_peak = w_best;
    }
    if (!converged)
      throw Error(ErrorCode::kNoConvergence,
                  "hinf_norm: the level-set iteration did not converge in " +
                      std::to_string(opt.max_iter) + " iterations (lower bound " + fmt(lb) +
                      " at w = " + fmt(w_peak) + " rad/sample)");
    // Verification: no frequency of an independent sweep may exceed the result.
    const std::vector<double> sweep = sweep_frequencies(poles, w_peak);
    double smax = 0.0, w_smax = 0.0;
    for (double w : sweep) {
      const double s = G.sigma_max_above(w, smax);
      if (s > smax) smax = s, w_smax = w;
    }
    out.sweep_max = smax;
    out.sweep_points = int(sweep.size());
    if (smax <= level_above()) return result(level_above(), "sweep");
    // The sweep found more: climb to the top of its peak (golden section on the sweep's
    // spacing around it) and iterate once more from there.
    const double a = std::max(0.0, w_smax - kPi / kSweepMin);
    const double b = std::min(kPi, w_smax + kPi / kSweepMin);
    lb = smax, w_peak = w_smax;
    raise_to(golden_peak(G, a, b, kGoldenSteps));
  }
  throw Error(ErrorCode::kNotVerified,
              "hinf_norm: a frequency sweep found sigma_max = " + fmt(out.sweep_max) +
                  " above the level-set result " + fmt(lb) + " twice");
}

}  // namespace mt
