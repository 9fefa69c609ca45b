#include "minimax_track/design/filter.hpp"

#include <cmath>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/kalman.hpp"

namespace mt {

namespace {

// [[Ax, G], [0, I]]: the disturbance is a random walk beside the state.
Mat augmented(const Plant& pl, const Mat& Ax) {
  const long n = pl.n(), nd = pl.nd(), na = n + nd;
  Mat Aa = Mat::Zero(na, na);
  Aa.topLeftCorner(n, n) = Ax;
  Aa.topRightCorner(n, nd) = pl.G;
  Aa.bottomRightCorner(nd, nd).setIdentity();
  return Aa;
}

// Advice of the estimator_radius warning (ERRATA E8: the paper's literal model
// [[phi, G], [0, I]] can leave the real error dynamics unstable).
std::string unstable_estimator_advice(double rho, EstimatorModel model) {
  return "the real estimation error is unstable: spectral radius " + fmt(rho) +
         " of [[A, G], [0, I]] (I - L [C H]) (estimator='" + to_string(model) +
         "'; see ERRATA E8)";
}

}  // namespace

void step2_filter(const Plant& pl, const Weights& w, const DesignOptions& opt, Design& D) {
  const Tolerances& tol = opt.tol;
  const long n = pl.n(), nd = pl.nd(), na = n + nd;
  Mat Aa = augmented(pl, pl.A);
  Mat Adesign = opt.estimator == EstimatorModel::kPlant ? Aa : augmented(pl, D.phi);
  Mat Ca(pl.p(), na);
  Ca << pl.C, pl.H;
  Mat Qp = Mat::Zero(na, na);
  if (w.Qx.size()) Qp.topLeftCorner(n, n) = w.Qx;
  Qp.bottomRightCorner(nd, nd) = w.Qw;
  Mat RN = pl.V * w.Qv * pl.V.transpose();
  RN = 0.5 * (RN + RN.transpose()).eval();

  D.marginal_modes = filter_marginal_modes(Adesign, Ca, Qp, tol);
  std::vector<MarginalMode> outside;
  for (const auto& md : D.marginal_modes)
    if (md.kind == "undetectable" && std::abs(md.eigenvalue) > 1.0 + tol.circle)
      outside.push_back(md);
  D.add(CheckName::kFilterMarginalModes, double(D.marginal_modes.size()), 0.0,
        D.marginal_modes.empty() || opt.marginal == MarginalPolicy::kAllow,
        D.marginal_modes.empty() ? "no undetectable or unexcited modes on the unit circle"
                                 : describe_marginal(D.marginal_modes, D.augmented_names));
  if (!outside.empty())
    throw Error(ErrorCode::kAssumption,
                "the augmented pair ([[A, G], [0, I]], [C, H]) is not detectable: " +
                    describe_marginal(outside, D.augmented_names) +
                    " outside the unit circle; no filter can track them");
  KalmanResult kf;
  if (D.marginal_modes.empty()) {
    kf = dlqe(Adesign, Mat::Identity(na, na), Ca, Qp, RN, opt.dare);
  } else if (opt.marginal == MarginalPolicy::kAllow) {
    kf = dlqe_limiting(Adesign, Qp, Ca, RN, opt.filter_gain_tol, opt.dare);
  } else {
    throw Error(ErrorCode::kAssumption,
                "the augmented filter has modes on the unit circle that it cannot estimate "
                "(ERRATA E11): " + describe_marginal(D.marginal_modes, D.augmented_names) +
                    ". Pass marginal='allow' to compute the limiting filter gain "
                    "(those modes stay at |lambda| = 1 in the estimation error), or add "
                    "measurements or process noise (Qx)");
  }
  D.L = kf.Lf;
  D.Lp = Aa * kf.Lf;
  D.Pf = kf.P;
  D.filter_limiting = kf.limiting;
  D.add(CheckName::kFilterResidual, kf.residual, opt.dare.residual_tol, true,
        kf.limiting ? "relative change of the limiting filter gain over one more Riccati step "
                      "(the covariance does not converge: ERRATA N2)"
                    : "relative residual of the filter Riccati equation");
  const Mat Ia = Mat::Identity(na, na);
  double rho_real = spectral_radius(Aa * (Ia - kf.Lf * Ca));
  // Designed on the plant's model (the default), the two error dynamics are one matrix.
  double rho_design = opt.estimator == EstimatorModel::kPlant
                          ? rho_real
                          : spectral_radius(Adesign * (Ia - kf.Lf * Ca));
  // With marginal = allow the marginal modes stay at |lambda| = 1 by design.
  bool allow = opt.marginal == MarginalPolicy::kAllow && !D.marginal_modes.empty();
  D.add(CheckName::kEstimatorRadius, rho_real, 1.0,
        rho_real < 1.0 || (allow && rho_real <= 1.0 + tol.circle),
        "spectral radius of the real estimation-error dynamics [[A, G], [0, I]] (I - L [C H])");
  if (!D.report.back().ok) D.report.back().advice = unstable_estimator_advice(rho_real, opt.estimator);
  D.add(CheckName::kEstimatorRadiusDesigned, rho_design, 1.0, rho_design <= 1.0 + tol.circle,
        "spectral radius of the error dynamics of the model the gain was designed on");
}

}  // namespace mt
