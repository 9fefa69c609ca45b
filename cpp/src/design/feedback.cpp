#include "minimax_track/design/feedback.hpp"

#include <cmath>

#include "minimax_track/design/step_error.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/lqr.hpp"
#include "minimax_track/riccati/place.hpp"

namespace mt {

namespace {

// The gain, and the spectral radius of A - B K1 when the method has already computed it
// from the same matrix (NaN otherwise).
Mat stabilising_gain(const Plant& pl, const DesignOptions& opt, Design& D, double& radius) {
  radius = NAN;
  const long n = pl.n(), m = pl.m();
  switch (opt.feedback) {
    case FeedbackMethod::kLqr: {
      Mat Q1 = opt.Q1.size() ? opt.Q1 : Mat::Identity(n, n);
      Mat R1 = opt.R1.size() ? opt.R1 : Mat::Identity(m, m);
      // The equation's condition number is not reported for step 1 (only K1 is used); the
      // solver still estimates it where the closed loop is near the circle (dare.hpp).
      DareOptions dopt = opt.dare;
      dopt.estimate_condition = false;
      LqrResult lq = dlqr(pl.A, pl.B, Q1, R1, Mat(), dopt);
      D.add(CheckName::kK1DareResidual, lq.dare.residual, opt.dare.residual_tol, true,
            "relative residual of the step-1 LQR Riccati equation");
      // dlqr's eigenvalues are of A - B K, formed as phi is below (each unit's inlined
      // product may round the last bit differently): no second eigenvalue problem.
      radius = spectral_radius_of(lq.E);
      return lq.K;
    }
    case FeedbackMethod::kPoles:
      return place(pl.A, pl.B, opt.poles);
    case FeedbackMethod::kGiven:
      check_shape(opt.K1, "K1", m, n);
      check_finite(opt.K1, "K1");
      return opt.K1;
  }
  throw Error(ErrorCode::kInvalidOption, "unknown feedback method");
}

}  // namespace

void step1_feedback(const Plant& pl, const DesignOptions& opt, Design& D) {
  // Only the gain's own errors carry the step's name (as they always have).
  double rho_phi = NAN;
  D.K1 = in_step("step 1 (stabilising feedback)",
                 [&] { return stabilising_gain(pl, opt, D, rho_phi); });
  D.phi = pl.A - pl.B * D.K1;
  if (std::isnan(rho_phi)) rho_phi = spectral_radius(D.phi);
  D.add(CheckName::kPhiRadius, rho_phi, 1.0, rho_phi < 1.0, "spectral radius of phi = A - B K1");
  if (!(rho_phi < 1.0))
    throw Error(ErrorCode::kAssumption, "K1 does not stabilise (A, B): spectral radius of "
                                        "A - B K1 is " + fmt(rho_phi) + " >= 1");
}

}  // namespace mt
