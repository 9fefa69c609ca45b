// Step 5: the gamma search returns a feasible gamma within its tolerance of infeasibility,
// its MDARE solution solves the MDARE, and a failed condition is named.
#include <cmath>
#include <string>

#include "check.hpp"
#include "plants.hpp"
#include "minimax_track/design/design.hpp"
#include "minimax_track/design/gamma_search.hpp"
#include "minimax_track/design/minimax_tracker.hpp"
#include "minimax_track/linalg/stability.hpp"

using mt::Mat;

MT_TEST_MAIN {
  const mt::Plant p = mt_test::double_integrator();
  const mt::Weights w = mt_test::double_integrator_weights();
  mt::DesignOptions opt;
  const mt::Design D = mt::design(p, w, opt);

  // The search on the design's centred dynamics finds the design's gamma.
  const mt::GammaSearchResult gs = mt::search_gamma(D.phi, p.B, D.Bd, D.Q, w.Ru, w.Rd, opt);
  CHECK(gs.gamma == D.smallest_gamma);
  CHECK(!gs.log.empty());

  // The smallest feasible gamma is feasible; gamma (1 - gamma_tol) is not (the bisection
  // stops when hi - lo <= gamma_tol hi with lo infeasible, and feasibility is monotone).
  Mat P, Kx2, M;
  const mt::GammaTrial at = mt::evaluate_gamma(D.phi, p.B, D.Bd, D.Q, w.Ru, w.Rd, gs.gamma, opt,
                                               &P, &Kx2, &M);
  CHECK(at.feasible);
  CHECK(at.failed == mt::GammaFailure::kNone);
  const mt::GammaTrial below =
      mt::evaluate_gamma(D.phi, p.B, D.Bd, D.Q, w.Ru, w.Rd, gs.gamma * (1 - opt.gamma_tol), opt);
  CHECK(!below.feasible);
  CHECK(below.failed != mt::GammaFailure::kNone);
  CHECK(!below.detail.empty());
  CHECK(std::string(mt::to_string(below.failed)) != "");

  // The MDARE P = Q + phi' P (I + M P)^-1 phi at that gamma, with M from minimax_M.
  CHECK((M - mt::minimax_M(p.B, D.Bd, w.Ru, w.Rd, gs.gamma)).norm() == 0.0);
  const long n = p.n();
  const Mat rhs = D.Q + D.phi.transpose() * P *
                            (Mat::Identity(n, n) + M * P).partialPivLu().solve(D.phi);
  // The solver verifies its relative residual to DareOptions::residual_tol.
  CHECK((rhs - P).norm() <= opt.dare.residual_tol * std::max(P.norm(), 1.0));
  // Condition (3): the disturbance player's Hessian is positive definite above the limit.
  CHECK(mt::hessian_min_eig(P, D.Bd, w.Rd, gs.gamma) > opt.tol.definite);
  // Condition (4): phi - B Kx2 is stable, certified (a Lyapunov certificate); the trial's
  // margin is 1 - an upper bound on the radius (rounding of the two radii: 1e-14).
  const double rho2 = mt::spectral_radius(D.phi - p.B * Kx2);
  CHECK(rho2 < 1.0 && mt::check_stable(D.phi - p.B * Kx2).stable);
  const double m4 = at.margin(mt::GammaFailure::kPhi2Stable);
  CHECK(m4 > 0.0 && m4 <= 1.0 - rho2 + 1e-14);

  // A gamma far below the smallest is infeasible, and the failure has its string form.
  const mt::GammaTrial low = mt::evaluate_gamma(D.phi, p.B, D.Bd, D.Q, w.Ru, w.Rd, 1e-3 * gs.gamma, opt);
  CHECK(!low.feasible);
  const std::string name = mt::to_string(low.failed);
  CHECK(name == "mdare" || name == "P_psd" || name == "hessian" || name == "phi2_stable");

  // The report's checks carry their severity; the step-5 warning has no advice when ok.
  const mt::Check& amp = D.check(mt::CheckName::kFeedforwardAmplification);
  CHECK(amp.severity == mt::Severity::kWarning);
  CHECK(amp.ok == amp.advice.empty());
  // This plant's search ends where KS2 explodes (see test_design.cpp): the advice says so,
  // with the numbers Python's warning has always carried.
  CHECK(!amp.ok);
  CHECK(amp.advice.find("is at the edge of feasibility") != std::string::npos);
  CHECK(amp.advice.find("(the smallest feasible gamma)") != std::string::npos);
  CHECK(amp.advice.find("gamma_margin=1.05") != std::string::npos);
  CHECK(D.check(mt::CheckName::kMdareResidual).severity == mt::Severity::kError);
  CHECK(std::string(mt::to_string(mt::CheckName::kEstimatorRadius)) == "estimator_radius");
  return mt_test::report();
}
