// The smallest feasible gamma of step 5 (Section V; ERRATA N3, N4). Feasibility is taken to
// be monotone in gamma (as the paper's bisection does). The search brackets it by factors of
// 4 from the LQ tracker's Hessian bound (P grows as gamma falls, so no gamma below it is
// feasible, and none is tried: going down, the bound itself is tried first), then shrinks
// the bracket [lo, hi] (lo infeasible, hi feasible) until hi - lo <= gamma_tol hi,
// proposing each trial by:
//   1. when lo's failed condition has a margin there (GammaTrial::margins), that condition
//      binds: the root of the interpolation through the trials where its margin is smallest
//      in modulus (trials count only where it was evaluated on the stabilising branch:
//      feasible, or failed exactly that condition): inverse quadratic through three for the
//      Hessian's margin, the secant through two for the radii's (a largest eigenvalue
//      changes branch), else regula falsi between lo and hi;
//   2. else (no stabilising solution at lo, say) the same interpolation of the feasible
//      side's margins of the Hessian (ERRATA N3), of the MDARE's stability (its 1 - rho
//      squared: a closed-loop pair meets the circle like a square root) and of phi2's,
//      whichever root in the bracket is largest (fails first going down); once such an
//      extrapolation has landed where nothing is measured, later ones go 0.9 of the way;
//   3. else, or when the margin does not behave (the bracket did not halve in two steps and
//      the margin did not halve in the last one), bisection.
// A proposal is kept 0.45 gamma_tol lo inside the bracket, so that a converged estimate
// closes it with one trial on the other side of the root. Every trial is logged.
#pragma once

#include <exception>
#include <vector>

#include "minimax_track/design/minimax_tracker.hpp"
#include "minimax_track/riccati/dare.hpp"

namespace mt {

struct GammaSearchResult {
  double gamma = 0.0;  ///< smallest feasible gamma found
  Mat P, Kx2, M;       ///< the solution at that gamma
  std::vector<GammaTrial> log;
};

/// The LQ tracker's Riccati solution (gamma = inf: M = B Ru^-1 B'), which the search starts
/// from and step 5's ramp-feedforward check measures against: solved once per design.
/// `error` holds the solve's failure (then `dare` is empty); the cancellation is rethrown.
struct LqTracker {
  DareResult dare;
  std::exception_ptr error;
};
LqTracker solve_lq_tracker(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                           const Mat& Ru, const Mat& Rd, const DareOptions& opt);

/// Smallest feasible gamma to a relative opt.gamma_tol: on return gamma is feasible (all four
/// conditions) and a logged trial at or above gamma (1 - gamma_tol) is infeasible, unless
/// gamma = opt.gamma_min is feasible. Preconditions: phi stable, weights valid (checked by
/// design()). Throws kInfeasible when no gamma up to opt.gamma_max is feasible (the message
/// gives the last failed condition). `lq`: solve_lq_tracker's result for these data, when the
/// caller has it (solved here otherwise).
GammaSearchResult search_gamma(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                               const Mat& Ru, const Mat& Rd, const DesignOptions& opt,
                               const LqTracker* lq = nullptr);

struct GammaProposal {
  double gamma = 0.0;
  bool interpolated = false;                    ///< by steps 1 or 2 (false: the midpoint)
  bool extrapolated = false;                    ///< by step 2 (from the feasible side only)
  GammaFailure binding = GammaFailure::kHessian;  ///< whose margin was used
};

/// The next gamma to try in the bracket (lo infeasible, hi feasible, hi - lo > gamma_tol hi)
/// given the trials so far (see above); `bisect` forces the midpoint; `cautious` damps a
/// step-2 estimate to 0.9 of the way from hi. Exposed for the tests.
GammaProposal propose_gamma(const std::vector<GammaTrial>& log, const GammaTrial& lo,
                            const GammaTrial& hi, double gamma_tol, bool bisect,
                            bool cautious = false);

}  // namespace mt
