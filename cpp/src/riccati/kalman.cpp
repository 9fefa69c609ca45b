#include "minimax_track/riccati/kalman.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/modes.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

namespace {

void check_filter_inputs(const Mat& A, const Mat& C, const Mat& RN) {
  check_square(A, "A");
  check_finite(A, "A");
  check_shape(C, "C", -1, A.rows());
  check_finite(C, "C");
  check_shape(RN, "RN", C.rows(), C.rows());
  check_pd(RN, "RN");
}

// Filter gain P C' S^-1 = (S^-1 C P)' with the innovation covariance S = C P C' + RN (P and S
// symmetric): the products and the LU solve in the small kernels or the BLAS (blas.hpp). By
// Eigen's LDLT and products it was 80 K instructions per doubling of the limiting filter
// (the quadrotor's 17 states, 14 outputs), more than the doubling itself.
Mat filter_gain(const Mat& P, const Mat& C, const Mat& RN) {
  Mat CP, S, Y;
  gemm(C, false, P, false, CP);
  gemm(CP, false, C, true, S);
  S += RN;
  LuFactor lu;
  lu.compute(S);
  lu.solve(CP, Y);
  return Y.transpose();
}

}  // namespace

std::string describe_marginal(const std::vector<MarginalMode>& modes,
                              const std::vector<std::string>& names) {
  std::ostringstream os;
  for (const char* kind : {"undetectable", "unexcited"}) {
    std::vector<Mode> sel;
    for (const auto& md : modes)
      if (md.kind == kind) sel.push_back({md.eigenvalue, md.direction, CVec()});  // for naming
    if (sel.empty()) continue;
    if (os.tellp() > 0) os << "; ";
    os << sel.size() << " " << kind << " (" << describe_modes(sel, names) << ")";
  }
  return os.str();
}

std::vector<MarginalMode> filter_marginal_modes(const Mat& A, const Mat& C, const Mat& Qp,
                                                const Tolerances& tol) {
  const double circle_tol = tol.circle, rtol = tol.mode_rank;
  std::vector<MarginalMode> modes;
  const ModeTests tests(A);  // one balanced Schur form for both tests
  // Undetectable from C: unreachable modes of (A', C').
  for (const auto& md : tests.unobservable(C, 1.0 - circle_tol, rtol))
    modes.push_back({md.eigenvalue, "undetectable", md.direction});
  // Not excited by the process noise, on the unit circle: unreachable modes of (A, Qp).
  for (const auto& md : tests.unreachable(Qp, 1.0 - circle_tol, rtol))
    if (std::abs(std::abs(md.eigenvalue) - 1.0) <= circle_tol)
      modes.push_back({md.eigenvalue, "unexcited", md.direction});
  return modes;
}

KalmanResult dlqe(const Mat& A, const Mat& G, const Mat& C, const Mat& QN, const Mat& RN,
                  const DareOptions& opt) {
  check_filter_inputs(A, C, RN);
  check_shape(G, "G", A.rows(), -1);
  check_finite(G, "G");
  check_shape(QN, "QN", G.cols(), G.cols());
  check_psd(QN, "QN");
  Mat Qp = G * QN * G.transpose();
  Qp = 0.5 * (Qp + Qp.transpose()).eval();
  // The filter Riccati equation is the control DARE of the dual pair (A', C').
  DareResult d;
  try {
    d = solve_dare(A.transpose(), C.transpose(), Qp, RN, Mat(), opt);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kAssumption && e.code() != ErrorCode::kNoSolution) throw;
    auto modes = filter_marginal_modes(A, C, Qp, Tolerances{});
    if (modes.empty()) throw;
    throw Error(ErrorCode::kAssumption, "no stabilising filter: the filter Riccati equation has no "
                                        "stabilising solution because of " +
                                            describe_marginal(modes, {}) + " mode(s)");
  }
  KalmanResult res;
  res.P = d.X;
  res.Lf = filter_gain(res.P, C, RN);
  res.L = A * res.Lf;
  res.E = eigenvalues(A - res.L * C, "A - L C");
  res.iterations = d.iterations;
  res.residual = d.residual;
  res.dare = d;
  return res;
}

KalmanResult dlqe_limiting(const Mat& A, const Mat& Qp, const Mat& C, const Mat& RN,
                           double gain_tol, const DareOptions& opt) {
  check_filter_inputs(A, C, RN);
  check_shape(Qp, "Qp", A.rows(), A.rows());
  check_psd(Qp, "Qp");
  validate(opt);
  Mat CtRinvC = C.transpose() * ldlt_solve(RN, C);
  SdaIteration it(A.transpose(), 0.5 * (CtRinvC + CtRinvC.transpose()), Qp);
  Mat gain = filter_gain(it.H(), C, RN);
  KalmanResult res;
  double change = INFINITY;
  for (int k = 0; k < opt.max_iter; ++k) {
    check_cancelled();
    it.step(opt.breakdown_cond);
    res.iterations = k + 1;
    Mat next = filter_gain(it.H(), C, RN);
    if (!all_finite(next)) break;
    change = (next - gain).norm() / std::max(next.norm(), 1e-300);
    gain.swap(next);
    if (k >= 1 && change <= gain_tol) break;
  }
  if (!(change <= gain_tol))
    throw Error(ErrorCode::kNoConvergence,
                "the limiting filter gain did not settle in " + std::to_string(res.iterations) +
                    " doublings (last relative change " + fmt(change) + " > " + fmt(gain_tol) + ")");
  res.P = it.H();
  res.Lf = gain;
  // Verify: one more Riccati step on P must reproduce the gain.
  Mat Pn = A * (res.P - res.Lf * C * res.P) * A.transpose() + Qp;
  Pn = 0.5 * (Pn + Pn.transpose()).eval();
  Mat gn = filter_gain(Pn, C, RN);
  res.residual = (gn - res.Lf).norm() / std::max(res.Lf.norm(), 1e-300);
  if (!(res.residual <= std::max(100 * gain_tol, opt.residual_tol)))
    throw Error(ErrorCode::kNotVerified, "the limiting filter gain is not a fixed point: relative "
                                         "change over one more Riccati step " + fmt(res.residual));
  double pres = dare_residual(A.transpose(), CtRinvC, Qp, res.P);
  res.limiting = !(pres <= opt.residual_tol);
  res.L = A * res.Lf;
  res.E = eigenvalues(A - res.L * C, "A - L C");
  return res;
}

}  // namespace mt
