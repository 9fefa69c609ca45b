// The gamma search (gamma_search.hpp): its proposals (secant, regula falsi, bisection, kept
// inside the bracket) on made-up trials, and its contract on a real plant: the gamma is
// feasible, a logged infeasible trial lies within gamma_tol below it (decided, not stopped
// early), and it needs no more trials than bisection from the same bracket.
#include <cmath>
#include <cstdio>
#include <string>

#include "check.hpp"
#include "plants.hpp"
#include "minimax_track/design/design.hpp"
#include "minimax_track/design/gamma_search.hpp"

using mt::GammaFailure;
using mt::GammaTrial;

namespace {

// A trial with the Hessian margin f (feasible when f > 0, else failed "hessian").
GammaTrial hessian_trial(double gamma, double f) {
  GammaTrial t;
  t.gamma = gamma;
  t.feasible = f > 0.0;
  t.failed = t.feasible ? GammaFailure::kNone : GammaFailure::kHessian;
  t.margins = {{0.1, 0.1, f, 0.1}};
  return t;
}

// Plain bisection on [lo, hi] to hi - lo <= tol hi: its number of trials.
int bisection_trials(double lo, double hi, double root, double tol) {
  int k = 0;
  while (hi - lo > tol * hi) {
    const double mid = 0.5 * (lo + hi);
    (mid >= root ? hi : lo) = mid;
    ++k;
  }
  return k;
}

}  // namespace

MT_TEST_MAIN {
  const double tol = 1e-6;
  {
    // A linear margin f = gamma - 3: the secant lands on the root exactly.
    const GammaTrial lo = hessian_trial(2.0, -1.0), hi = hessian_trial(5.0, 2.0);
    const mt::GammaProposal p = mt::propose_gamma({lo, hi}, lo, hi, tol, false);
    CHECK(p.interpolated && p.binding == GammaFailure::kHessian);
    CHECK(std::abs(p.gamma - 3.0) <= 1e-15 * 3.0);
    // Forced bisection: the midpoint.
    const mt::GammaProposal b = mt::propose_gamma({lo, hi}, lo, hi, tol, true);
    CHECK(!b.interpolated && b.gamma == 3.5);
  }
  {
    // An estimate at hi is kept 0.45 tol lo inside, so the next trial straddles the root.
    const GammaTrial lo = hessian_trial(2.0, -1.0), hi = hessian_trial(3.0, 0.0 + 1e-300);
    const mt::GammaProposal p = mt::propose_gamma({lo, hi}, lo, hi, tol, false);
    CHECK(p.gamma < 3.0 && std::abs((3.0 - p.gamma) - 0.45 * tol * 2.0) <= 1e-15);
  }
  {
    // A trial that failed an earlier condition (no stabilising P) carries no comparable
    // Hessian margin: it is ignored, and without two measured trials, lo's failure having no
    // margin, the proposal is the midpoint.
    GammaTrial lo = hessian_trial(2.0, -1.0);
    lo.failed = GammaFailure::kMdare;
    lo.margins = {{NAN, NAN, -5.0, NAN}};
    const GammaTrial hi = hessian_trial(5.0, 2.0);
    const mt::GammaProposal p = mt::propose_gamma({lo, hi}, lo, hi, tol, false);
    CHECK(!p.interpolated && p.gamma == 3.5);
    // With a second feasible trial the Hessian margin is extrapolated by the secant.
    const GammaTrial hi2 = hessian_trial(4.0, 1.0);
    const mt::GammaProposal q = mt::propose_gamma({lo, hi, hi2}, lo, hi2, tol, false);
    CHECK(q.interpolated && std::abs(q.gamma - 3.0) <= 1e-15 * 3.0);
  }
  {
    // lo failed phi2_stable: that condition's margin binds (regula falsi on it when the
    // secant leaves the bracket).
    GammaTrial lo = hessian_trial(2.0, 1.0), hi = hessian_trial(4.0, 1.0);
    lo.feasible = false;
    lo.failed = GammaFailure::kPhi2Stable;
    lo.margins[3] = -0.5;
    hi.margins[3] = 0.5;
    const mt::GammaProposal p = mt::propose_gamma({lo, hi}, lo, hi, tol, false);
    CHECK(p.binding == GammaFailure::kPhi2Stable && std::abs(p.gamma - 3.0) <= 1e-15 * 3.0);
  }

  {
    // lo without a margin (no stabilising solution): the Hessian's secant from the feasible
    // side (root 4 - 1 / 0.6). Once such an extrapolation has landed where nothing is
    // measured, the search goes 0.9 of the way from hi: 4 - 0.9 / 0.6.
    GammaTrial lo = hessian_trial(2.0, -1.0);
    lo.failed = GammaFailure::kMdare;
    lo.margins = {{NAN, NAN, NAN, NAN}};
    const GammaTrial h5 = hessian_trial(5.0, 1.6), h4 = hessian_trial(4.0, 1.0);
    const mt::GammaProposal bold = mt::propose_gamma({lo, h5, h4}, lo, h4, tol, false);
    CHECK(bold.extrapolated && std::abs(bold.gamma - (4.0 - 1.0 / 0.6)) <= 1e-14);
    const mt::GammaProposal safe = mt::propose_gamma({lo, h5, h4}, lo, h4, tol, false, true);
    CHECK(safe.extrapolated && std::abs(safe.gamma - (4.0 - 0.9 / 0.6)) <= 1e-14);
  }
  {
    // A radius margin is interpolated by the secant through the two trials nearest the root
    // (its largest eigenvalue changes branch far from it), the Hessian's by a quadratic
    // through three. MDARE margins m enter as m |m|: lo -0.1, then 0.2 at 3, sqrt(0.1) at 6.
    GammaTrial lo = hessian_trial(2.0, 1.0), t3 = hessian_trial(3.0, 1.0), t6 = hessian_trial(6.0, 1.0);
    lo.feasible = false;
    lo.failed = GammaFailure::kMdare;
    lo.margins[0] = -0.1;
    t3.margins[0] = 0.2;
    t6.margins[0] = std::sqrt(0.1);
    const mt::GammaProposal p = mt::propose_gamma({lo, t3, t6}, lo, t3, tol, false);
    CHECK(p.binding == GammaFailure::kMdare && std::abs(p.gamma - 2.2) <= 1e-14);
    // The same numbers as Hessian margins -0.01, 0.04, 0.1: the quadratic's root, 23 / 11.
    const GammaTrial hl = hessian_trial(2.0, -0.01), h3 = hessian_trial(3.0, 0.04),
                     h6 = hessian_trial(6.0, 0.1);
    const mt::GammaProposal q = mt::propose_gamma({hl, h3, h6}, hl, h3, tol, false);
    CHECK(q.binding == GammaFailure::kHessian && std::abs(q.gamma - 23.0 / 11.0) <= 1e-12);
  }

  // The contract on a real plant.
  const mt::Plant pl = mt_test::double_integrator();
  const mt::Weights w = mt_test::double_integrator_weights();
  mt::DesignOptions opt;
  const mt::Design D = mt::design(pl, w, opt);
  const mt::GammaSearchResult gs = mt::search_gamma(D.phi, pl.B, D.Bd, D.Q, w.Ru, w.Rd, opt);
  const GammaTrial at = mt::evaluate_gamma(D.phi, pl.B, D.Bd, D.Q, w.Ru, w.Rd, gs.gamma, opt);
  CHECK(at.feasible);
  double below = 0.0, first_hi = 0.0, bracket_lo = 0.0;
  int bracketing = 0;
  for (const GammaTrial& t : gs.log) {
    CHECK(t.feasible || t.failed != GammaFailure::kNone);
    // Only a decided trial bounds the result (one stopped early is re-checked when it would).
    if (!t.feasible && !t.stopped_early && t.gamma < gs.gamma) below = std::max(below, t.gamma);
    CHECK(!t.stopped_early || (t.failed == GammaFailure::kMdare && !t.feasible));
    if (first_hi == 0.0) {
      ++bracketing;
      if (t.feasible) first_hi = t.gamma;
      else bracket_lo = t.gamma;
    }
  }
  CHECK(gs.gamma - below <= opt.gamma_tol * gs.gamma);
  // Bisection from the same bracket (the first feasible trial above the last infeasible one).
  if (bracket_lo > 0.0) {
    const int bis = bracketing + bisection_trials(bracket_lo, first_hi, gs.gamma, opt.gamma_tol);
    std::printf("gamma search: %zu trials (bisection from the same bracket: %d)\n",
                gs.log.size(), bis);
    CHECK(long(gs.log.size()) < bis);
  }
  // The early stop changes the work, never the result: switched off (-1), automatic (0), and
  // from the first doubling on (1, which misjudges converging trials too: the climb to
  // gamma_max is run again without the stop, the stopped trial that bounds the result is
  // re-checked and found feasible, and the search goes on below it), the contract holds and
  // the gammas agree to gamma_tol.
  {
    // Sampled 100 times faster, the double integrator's loops are slow (radius ~ 1 - 1e-3):
    // the converging trials' A_k falls late, as the automatic threshold expects.
    mt::Plant slow = pl;
    const double dt = 1e-3;
    slow.A << 1, dt, 0, 1;
    slow.B << 0.5 * dt * dt, dt;
    slow.G = slow.B;
    mt::DesignOptions given = opt;  // steps 1-4 only (phi, Bd, Q) are needed here
    given.gamma = 1e3;
    const mt::Design S = mt::design(slow, w, given);
    // restarted: the climb reached gamma_max with stopped trials only and was run again
    // without the stop (the eager setting misjudges every trial of this slow plant).
    bool restarted = false;
    auto contract = [&](int stall, int* rechecked) {
      restarted = false;
      mt::DesignOptions o = opt;
      o.gamma_stall_doublings = stall;
      const mt::GammaSearchResult r = mt::search_gamma(S.phi, slow.B, S.Bd, S.Q, w.Ru, w.Rd, o);
      CHECK(mt::evaluate_gamma(S.phi, slow.B, S.Bd, S.Q, w.Ru, w.Rd, r.gamma, opt).feasible);
      double lo = 0.0;
      *rechecked = 0;
      for (const GammaTrial& t : r.log) {
        if (!t.feasible && !t.stopped_early && t.gamma < r.gamma) lo = std::max(lo, t.gamma);
        if (!t.stopped_early) continue;
        for (const GammaTrial& u : r.log)
          if (&u != &t && u.gamma == t.gamma && u.feasible) ++*rechecked;
      }
      CHECK(r.gamma - lo <= o.gamma_tol * r.gamma);
      for (const GammaTrial& t : r.log)
        if (t.gamma >= o.gamma_max && t.stopped_early) restarted = true;
      return r.gamma;
    };
    int never_re = 0, auto_re = 0, eager_re = 0;
    const double never = contract(-1, &never_re);
    CHECK(!restarted);
    const double automatic = contract(0, &auto_re);
    CHECK(!restarted);
    const double eager = contract(1, &eager_re);
    CHECK(restarted);
    std::printf("early stop: gamma %.12g (never) %.12g (automatic) %.12g (from doubling 1, %d "
                "misjudged trials re-checked)\n", never, automatic, eager, eager_re);
    CHECK(never_re == 0 && std::abs(automatic - never) <= opt.gamma_tol * never);
    CHECK(eager_re >= 1 && std::abs(eager - never) <= opt.gamma_tol * never);
    // From doubling 11: the trials far from the root settle by then, those near it later. The
    // climb is not repeated; the bounding trial is re-checked, found feasible, and the search
    // goes on below the largest decided infeasible trial.
    int late_re = 0;
    const double late = contract(11, &late_re);
    CHECK(!restarted && late_re >= 1 && std::abs(late - never) <= opt.gamma_tol * never);
    mt::DesignOptions bad = opt;
    bad.gamma_stall_doublings = -2;
    bool named = false;
    try {
      mt::validate(bad);
    } catch (const mt::Error& e) {
      named = std::string(e.what()).find("gamma_stall_doublings must be -1") == 0;
    }
    CHECK(named);
  }
  return mt_test::report();
}
