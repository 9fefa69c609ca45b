// Step 5 of the paper: the centred minimax tracker. For the centred dynamics
// dx+ = phi dx + B du + Bd [dd; ddhat] with Q = Cr' Q2 Cr, the game's Riccati equation
// (the MDARE, (11); ERRATA "the method in one page", step 5)
//   P = Q + phi' P (I + M P)^-1 phi,   M = B Ru^-1 B' - gamma^-2 Bd Rd^-1 Bd',
// is feasible at gamma when four conditions hold (Section V, ERRATA N3): (1) a stabilising
// solution exists, (2) P >= 0, (3) the disturbance player's Hessian gamma^2 Rd - Bd' P Bd
// is > 0, (4) phi2 = phi - B Kx2 is stable. The smallest feasible gamma is found by a
// safeguarded interpolation search (inverse quadratic, else secant) on the binding condition's margin (gamma_search.hpp); then M2 = (I + P M)^-1, T = phi' M2, S1, S2 from Z [S1; S2] = [Q Hr; 0] of
// (15), and the gains of (16): Kx2 = Ru^-1 B' P (I + M P)^-1 phi, KS1 = Ru^-1 B' M2 S1,
// KS2 = Ru^-1 B' M2 S2.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "minimax_track/design/options.hpp"
#include "minimax_track/models/plant.hpp"

namespace mt {

struct Design;

/// Which feasibility condition a gamma failed (kNone: feasible).
enum class GammaFailure { kNone, kMdare, kPsd, kHessian, kPhi2Stable };

/// "", "mdare", "P_psd", "hessian", "phi2_stable".
const char* to_string(GammaFailure failure);

/// One gamma tried by the search.
struct GammaTrial {
  double gamma = 0.0;
  bool feasible = false;
  GammaFailure failed = GammaFailure::kNone;
  double value = 0.0;  ///< the measured value of the failed (or, if feasible, the tightest) condition
  std::string detail;
  /// The MDARE's doubling was stopped early (DareOptions::stall_doublings) rather than
  /// decided: the gamma search re-checks such a trial when it bounds the result.
  bool stopped_early = false;
  int doublings = 0;  ///< the MDARE's doublings, when it converged
  /// Margin of each condition (index: GammaFailure - 1; > 0 where it holds), NaN where it was
  /// not reached or not measurable. What the search interpolates (gamma_search.hpp):
  /// (1) 1 - rho((I + M P)^-1 phi), (2) lambda_min/|lambda|_max(P) + tol.solution_psd,
  /// (3) gamma^2 / lambda_max(Rd^-1/2 Bd' P Bd Rd^-1/2) - 1, (4) 1 - rho(phi - B Kx2) (rho or the
  /// upper bound of check_stable's certificate).
  std::array<double, 4> margins{{NAN, NAN, NAN, NAN}};
  /// The margin of `condition` (kNone: NaN).
  double margin(GammaFailure condition) const {
    return condition == GammaFailure::kNone ? NAN : margins[int(condition) - 1];
  }
};

/// M = B Ru^-1 B' - gamma^-2 Bd Rd^-1 Bd' (= Bbar Rbar^-1 Bbar', built blockwise).
/// gamma = inf gives the LQ tracker's B Ru^-1 B'.
Mat minimax_M(const Mat& B, const Mat& Bd, const Mat& Ru, const Mat& Rd, double gamma);

/// Evaluates the four feasibility conditions at one gamma for the centred dynamics
/// (phi, B, Bd) with Q, Ru, Rd. On success fills P and Kx2 (and M) when given.
GammaTrial evaluate_gamma(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                          const Mat& Ru, const Mat& Rd, double gamma, const DesignOptions& opt,
                          Mat* P = nullptr, Mat* Kx2 = nullptr, Mat* M = nullptr);

/// Condition (3): lambda_min(gamma^2 Rd - Bd' P Bd) / (gamma^2 ||Rd||_F), the disturbance
/// player's Hessian normalised by its gamma^2 Rd part (> tol.definite: positive definite).
double hessian_min_eig(const Mat& P, const Mat& Bd, const Mat& Rd, double gamma);

/// lambda_max(Rd^-1/2 Bd' P Bd Rd^-1/2): the Hessian of condition (3) is positive definite
/// iff gamma^2 exceeds it. With P = P(gamma_lq) it bounds the smallest gamma from below.
double hessian_gamma_sq(const Mat& P, const Mat& Bd, const Mat& Rd);

/// Step 5: fills D.Bd, Q, Hr, gamma (searched or opt.gamma, times opt.gamma_margin), P, M,
/// Kx2, M2, T, S1, S2, KS1, KS2 and their checks. Preconditions: steps 1-4 done.
void step5_minimax_tracker(const Plant& pl, const Weights& w, const DesignOptions& opt,
                           Design& D);

}  // namespace mt
