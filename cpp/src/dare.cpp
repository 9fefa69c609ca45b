#include "minimax_track/dare.hpp"

#include <cmath>

#include "minimax_track/error.hpp"
#include "minimax_track/validate.hpp"

namespace mt {

namespace {
void symmetrize(Mat& X) { X = 0.5 * (X + X.transpose()).eval(); }
}  // namespace

SdaIteration::SdaIteration(const Mat& A, const Mat& G, const Mat& H) : A_(A), G_(G), H_(H) {
  symmetrize(G_);
  symmetrize(H_);
  const long n = A_.rows();
  W_.resize(n, n);
  rhs_.resize(n, 2 * n);
  sol_.resize(n, 2 * n);
  t1_.resize(n, n);
  t2_.resize(n, n);
}

double SdaIteration::step(double breakdown_cond) {
  const long n = A_.rows();
  W_.noalias() = G_ * H_;
  W_.diagonal().array() += 1.0;
  lu_.compute(W_);
  // The pivot ratio is free; the 1-norm condition estimate (as costly as the LU at small
  // n) is only needed when the pivots hint at near-singularity.
  const auto piv = lu_.matrixLU().diagonal().cwiseAbs();
  double pmax = piv.maxCoeff(), pmin = piv.minCoeff();
  double cond = pmin > 0.0 ? pmax / pmin : INFINITY;
  if (!(cond < 1e8)) {
    double rc = lu_.rcond();
    cond = rc > 0.0 ? 1.0 / rc : INFINITY;
  }
  if (!(cond < breakdown_cond))
    throw Error(ErrorCode::kBreakdown,
                "doubling broke down: I + G_k H_k is singular to working precision "
                "(condition estimate " + fmt(cond) + " > " + fmt(breakdown_cond) + ")");
  rhs_.leftCols(n) = A_;
  rhs_.rightCols(n) = G_;
  sol_ = lu_.solve(rhs_);  // [(I + G H)^-1 A, (I + G H)^-1 G]
  // H+ = H + A' H (I + G H)^-1 A
  t1_.noalias() = H_ * sol_.leftCols(n);
  H_.noalias() += A_.transpose() * t1_;
  // G+ = G + A (I + G H)^-1 G A'
  t1_.noalias() = A_ * sol_.rightCols(n);
  G_.noalias() += t1_ * A_.transpose();
  // A+ = A (I + G H)^-1 A
  t2_.noalias() = A_ * sol_.leftCols(n);
  A_.swap(t2_);
  symmetrize(G_);
  symmetrize(H_);
  if (!A_.allFinite() || !G_.allFinite() || !H_.allFinite())
    throw Error(ErrorCode::kBreakdown, "doubling produced NaN or Inf (the iterates overflowed)");
  return cond;
}

double SdaIteration::stability_bound(int doublings) const {
  // A_k = (I + G_k X) S^(2^k) with S the closed loop, so ||(I + G_k X)^-1 A_k||_F bounds
  // rho(S)^(2^k) from above: below 1 it proves stability without an eigenvalue problem.
  const long n = A_.rows();
  Mat W = Mat::Identity(n, n) + G_ * H_;
  double f = W.partialPivLu().solve(A_).norm();
  if (!(f < 1.0)) return INFINITY;
  return std::pow(f, std::ldexp(1.0, -doublings));
}

double dare_residual(const Mat& A, const Mat& G, const Mat& H, const Mat& X) {
  const long n = A.rows();
  Mat W = Mat::Identity(n, n) + G * X;
  Mat T = A.transpose() * X * W.partialPivLu().solve(A);
  double denom = H.norm() + T.norm();
  if (denom == 0.0) denom = 1.0;
  return (X - T - H).norm() / denom;
}

DareResult solve_dare_sda(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt) {
  check_square(A, "A");
  check_finite(A, "A");
  const long n = A.rows();
  check_shape(G, "G", n, n);
  check_shape(H, "H", n, n);
  check_symmetric(G, "G");
  check_symmetric(H, "H");
  if (opt.max_iter < 1) throw Error(ErrorCode::kInvalidOption, "max_iter must be >= 1");

  DareResult res;
  SdaIteration it(A, G, H);
  double change = INFINITY;
  for (int k = 0; k < opt.max_iter; ++k) {
    Mat Hold = it.H();
    res.condition = std::max(res.condition, it.step(opt.breakdown_cond));
    res.iterations = k + 1;
    double nrm = it.H().norm();
    change = (it.H() - Hold).norm();
    if (change <= opt.tol * std::max(nrm, 1e-300) || it.A().norm() == 0.0) break;
  }
  if (!(change <= opt.tol * std::max(it.H().norm(), 1e-300)) && it.A().norm() != 0.0)
    throw Error(ErrorCode::kNoConvergence,
                "Riccati doubling did not converge in " + std::to_string(opt.max_iter) +
                    " doublings (last relative change " + fmt(change / it.H().norm()) +
                    "); a stabilising solution may not exist");
  res.X = it.H();
  res.residual = dare_residual(A, G, H, res.X);
  if (!(res.residual <= opt.residual_tol))
    throw Error(ErrorCode::kNotVerified, "Riccati solution failed verification: relative residual " +
                                             fmt(res.residual) + " > " + fmt(opt.residual_tol));
  res.closed_loop_radius = it.stability_bound(res.iterations);
  if (!(res.closed_loop_radius < 1.0)) {
    Mat W = Mat::Identity(n, n) + G * res.X;
    res.closed_loop_radius = spectral_radius(W.partialPivLu().solve(A));
  }
  if (opt.require_stabilizing && !(res.closed_loop_radius < 1.0))
    throw Error(ErrorCode::kNotVerified,
                "Riccati solution is not stabilising: closed-loop spectral radius " +
                    fmt(res.closed_loop_radius) + " >= 1");
  return res;
}

DareResult solve_dare(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S,
                      const DareOptions& opt) {
  check_square(A, "A");
  check_finite(A, "A");
  const long n = A.rows();
  check_shape(B, "B", n, -1);
  check_finite(B, "B");
  const long m = B.cols();
  check_shape(Q, "Q", n, n);
  check_symmetric(Q, "Q");
  check_shape(R, "R", m, m);
  check_symmetric_invertible(R, "R");
  Mat Ad = A, Qd = Q;
  Eigen::PartialPivLU<Mat> Rlu(R);
  if (S.size() != 0) {
    check_shape(S, "S", n, m);
    check_finite(S, "S");
    // Remove the cross term: A - B R^-1 S', Q - S R^-1 S'.
    Ad -= B * Rlu.solve(S.transpose());
    Qd -= S * Rlu.solve(S.transpose());
    Qd = 0.5 * (Qd + Qd.transpose()).eval();
  }
  Mat G = B * Rlu.solve(B.transpose());
  G = 0.5 * (G + G.transpose()).eval();
  return solve_dare_sda(Ad, G, Qd, opt);
}

}  // namespace mt
