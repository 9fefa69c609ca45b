#include "minimax_track/design/verify.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "minimax_track/design/certificate.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

namespace {

// Relative residual ||X - Y|| / max(||Y||, 1).
double rel(const Mat& X, const Mat& Y) { return (X - Y).norm() / std::max(Y.norm(), 1.0); }

}  // namespace

void verify_design(const Plant& pl, const Weights& w, const DesignOptions& opt, Design& D) {
  const Tolerances& tol = opt.tol;
  const long n = pl.n(), r = pl.r();
  const Mat In = Mat::Identity(n, n);
  double mres = dare_residual(D.phi, D.M, D.Q, D.P);
  D.add(CheckName::kMdareResidual, mres, opt.dare.residual_tol, mres <= opt.dare.residual_tol,
        "relative residual of the MDARE P = Q + phi' P (I + M P)^-1 phi");
  const Mat IPM = In + D.P * D.M;
  // (The LU of the row-major transpose, as before factorizations.hpp: its own kernels round
  // differently from Lu's column-major ones.)
  double rho_game = spectral_radius(IPM.transpose().partialPivLu().solve(D.phi));
  D.add(CheckName::kGameRadius, rho_game, 1.0, rho_game < 1.0,
        "spectral radius of the game loop (I + M P)^-1 phi");
  // (exact here: the search's trials certified phi2 stable, their radius a bound)
  double rho2 = spectral_radius(D.phi - pl.B * D.Kx2);
  D.add(CheckName::kPhi2Radius, rho2, 1.0, rho2 < 1.0, "spectral radius of phi2 = phi - B Kx2");
  // The minimax guarantee itself (certificate.hpp): l2 gain of phi2 from Rd^(1/2) dd to z.
  double l2 = INFINITY;
  std::string why;
  if (rho2 < 1.0) {
    try {
      l2 = game_l2_gain(game_channel(D.phi, pl.B, D.Bd, D.Kx2, pl.Cr, w));
    } catch (const Error& e) {
      if (e.code() == ErrorCode::kCancelled) throw;
      why = std::string(" (not computed: ") + e.what() + ")";
    }
  }
  D.add(CheckName::kL2Gain, l2, D.gamma * (1.0 + tol.l2_gain), l2 <= D.gamma * (1.0 + tol.l2_gain),
        "l2 gain of phi2 from Rd^(1/2) dd to [Q2^(1/2) Cr dx; Ru^(1/2) du], at most gamma" + why);
  // The same two limits as the gamma search's conditions (2) and (3).
  double hmin = hessian_min_eig(D.P, D.Bd, w.Rd, D.gamma);
  D.add(CheckName::kHessianMinEig, hmin, tol.definite, hmin > tol.definite,
        "lambda_min(gamma^2 Rd - Bd' P Bd) / (gamma^2 ||Rd||) (disturbance player's Hessian)");
  double pmin = min_eig_relative(D.P);
  D.add(CheckName::kPMinEig, pmin, -tol.solution_psd, pmin >= -tol.solution_psd,
        "lambda_min/|lambda|_max of P");
  // E9: (I - T)(S1 - S2) = Q Hr and -(I - T)^2 S2 = T Q Hr, as backward residuals (relative
  // to the terms' norms, as the Z residual): near the smallest gamma I - T is nearly
  // singular and S2 ~ (I - T)^-2 large, so that residuals relative to the right-hand sides
  // measured cond(I - T) eps instead (a correct design failed at 1e-8), which the
  // cond_I_minus_T check and the feedforward_amplification warning already report.
  const Mat ImT = In - D.T, QH = D.Q * D.Hr, D12 = D.S1 - D.S2, TQH = D.T * QH;
  const double nImT = ImT.norm();
  double e9a = (ImT * D12 - QH).norm() / std::max(nImT * D12.norm() + QH.norm(), 1e-300);
  double e9b = (ImT * (ImT * D.S2) + TQH).norm() /
               std::max(nImT * nImT * D.S2.norm() + D.T.norm() * QH.norm(), 1e-300);
  double e9 = std::max(e9a, e9b);
  D.add(CheckName::kE9Residual, e9, tol.identity, e9 <= tol.identity,
        "backward residual of ERRATA E9's identities (I - T)(S1 - S2) = Q Hr and "
        "-(I - T)^2 S2 = T Q Hr, relative to the terms' norms");
  // Zero steady-state error with exact estimates: Cr (I - A + B Kx)^-1 B Kr = I and
  // Cr (I - A + B Kx)^-1 (B Kd + G) = 0.
  Mat Acl = In - pl.A + pl.B * D.Kx;
  Lu acl(Acl);
  double ssr = rel(pl.Cr * acl.solve(pl.B * D.Kr), Mat::Identity(r, r));
  Mat Gss = pl.Cr * acl.solve(pl.B * D.Kd + pl.G);
  double ssd = Gss.norm() / std::max((pl.Cr * acl.solve(pl.G)).norm(), 1e-300);
  D.add(CheckName::kSteadyStateReferenceGain, ssr, tol.steady_state, ssr <= tol.steady_state,
        "||Cr (I - A + B Kx)^-1 B Kr - I|| (zero steady-state error for constant references)");
  D.add(CheckName::kSteadyStateDisturbanceGain, ssd, tol.steady_state, ssd <= tol.steady_state,
        "||Cr (I - A + B Kx)^-1 (B Kd + G)|| / ||Cr (I - A + B Kx)^-1 G|| (constant disturbances)");
}

void raise_failed_checks(const Design& D) {
  for (const auto& c : D.report) {
    if (c.ok || c.severity != Severity::kError) continue;
    const Check& amp = D.check(CheckName::kFeedforwardAmplification);
    const std::string hint =
        amp.ok ? "" : "; KS2 is " + fmt(amp.value) + " times its gamma = inf value: gamma is at the "
                      "edge of feasibility, a larger gamma (gamma_margin) may help";
    throw Error(ErrorCode::kNotVerified, std::string("design failed verification: ") +
                                             to_string(c.name) + " = " + fmt(c.value) + " (limit " +
                                             fmt(c.limit) + "): " + c.description + hint);
  }
}

}  // namespace mt
