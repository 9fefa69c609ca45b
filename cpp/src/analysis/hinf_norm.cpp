#include "minimax_track/analysis/hinf_norm.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "minimax_track/analysis/circle_split.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/modes.hpp"

namespace mt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A pencil eigenvalue within this of the unit circle is a crossing. A true crossing is
// computed to about eps / (distance to its partner) ~ 1e-12 at the levels used (at least
// 2 rtol below a peak); a false one only costs a midpoint evaluation that does not raise
// the bound, which ends the iteration.
constexpr double kCrossing = 1e-6;

// The verification sweep: a uniform grid offset from the starting frequencies, plus points
// around the angle of each resonant pole (within kResonant of the circle) at multiples of its
// distance to the circle; elsewhere the response is smooth on the grid's scale.
constexpr int kSweepMin = 64;
// Golden-section steps that shrink a sweep interval to ~1e-13 of itself (0.618^60).
constexpr int kGoldenSteps = 60;
constexpr double kResonant = 0.2;

// Frequencies in [0, pi] where sigma_max(G(e^{jw})) = gamma: the unit-circle eigenvalues
// of the level-gamma symplectic pencil (see the header).
std::vector<double> crossings(const Mat& A, const Mat& B0, const Mat& C0, const Mat& D0,
                              double gamma) {
  const long n = A.rows();
  // The level gamma of G is the level 1 of G / gamma = D / gamma + C~ (zI - A)^-1 B~ with
  // B~ = B t / sqrt(gamma), C~ = C / (t sqrt(gamma)), t^2 = |C| / |B|: |B~| = |C~|, so that
  // neither gamma^2 nor B B' overflows or underflows at extreme scales (the fuzz found
  // B = 1e300, C = 1e-101 giving gamma^2 = Inf).
  const double bn = B0.stableNorm(), cn = C0.stableNorm();
  const double t = (bn > 0.0 && cn > 0.0) ? std::sqrt(cn) / std::sqrt(bn) : 1.0;
  const Mat B = B0 * (t / std::sqrt(gamma)), C = C0 / (t * std::sqrt(gamma)), D = D0 / gamma;
  Mat R = -D.transpose() * D;
  R.diagonal().array() += 1.0;
  Cholesky llt(R);  // gamma > sigma_max(D), so R > 0
  if (!llt.ok())
    throw Error(ErrorCode::kBreakdown, "hinf_norm: gamma^2 I - D'D is not positive definite "
                                       "at gamma = " + fmt(gamma));
  const Mat RDC = llt.solve(D.transpose() * C), RB = llt.solve(B.transpose());
  const Mat Ab = A + B * RDC, G = B * RB, H = C.transpose() * C + (C.transpose() * D) * RDC;
  std::vector<double> w;
  auto keep = [&](std::complex<double> lambda) {
    if (std::abs(std::abs(lambda) - 1.0) <= kCrossing) w.push_back(std::abs(std::arg(lambda)));
  };
  // The QZ iteration on the pencil itself. Turning it into the matrix E^-1 F (with Ab'^-1)
  // was 2-3x faster but lost crossings near a sharp peak (the quadrotor's game loop at
  // 2 x gamma: the sweep then found more than the level set), even with rcond(Ab) > 1e-6.
  Mat F = Mat::Zero(2 * n, 2 * n), E = Mat::Zero(2 * n, 2 * n);
  F.topLeftCorner(n, n) = Ab;
  F.topRightCorner(n, n) = G;
  F.bottomRightCorner(n, n).setIdentity();
  E.topLeftCorner(n, n).setIdentity();
  E.bottomLeftCorner(n, n) = H;
  E.bottomRightCorner(n, n) = Ab.transpose();
  CVec alpha;
  Vec beta;
  if (!generalized_eigenvalues(F, E, alpha, beta))  // LAPACK's dggev from min_size rows
    throw Error(ErrorCode::kNoConvergence, "hinf_norm: the QZ iteration of the level-set pencil "
                                           "did not converge (or the pencil overflowed) at "
                                           "gamma = " + fmt(gamma));
  const double scale = std::max(F.norm(), E.norm());
  for (long i = 0; i < 2 * n; ++i) {
    if (std::abs(beta(i)) <= std::numeric_limits<double>::epsilon() * scale) continue;  // infinite
    keep(alpha(i) / beta(i));
  }
  std::sort(w.begin(), w.end());
  return w;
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
  for (double w : start_frequencies(poles)) raise_to(w);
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

  for (int attempt = 0; attempt < 2; ++attempt) {
    bool converged = false;
    while (out.iterations < opt.max_iter * (attempt + 1)) {
      check_cancelled();
      ++out.iterations;
      const double gamma = std::max((1.0 + 2.0 * opt.rtol) * lb, floor);
      if (gamma == 0.0 || A.rows() == 0) { converged = true; break; }
      const std::vector<double> w = crossings(A, B, C, D, gamma);
      double best = 0.0, w_best = 0.0;
      for (size_t i = 0; i + 1 < w.size(); ++i) {
        const double mid = 0.5 * (w[i] + w[i + 1]), s = G.sigma_max_above(mid, best);
        if (s > best) best = s, w_best = mid;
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
    if (smax <= std::max((1.0 + 2.0 * opt.rtol) * lb, floor)) {
      out.norm = lb;
      out.upper = std::max((1.0 + 2.0 * opt.rtol) * lb, floor);
      out.peak_frequency = w_peak;
      G.sigma_max(w_peak, &out.input_direction, &out.output_direction);
      return out;
    }
    // The sweep found more: climb to the top of its peak (golden section on the sweep's
    // spacing around it) and iterate once more from there.
    double a = std::max(0.0, w_smax - kPi / kSweepMin), b = std::min(kPi, w_smax + kPi / kSweepMin);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int k = 0; k < kGoldenSteps; ++k) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (G.sigma_max(x1) > G.sigma_max(x2)) b = x2; else a = x1;
    }
    lb = smax, w_peak = w_smax;
    raise_to(0.5 * (a + b));
  }
  throw Error(ErrorCode::kNotVerified,
              "hinf_norm: a frequency sweep found sigma_max = " + fmt(out.sweep_max) +
                  " above the level-set result " + fmt(lb) + " twice");
}

}  // namespace mt
