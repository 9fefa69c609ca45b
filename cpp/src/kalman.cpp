#include "minimax_track/kalman.hpp"

#include <algorithm>
#include <cmath>

#include "minimax_track/error.hpp"
#include "minimax_track/validate.hpp"

namespace mt {

namespace {

using CMat = Eigen::MatrixXcd;

void check_filter_inputs(const Mat& A, const Mat& C, const Mat& RN) {
  check_square(A, "A");
  check_finite(A, "A");
  check_shape(C, "C", -1, A.rows());
  check_finite(C, "C");
  check_shape(RN, "RN", C.rows(), C.rows());
  check_pd(RN, "RN");
}

// Filter gain P C' (C P C' + RN)^-1 and the innovation covariance solve.
Mat filter_gain(const Mat& P, const Mat& C, const Mat& RN) {
  Mat S = C * P * C.transpose() + RN;
  Mat PCt = P * C.transpose();
  return S.ldlt().solve(PCt.transpose()).transpose();
}

// Null vectors of a complex matrix: right singular vectors with sigma <= tol.
std::vector<Eigen::VectorXcd> null_vectors(const CMat& M, double tol) {
  Eigen::JacobiSVD<CMat> svd(M, Eigen::ComputeFullV);
  std::vector<Eigen::VectorXcd> out;
  const auto& s = svd.singularValues();
  for (long i = 0; i < M.cols(); ++i) {
    double si = i < s.size() ? s(i) : 0.0;
    if (si <= tol) out.push_back(svd.matrixV().col(i));
  }
  return out;
}

}  // namespace

std::vector<MarginalMode> filter_marginal_modes(const Mat& A, const Mat& C, const Mat& Qp,
                                                double circle_tol, double rtol) {
  const long n = A.rows();
  std::vector<MarginalMode> modes;
  if (n == 0) return modes;
  Eigen::VectorXcd ev = Eigen::EigenSolver<Mat>(A, false).eigenvalues();
  // Cluster eigenvalues (a Jordan block of size k spreads its eigenvalue by eps^(1/k));
  // the PBH test is done at the cluster mean, which is accurate.
  std::vector<bool> used(n, false);
  const double scale = std::max({1.0, A.norm(), C.size() ? C.norm() : 0.0});
  const double qn = Qp.norm();
  for (long i = 0; i < n; ++i) {
    if (used[i]) continue;
    std::complex<double> sum = 0.0;
    long cnt = 0;
    for (long j = i; j < n; ++j) {
      if (!used[j] && std::abs(ev(j) - ev(i)) <= 1e-3 * std::max(1.0, std::abs(ev(i)))) {
        used[j] = true;
        sum += ev(j);
        ++cnt;
      }
    }
    std::complex<double> mu = sum / double(cnt);
    if (std::abs(mu.imag()) < 1e-9) mu = mu.real();
    if (mu.imag() < 0.0) continue;  // reported with its conjugate
    if (std::abs(mu) < 1.0 - circle_tol) continue;
    CMat lam = mu * CMat::Identity(n, n) - A.cast<std::complex<double>>();
    CMat obs(n + C.rows(), n);
    obs << lam, C.cast<std::complex<double>>();
    for (const auto& v : null_vectors(obs, rtol * scale))
      modes.push_back({mu, "undetectable", v.cwiseAbs()});
    if (std::abs(std::abs(mu) - 1.0) <= circle_tol) {
      CMat exc(2 * n, n);
      Mat Qs = qn > 0 ? Mat(Qp / qn) : Mat::Zero(n, n);
      exc << lam.adjoint(), Qs.cast<std::complex<double>>();
      for (const auto& w : null_vectors(exc, rtol * scale))
        modes.push_back({mu, "unexcited", w.cwiseAbs()});
    }
  }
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
  Mat CtRinvC = C.transpose() * RN.ldlt().solve(C);
  DareResult d = solve_dare_sda(A.transpose(), 0.5 * (CtRinvC + CtRinvC.transpose()), Qp, opt);
  KalmanResult res;
  res.P = d.X;
  res.Lf = filter_gain(res.P, C, RN);
  res.L = A * res.Lf;
  res.E = Eigen::EigenSolver<Mat>(A - res.L * C, false).eigenvalues();
  res.iterations = d.iterations;
  res.residual = d.residual;
  return res;
}

KalmanResult dlqe_limiting(const Mat& A, const Mat& Qp, const Mat& C, const Mat& RN,
                           double gain_tol, const DareOptions& opt) {
  check_filter_inputs(A, C, RN);
  check_shape(Qp, "Qp", A.rows(), A.rows());
  check_psd(Qp, "Qp");
  Mat CtRinvC = C.transpose() * RN.ldlt().solve(C);
  SdaIteration it(A.transpose(), 0.5 * (CtRinvC + CtRinvC.transpose()), Qp);
  Mat gain = filter_gain(it.H(), C, RN);
  KalmanResult res;
  double change = INFINITY;
  for (int k = 0; k < opt.max_iter; ++k) {
    it.step(opt.breakdown_cond);
    res.iterations = k + 1;
    Mat next = filter_gain(it.H(), C, RN);
    if (!next.allFinite()) break;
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
  res.E = Eigen::EigenSolver<Mat>(A - res.L * C, false).eigenvalues();
  return res;
}

}  // namespace mt
