#include "minimax_track/design/gamma_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

namespace {

// A proposal stays this fraction of gamma_tol lo inside the bracket: when the estimate has
// converged to the root, the trial lands on its other side and the bracket is then shorter
// than gamma_tol hi (0.45 < 1/2 leaves room for hi > lo).
constexpr double kInside = 0.45;

// After an extrapolation from the feasible side has landed where nothing is measured (no
// stabilising solution, or P not >= 0), later ones go this fraction of the way from hi to
// their estimate: such a trial costs up to the doubling cap and moves only the bracket's
// lower end, while one just above the root improves the next estimate. Measured on 15 hard
// cases (the quadrotor at 6 weights, double integrators at 3 rates and 3 weights): 0.5,
// 0.75, 0.9, 0.95 -> 279, 209, 195, 211 trials (undamped: 225; 160 random designs: 1213
// at 0.9).
constexpr double kCautiousStep = 0.9;

// Trials stop their MDARE's doubling early from this many doublings on (DareOptions::
// stall_doublings): the converging trials measured settled by the ninth.
constexpr int kStallDoublings = 12;
// ... and from this many more than the slowest converged solve of the search so far.
constexpr int kStallSlack = 4;

// Where `t` measured `c` on the branch that matters: feasible, or failed exactly c (a trial
// that failed an earlier condition has no stabilising P, so nothing later is comparable).
bool measures(const GammaTrial& t, GammaFailure c) {
  return (t.feasible || t.failed == c) && std::isfinite(t.margin(c));
}

// The margin the search interpolates: as measured, except the MDARE's 1 - rho, which goes to
// zero like sqrt(gamma - gamma_min) when a closed-loop pair meets the unit circle (the
// symplectic pencil's eigenvalues collide there); its signed square is nearly linear.
double search_margin(const GammaTrial& t, GammaFailure c) {
  const double m = t.margin(c);
  return c == GammaFailure::kMdare ? m * std::abs(m) : m;
}

// Root of the interpolation through the trials (of `log`) nearest to it by |margin of c|:
// for the Hessian, inverse quadratic through three (gamma as a quadratic in the margin, at
// margin 0), else the secant through two; NaN without two such trials. Far from the root
// the Hessian's margin curves (it grows like gamma^2), which the secant follows only slowly
// (160 random designs, n = 4-30: 1346 -> 1308 trials; the quadrotor: 11). The two radii
// are maxima over eigenvalues: the largest modulus passes from one eigenvalue to another as
// gamma moves (the double integrator: a mode near 0.93 dominates until the pair that meets
// the circle overtakes it, near 1.06 gamma_min), so only the two trials nearest the root
// are likely on one branch, and a quadratic through a third extrapolated far into the
// gammas without a stabilising solution.
double interpolated_root(const std::vector<GammaTrial>& log, GammaFailure c) {
  const GammaTrial* t[3] = {nullptr, nullptr, nullptr};  // by |margin|, smallest first
  for (const GammaTrial& trial : log) {
    if (!measures(trial, c)) continue;
    const double f = std::abs(search_margin(trial, c));
    int k = 3;
    while (k > 0 && (!t[k - 1] || f < std::abs(search_margin(*t[k - 1], c)))) --k;
    if (k == 3) continue;
    for (int j = 2; j > k; --j) t[j] = t[j - 1];
    t[k] = &trial;
  }
  if (!t[0] || !t[1]) return NAN;
  const double g0 = t[0]->gamma, g1 = t[1]->gamma;
  const double f0 = search_margin(*t[0], c), f1 = search_margin(*t[1], c);
  if (t[2] && c == GammaFailure::kHessian) {
    const double g2 = t[2]->gamma, f2 = search_margin(*t[2], c);
    if (f0 != f1 && f0 != f2 && f1 != f2) {
      const double x = g0 * f1 * f2 / ((f0 - f1) * (f0 - f2)) +
                       g1 * f0 * f2 / ((f1 - f0) * (f1 - f2)) +
                       g2 * f0 * f1 / ((f2 - f0) * (f2 - f1));
      if (std::isfinite(x)) return x;
    }
  }
  return f0 != f1 ? g0 - f0 * (g0 - g1) / (f0 - f1) : NAN;
}

}  // namespace

GammaProposal propose_gamma(const std::vector<GammaTrial>& log, const GammaTrial& lo,
                            const GammaTrial& hi, double gamma_tol, bool bisect, bool cautious) {
  GammaProposal p;
  const double a = lo.gamma, b = hi.gamma;
  // An estimate at an end (the root just inside it) is kept, and moved inside below.
  auto in_bracket = [&](double x) { return x >= a && x <= b; };
  double x = NAN;
  if (!bisect && measures(lo, lo.failed)) {
    // lo's failed condition binds: 1. interpolation, 2. regula falsi
    p.binding = lo.failed;
    x = interpolated_root(log, p.binding);
    if (!in_bracket(x) && measures(hi, p.binding)) {
      const double fa = search_margin(lo, p.binding), fb = search_margin(hi, p.binding);
      if (fa < 0.0 && fb > 0.0) x = b - fb * (b - a) / (fb - fa);
    }
  } else if (!bisect) {
    // lo's failure has no margin: the condition whose extrapolation from the feasible side
    // fails first going down binds (P >= 0 is left out: it fails by a change of branch, its
    // margin says nothing about where).
    for (GammaFailure c : {GammaFailure::kHessian, GammaFailure::kMdare, GammaFailure::kPhi2Stable}) {
      const double r = interpolated_root(log, c);
      if (in_bracket(r) && !(r <= x)) {
        x = r;
        p.binding = c;
      }
    }
    p.extrapolated = in_bracket(x);
    if (p.extrapolated && cautious) x = b - kCautiousStep * (b - x);
  }
  p.interpolated = in_bracket(x);
  if (!p.interpolated) x = 0.5 * (a + b);
  const double inside = kInside * gamma_tol * a;
  p.gamma = std::min(std::max(x, a + inside), b - inside);
  return p;
}

namespace {

// Shrinks [lo, hi] (indices into log: lo infeasible, hi feasible) to gamma_tol by the
// proposals of propose_gamma; trial(g) runs and logs one trial, true when feasible. The
// safeguard: an interpolating step is trusted while either the bracket halves every two steps
// or the binding margin halves every step (superlinear convergence from one side, which the
// next proposal's inside-the-bracket rule then closes); after an extrapolation that landed
// where nothing is measured, later ones are damped (kCautiousStep).
template <class Trial>
void shrink_bracket(const std::vector<GammaTrial>& log, long& lo, long& hi, double gamma_tol,
                    Trial&& trial) {
  std::vector<double> widths{log[hi].gamma - log[lo].gamma};
  double best = INFINITY;
  bool bisect = false, cautious = false;
  for (int k = 0; k < 200; ++k) {
    const GammaTrial &a = log[lo], &b = log[hi];
    if (!(b.gamma - a.gamma > gamma_tol * b.gamma)) break;
    const GammaProposal p = propose_gamma(log, a, b, gamma_tol, bisect, cautious);
    const bool feasible = trial(p.gamma);  // may grow log: a and b are not used after it
    (feasible ? hi : lo) = long(log.size()) - 1;
    const GammaTrial& t = log.back();
    const double f = measures(t, p.binding) ? std::abs(search_margin(t, p.binding)) : INFINITY;
    cautious = cautious || (p.extrapolated && !feasible && !measures(t, p.binding));
    widths.push_back(log[hi].gamma - log[lo].gamma);
    const size_t w = widths.size();
    const bool halved = w >= 3 && widths[w - 1] <= 0.5 * widths[w - 3];
    bisect = p.interpolated && w >= 3 && !halved && !(f <= 0.5 * best);
    best = std::min(best, f);
  }
}

}  // namespace

LqTracker solve_lq_tracker(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                           const Mat& Ru, const Mat& Rd, const DareOptions& opt) {
  LqTracker lq;
  try {
    Vec scales;  // rescaled on a breakdown (a plant in states far apart): X mapped back
    lq.dare = solve_dare_sda_rescaled(phi, minimax_M(B, Bd, Ru, Rd, INFINITY), Q, opt, scales);
    if (scales.size()) {
      const auto Di = scales.cwiseInverse().asDiagonal();
      lq.dare.X = Di * lq.dare.X * Di;
    }
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kCancelled) throw;
    lq.error = std::current_exception();
  }
  return lq;
}

GammaSearchResult search_gamma(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                               const Mat& Ru, const Mat& Rd, const DesignOptions& opt,
                               const LqTracker* given_lq) {
  GammaSearchResult res;
  // Trials may stop their MDARE's doubling early when it does not settle (a trial without a
  // stabilising solution otherwise runs to the cap: twice a feasible one). That is a
  // heuristic, so the trial that bounds the result from below is re-checked without it.
  // The threshold adapts to the problem: kStallDoublings, or more than any converged solve
  // of this search has needed (a slow plant's trials converge slowly, and A_k falls late).
  // (DesignOptions::gamma_stall_doublings can fix it or switch it off.)
  DesignOptions early = opt, full = opt;
  full.dare.stall_doublings = 0;
  early.dare.stall_doublings = std::max(0, opt.gamma_stall_doublings);
  bool stop_early = opt.gamma_stall_doublings >= 0;
  auto converged_in = [&](int doublings) {
    if (opt.gamma_stall_doublings != 0) return;
    early.dare.stall_doublings =
        std::max(early.dare.stall_doublings, std::max(kStallDoublings, doublings + kStallSlack));
  };
  converged_in(0);
  // The trials are kept in res.log; lo and hi index it (-1: none yet).
  long lo = -1, hi = -1;
  auto trial = [&](double g) {
    check_cancelled();
    Mat P, K, M;
    GammaTrial t = evaluate_gamma(phi, B, Bd, Q, Ru, Rd, g, stop_early ? early : full, &P, &K, &M);
    if (t.doublings > 0) converged_in(t.doublings);
    res.log.push_back(t);
    if (t.feasible && (res.gamma == 0.0 || g < res.gamma)) {
      res.gamma = g;
      res.P = P;
      res.Kx2 = K;
      res.M = M;
    }
    return t.feasible;
  };
  auto last = [&] { return long(res.log.size()) - 1; };
  // Start from the Hessian's bound at gamma = inf: P grows as gamma falls, so
  // gamma^2 Rd > Bd' P_lqr Bd is necessary. That gives a good first bracket.
  double g0 = 1.0, lower = 0.0;  // lower: the bound, when the LQ solve gave one
  const LqTracker lq = given_lq ? LqTracker() : solve_lq_tracker(phi, B, Bd, Q, Ru, Rd, opt.dare);
  const LqTracker& lqt = given_lq ? *given_lq : lq;
  if (!lqt.error) {  // else start from gamma = 1
    converged_in(lqt.dare.iterations);
    double lam = hessian_gamma_sq(lqt.dare.X, Bd, Rd);
    if (lam > 0.0 && std::isfinite(lam)) g0 = lower = std::sqrt(lam);
  }
  g0 = std::min(std::max(g0, opt.gamma_min), opt.gamma_max);
  double g = g0 * 1.01;
  while (!trial(g)) {
    lo = last();
    if (g >= opt.gamma_max && stop_early) {
      // Up to gamma_max without a feasible trial: before calling it infeasible, climb again
      // with every solve decided (an early stop may have misjudged a slow convergence).
      bool any = false;
      for (const GammaTrial& t : res.log) any = any || t.stopped_early;
      stop_early = false;
      if (any) {
        g = g0 * 1.01;
        lo = -1;
        continue;
      }
    }
    if (g >= opt.gamma_max) {
      const GammaTrial& t = res.log.back();
      throw Error(ErrorCode::kInfeasible,
                  "no feasible gamma up to gamma_max = " + fmt(opt.gamma_max) +
                      ": the last trial failed '" + to_string(t.failed) + "' (" + t.detail + ")");
    }
    g = std::min(g * 4.0, opt.gamma_max);
  }
  hi = last();
  // Down by factors of 4 from the lowest feasible trial hi until one fails (lo), or gamma_min
  // is feasible (false); but no lower than the LQ bound (every gamma below it is infeasible):
  // a step that would pass it tries the bound itself, once. There the Hessian usually fails
  // by a margin that the interpolation then uses (bench_design's random plants' smallest
  // gammas lie 0.0004-1.3 % above it; 160 designs: 1310 -> 1184 trials).
  auto bracket_below = [&] {
    double g = res.log[hi].gamma;
    bool bound_tried = false;
    while (g > opt.gamma_min) {
      g = std::max(g / 4.0, opt.gamma_min);
      if (!bound_tried && lower > g && lower < res.log[hi].gamma * (1.0 - opt.gamma_tol)) {
        g = lower;
        bound_tried = true;
      }
      if (!trial(g)) {
        lo = last();
        return true;
      }
      hi = last();
    }
    return false;
  };
  if (lo < 0 && !bracket_below()) return res;  // feasible down to gamma_min
  for (;;) {
    shrink_bracket(res.log, lo, hi, opt.gamma_tol, trial);
    if (!res.log[lo].stopped_early) return res;
    // lo decides the result: decide it for sure. Still infeasible: the bracket stands (the
    // re-check is logged at the same gamma). Feasible: the early stop misjudged a slow
    // convergence, so it is switched off, no stopped trial is trusted any more, and the
    // search goes on below from the largest decided infeasible trial.
    stop_early = false;
    if (!trial(res.log[lo].gamma)) return res;
    hi = last();
    lo = -1;
    for (long i = 0; i < hi; ++i)
      if (!res.log[i].feasible && !res.log[i].stopped_early && res.log[i].gamma < res.log[hi].gamma &&
          (lo < 0 || res.log[i].gamma > res.log[lo].gamma))
        lo = i;
    if (lo < 0 && !bracket_below()) return res;
  }
}

}  // namespace mt
