#include "minimax_track/design/minimax_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "minimax_track/design/gamma_search.hpp"
#include "minimax_track/design/result.hpp"
#include "minimax_track/design/step_error.hpp"
#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/stability.hpp"

namespace mt {

const char* to_string(GammaFailure failure) {
  switch (failure) {
    case GammaFailure::kNone: return "";
    case GammaFailure::kMdare: return "mdare";
    case GammaFailure::kPsd: return "P_psd";
    case GammaFailure::kHessian: return "hessian";
    case GammaFailure::kPhi2Stable: return "phi2_stable";
  }
  return "unknown";
}

Mat minimax_M(const Mat& B, const Mat& Bd, const Mat& Ru, const Mat& Rd, double gamma) {
  Mat M = B * Cholesky(Ru).solve_rhs_transposed(B);
  M -= (1.0 / (gamma * gamma)) * (Bd * Cholesky(Rd).solve_rhs_transposed(Bd));
  return 0.5 * (M + M.transpose());
}

GammaTrial evaluate_gamma(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                          const Mat& Ru, const Mat& Rd, double gamma, const DesignOptions& opt,
                          Mat* Pout, Mat* Kx2out, Mat* Mout) {
  GammaTrial t;
  t.gamma = gamma;
  const long n = phi.rows();
  auto fail = [&](GammaFailure why, double value, std::string detail) {
    t.failed = why;
    t.value = value;
    t.detail = std::move(detail);
    return t;
  };
  Mat M = minimax_M(B, Bd, Ru, Rd, gamma);
  DareOptions dopt = opt.dare;
  dopt.require_stabilizing = false;  // checked here, to name the condition
  // A trial without a stabilising solution would run to the cap; 32 doublings (2^32
  // Riccati steps) still converge for closed-loop radii up to about 1 - 1e-8.
  dopt.max_iter = std::min(dopt.max_iter, 32);
  DareResult sol;
  // Empty: the trial in phi's own states. Else the MDARE broke down there and was solved in
  // balanced ones, x = D x_b (solve_dare_sda_rescaled): a plant in states 1e8 apart had
  // cond(I + G_k H_k) = 2e16, and every trial was "infeasible". The checks below then run in
  // those states too (P's eigenvalues, phi2's certificate); the Hessian is the same there.
  // No trial of the quadrotor or of 160 random plants breaks down, so none of theirs changes.
  Vec scales;
  try {
    sol = solve_dare_sda_rescaled(phi, M, Q, dopt, scales);
  } catch (const DoublingStalled& e) {
    t.stopped_early = true;  // a heuristic's verdict: the search re-checks it when it matters
    return fail(GammaFailure::kMdare, NAN, e.what());
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kCancelled) throw;
    return fail(GammaFailure::kMdare, NAN, e.what());
  }
  const bool balanced = scales.size() > 0;
  // phi, B, Bd, M and P in the states the MDARE was solved in (copies only when balanced:
  // a trial as given works on the caller's matrices), and P in phi's.
  Mat phib, Bb, Bdb, Mb, Pb;
  if (balanced) {
    const auto D = scales.asDiagonal();
    const auto Di = scales.cwiseInverse().asDiagonal();
    phib = Di * phi * D;
    Bb = Di * B;
    Bdb = Di * Bd;
    Mb = Di * M * Di;
    Pb = Di * sol.X * Di;
  }
  const Mat& Pw = sol.X;
  const Mat &phiw = balanced ? phib : phi, &Bw = balanced ? Bb : B;
  const Mat &Bdw = balanced ? Bdb : Bd, &Mw = balanced ? Mb : M;
  const Mat& P = balanced ? Pb : sol.X;  // in phi's states
  t.doublings = sol.iterations;
  // The margins the search interpolates (GammaTrial::margins), each > 0 where it holds.
  auto set_margin = [&](GammaFailure c, double m) { t.margins[int(c) - 1] = m; };
  set_margin(GammaFailure::kMdare, 1.0 - sol.closed_loop_radius);
  // (1) the solution is stabilising for the game (control and worst-case disturbance)
  if (!sol.stabilizing)
    return fail(GammaFailure::kMdare, sol.closed_loop_radius,
                "MDARE solution not stabilising with a rounding margin: rho((I + M P)^-1 phi) = " +
                    fmt(sol.closed_loop_radius));
  // (2) P >= 0
  double pmin = min_eig_relative(Pw);
  set_margin(GammaFailure::kPsd, pmin + opt.tol.solution_psd);
  if (!(pmin >= -opt.tol.solution_psd))
    return fail(GammaFailure::kPsd, pmin,
                "P not positive semidefinite: lambda_min/|lambda|_max = " + fmt(pmin));
  // (3) the disturbance player's Hessian gamma^2 Rd - Bd' P Bd > 0 (ERRATA N3)
  double hmin = hessian_min_eig(Pw, Bdw, Rd, gamma);
  // As a ratio of gamma^2 (not hmin, which flattens far above the root): nearly linear in
  // gamma near the smallest gamma on the quadrotor and on random plants, so secant steps
  // converge fast.
  // (lambda_max <= 0: the Hessian is definite at every gamma, an infinite margin).
  const double lam = hessian_gamma_sq(Pw, Bdw, Rd);
  set_margin(GammaFailure::kHessian, lam > 0.0 ? gamma * gamma / lam - 1.0 : INFINITY);
  if (!(hmin > opt.tol.definite))
    return fail(GammaFailure::kHessian, hmin,
                "gamma^2 Rd - Bd' P Bd not positive definite: lambda_min / (gamma^2 ||Rd||) = " +
                    fmt(hmin));
  // (4) phi2 = phi - B Kx2 stable with the control alone, with a margin that rounding cannot
  // fake (as (1)): a Lyapunov certificate, by Smith's doubling when that suffices (then the
  // radius is its upper bound from the powers, no eigenvalue problem: 10 us instead of 14
  // at n = 14 in every trial).
  Mat W = Mat::Identity(n, n) + Mw * Pw;
  Mat Kx2 = Cholesky(Ru).solve(Bw.transpose() * Pw * Lu(W).solve(phiw));  // x_b's gain
  StabilityCheck phi2;
  try {
    phi2 = check_stable(phiw - Bw * Kx2);
    if (balanced) Kx2 = Kx2 * scales.cwiseInverse().asDiagonal();  // the gain of phi's states
  } catch (const Error& e) {  // no Schur form (or not finite): the trial fails, the search goes on
    if (e.code() == ErrorCode::kCancelled) throw;
    return fail(GammaFailure::kPhi2Stable, INFINITY, std::string("phi - B Kx2: ") + e.what());
  }
  set_margin(GammaFailure::kPhi2Stable, 1.0 - phi2.radius);
  if (!phi2.stable)
    return fail(GammaFailure::kPhi2Stable, phi2.radius,
                "phi - B Kx2 not stable with a rounding margin: " + phi2.describe());
  t.feasible = true;
  t.value = hmin;
  if (Pout) *Pout = P;
  if (Kx2out) *Kx2out = Kx2;
  if (Mout) *Mout = M;
  return t;
}

double hessian_min_eig(const Mat& P, const Mat& Bd, const Mat& Rd, double gamma) {
  Mat Hd = gamma * gamma * Rd - Bd.transpose() * P * Bd;
  const Vec ev = symmetric_eigen(0.5 * (Hd + Hd.transpose()), false, "the Hessian").values;
  return ev(0) / (gamma * gamma * Rd.norm());
}

double hessian_gamma_sq(const Mat& P, const Mat& Bd, const Mat& Rd) {
  Cholesky L(Rd);
  Mat Hb = L.solve_lower(Bd.transpose() * P * Bd);
  Hb = L.solve_lower_rhs_transposed(Hb);
  return symmetric_eigen(0.5 * (Hb + Hb.transpose()), false, "Rd^-1/2 Bd' P Bd Rd^-1/2")
      .values.maxCoeff();
}

namespace {

// The gamma of the design: opt.gamma when given, else the search's smallest feasible gamma
// times opt.gamma_margin. Fills D.gamma, smallest_gamma, P, Kx2, M, gamma_log.
void choose_gamma(const Plant& pl, const Weights& w, const DesignOptions& opt, const LqTracker& lq,
                  Design& D) {
  auto at = [&](double g) {
    GammaTrial t = evaluate_gamma(D.phi, pl.B, D.Bd, D.Q, w.Ru, w.Rd, g, opt, &D.P, &D.Kx2, &D.M);
    D.gamma_log.push_back(t);
    return t;
  };
  if (opt.gamma > 0.0) {
    GammaTrial t = at(opt.gamma);
    if (!t.feasible)
      throw Error(ErrorCode::kInfeasible,
                  "gamma = " + fmt(opt.gamma) + " is not feasible: condition '" +
                      to_string(t.failed) + "' failed (" + t.detail + ")");
    D.gamma = opt.gamma;
    return;
  }
  GammaSearchResult gs = in_step("step 5 (gamma search)", [&] {
    return search_gamma(D.phi, pl.B, D.Bd, D.Q, w.Ru, w.Rd, opt, &lq);
  });
  D.gamma = D.smallest_gamma = gs.gamma;
  D.P = gs.P;
  D.Kx2 = gs.Kx2;
  D.M = gs.M;
  D.gamma_log = gs.log;
  if (opt.gamma_margin > 1.0) {
    const double g = opt.gamma_margin * gs.gamma;
    GammaTrial t = at(g);
    if (!t.feasible)  // feasibility was assumed monotone in gamma: say so when it is not
      throw Error(ErrorCode::kInfeasible,
                  "step 5 (gamma search): gamma_margin x smallest feasible gamma = " + fmt(g) +
                      " is not feasible: "
                      "condition '" + to_string(t.failed) + "' failed (" + t.detail + ")");
    D.gamma = g;
  }
}

// KS2 of the LQ tracker (gamma = inf, M = B Ru^-1 B') by E9's closed form
// S2 = -T (I - T)^-2 Q Hr: the yardstick of the feedforward_amplification check.
Mat lq_ramp_feedforward(const Design& D, const Mat& B, const Weights& w, const LqTracker& lq) {
  const long n = D.phi.rows();
  if (lq.error) std::rethrow_exception(lq.error);
  const Mat M = minimax_M(B, D.Bd, w.Ru, w.Rd, INFINITY);
  const Mat& P = lq.dare.X;
  const Mat M2 = Lu(Mat::Identity(n, n) + P * M).solve(Mat::Identity(n, n));
  const Mat T = D.phi.transpose() * M2;
  Lu imt(Mat::Identity(n, n) - T);
  const Mat S2 = -(T * imt.solve(imt.solve(D.Q * D.Hr)));
  return Cholesky(w.Ru).solve(B.transpose() * M2 * S2);
}

// Advice of the feedforward_amplification warning: where gamma sits and what to change.
std::string edge_of_feasibility_advice(const Design& D, const Check& amp) {
  std::string where, cure;
  if (D.smallest_gamma == 0.0) {
    where = "the given gamma";
    cure = "a larger gamma";
  } else if (D.gamma == D.smallest_gamma) {
    where = "the smallest feasible gamma";
    cure = "gamma_margin=1.05 (or a larger gamma)";
  } else {
    where = "gamma_margin=" + fmt(D.gamma / D.smallest_gamma, 4);
    cure = "a larger gamma_margin";
  }
  return "gamma = " + fmt(D.gamma) + " (" + where + ") is at the edge of feasibility: the ramp "
         "feedforward KS2 is " + fmt(amp.value, 3) + " times the LQ tracker's (gamma = inf; limit " +
         fmt(amp.limit) + "), so ramps are tracked badly; design with " + cure;
}

// T' is the game loop: near the smallest gamma it can have an eigenvalue near 1, and then
// KS2 ~ T (I - T)^-2 (E9) explodes (like 1 / (gamma - gamma_min)). Measured against the
// LQ tracker's KS2 (gamma = inf), so that neither fast sampling nor a slow mode that
// gamma does not move raises a false alarm. A warning, not an error.
void check_feedforward_amplification(const Plant& pl, const Weights& w, const DesignOptions& opt,
                                     const LqTracker& lq, Design& D) {
  const Mat KS2_lq = in_step("step 5 (LQ reference of the ramp feedforward)",
                             [&] { return lq_ramp_feedforward(D, pl.B, w, lq); });
  const double ref = KS2_lq.norm(), now = D.KS2.norm();
  const double amp = ref > 0.0 ? now / ref : (now > 0.0 ? INFINITY : 1.0);
  const double limit = opt.tol.feedforward_amplification;
  D.add(CheckName::kFeedforwardAmplification, amp, limit, amp <= limit,
        "||KS2|| / ||KS2 at gamma = inf|| (the LQ tracker's ramp feedforward)");
  Check& c = D.report.back();
  if (!c.ok) c.advice = edge_of_feasibility_advice(D, c);
}

}  // namespace

void step5_minimax_tracker(const Plant& pl, const Weights& w, const DesignOptions& opt,
                           Design& D) {
  const Tolerances& tol = opt.tol;
  const long n = pl.n(), r = pl.r();
  const Mat In = Mat::Identity(n, n);
  // Centred dynamics: the disturbance and its cancellation error enter through Bd.
  D.Bd.resize(n, 2 * pl.nd());
  D.Bd << pl.G, -pl.B * D.Bplus * pl.G;
  D.Q = pl.Cr.transpose() * w.Q2 * pl.Cr;
  D.Hr = pl.Cr.transpose() * ldlt_solve(pl.Cr * pl.Cr.transpose(), Mat::Identity(r, r));
  // gamma = inf: the search's first bracket and the ramp check's yardstick (one solve).
  const LqTracker lq = solve_lq_tracker(D.phi, pl.B, D.Bd, D.Q, w.Ru, w.Rd, opt.dare);
  choose_gamma(pl, w, opt, lq, D);

  Mat IPM = In + D.P * D.M;
  double c_ipm = balanced_condition_estimate(IPM);
  D.add(CheckName::kCondIPlusPM, c_ipm, tol.cond, c_ipm < tol.cond,
        "1-norm condition estimate of I + P M, balanced (in any units of the states)");
  if (!(c_ipm < tol.cond))
    throw Error(ErrorCode::kBreakdown, "I + P M is singular: condition number " + fmt(c_ipm));
  D.M2 = Lu(IPM).solve(In);
  D.T = D.phi.transpose() * D.M2;
  // Z [S1; S2] = [Q Hr; 0] of (15). Z's blocks commute, so det Z = det (I - T)^2 and Z is
  // invertible iff I - T is; solving through I - T (E9: S1 - S2 = (I - T)^-1 Q Hr,
  // S2 = -T (I - T)^-2 Q Hr) squares a smaller condition number than cond(Z) itself.
  Mat Z(2 * n, 2 * n);
  Z << In, -D.T, D.T, In - 2.0 * D.T;
  Mat ImT = In - D.T;
  double c_imt = balanced_condition_estimate(ImT);
  D.add(CheckName::kCondIMinusT, c_imt, tol.cond, c_imt < tol.cond,
        "1-norm condition estimate of I - T, balanced (Z of (15) is invertible iff I - T is)");
  if (!(c_imt < tol.cond))
    throw Error(ErrorCode::kAssumption, "Z of (15) is singular: I - T has condition number " +
                                            fmt(c_imt) + " (T = phi' (I + P M)^-1 has an eigenvalue near 1)");
  const Mat QH = D.Q * D.Hr;
  Lu imt(ImT);
  Mat D12 = imt.solve(QH);  // S1 - S2
  D.S2 = -D.T * imt.solve(D12);
  D.S1 = D.S2 + D12;
  {
    Mat S(2 * n, r);
    S << D.S1, D.S2;
    Mat rhs = Mat::Zero(2 * n, r);
    rhs.topRows(n) = QH;
    double zres = (Z * S - rhs).norm() / std::max(QH.norm() + Z.norm() * S.norm(), 1e-300);
    D.add(CheckName::kZResidual, zres, tol.backward, zres <= tol.backward,
          "backward residual ||Z S - [Q Hr; 0]|| / (||Q Hr|| + ||Z|| ||S||) of (15)");
  }
  Cholesky Ru(w.Ru);
  Mat BtM2 = pl.B.transpose() * D.M2;
  D.KS1 = Ru.solve(BtM2 * D.S1);
  D.KS2 = Ru.solve(BtM2 * D.S2);
  check_feedforward_amplification(pl, w, opt, lq, D);
}

}  // namespace mt
