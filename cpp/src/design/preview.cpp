#include "minimax_track/design/preview.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

namespace {

// T^j from the squares sq[i] = T^(2^i) (binary decomposition of j >= 1).
Mat power_from_squares(const std::vector<Mat>& sq, long j) {
  Mat X;
  for (std::size_t i = 0; j > 0; ++i, j >>= 1) {
    if (!(j & 1)) continue;
    if (X.size() == 0) X = sq[i];
    else X = (X * sq[i]).eval();
  }
  return X;
}

}  // namespace

long preview_reach(const Mat& T, double rel) {
  if (T.rows() != T.cols() || T.rows() < 1)
    throw Error(ErrorCode::kInvalidOption, "preview_reach needs a square T, got " +
                                               std::to_string(T.rows()) + " x " + std::to_string(T.cols()));
  if (!(rel > 0.0 && rel < 1.0))
    throw Error(ErrorCode::kInvalidOption, "preview_reach needs 0 < rel < 1, got " + fmt(rel));
  const double rho = spectral_radius(T);
  if (!(rho < 1.0))
    throw Error(ErrorCode::kInvalidOption,
                "preview_reach needs a stable T (T' is the game's closed loop), spectral radius " + fmt(rho));
  // Squaring: sq[i] = T^(2^i) until one is small; the peak is fixed from these powers so
  // that the bisection below compares against one threshold.
  std::vector<Mat> sq{T};
  std::vector<double> norms{T.norm()};
  double peak = std::max(std::sqrt(double(T.rows())), norms[0]);  // ||T^0||_F = sqrt(n)
  while (norms.back() > rel * peak) {
    if (sq.size() > 62)
      throw Error(ErrorCode::kNotVerified, "preview_reach: ||T^(2^62)|| is still above " + fmt(rel) +
                                               " x the largest power (spectral radius " + fmt(rho) + ")");
    sq.push_back(sq.back() * sq.back());
    norms.push_back(sq.back().norm());
    if (!std::isfinite(norms.back()))
      throw Error(ErrorCode::kNotVerified, "preview_reach: the powers of T overflowed");
    peak = std::max(peak, norms.back());
  }
  const double thr = rel * peak;
  if (sq.size() == 1) return 1;
  // ||T^lo|| > thr >= ||T^hi||: bisection to adjacent lo, hi.
  long hi = 1L << (sq.size() - 1), lo = hi / 2;
  while (hi - lo > 1) {
    const long mid = lo + (hi - lo) / 2;
    if (power_from_squares(sq, mid).norm() <= thr) hi = mid;
    else lo = mid;
  }
  return hi;
}

PreviewGains preview_gains(const Design& D, const Mat& B, const Mat& Ru, long Np,
                           const Tolerances& tol) {
  if (Np < 0) throw Error(ErrorCode::kInvalidOption, "preview Np must be >= 0, got " + std::to_string(Np));
  const long n = D.phi.rows();
  if (n < 1 || D.T.rows() != n || D.M2.rows() != n)
    throw Error(ErrorCode::kInvalidOption, "preview_gains needs a computed design (T, M2 of step 5)");
  check_shape(B, "B", n, -1);
  const long m = B.cols(), r = D.Hr.cols();
  check_shape(Ru, "Ru", m, m);
  check_shape(D.KS2, "KS2", m, r);
  PreviewGains pg;
  pg.Np = Np;
  Cholesky ru(Ru);
  const Mat W = ru.solve(B.transpose() * D.M2);  // Ru^-1 B' M2, m x n
  // V = T^j Q Hr, advanced once per j (n x r): the O(Np n^2 r) part.
  Mat V = D.Q * D.Hr, Vn(n, r);
  pg.Kp.resize(m, Np * r);
  for (long j = 1; j <= Np; ++j) {
    Vn.noalias() = D.T * V;
    V.swap(Vn);
    pg.Kp.middleCols((j - 1) * r, r).noalias() = W * V;
  }
  Vn.noalias() = D.T * V;  // T^{Np+1} Q Hr
  Lu imt(Mat::Identity(n, n) - D.T);
  const Mat EV = imt.solve(Vn);         // (I - T)^-1 T^{Np+1} Q Hr
  pg.Ka = W * EV;
  const Mat Kb = W * imt.solve(EV);     // (I - T)^-2 T^{Np+1} Q Hr
  // Ramp identity: sum_j j Kp_j + Np Ka + Kb = -KS2, relative to the terms' sizes.
  Mat R = Kb + double(Np) * pg.Ka + D.KS2;
  double scale = Kb.norm() + double(Np) * pg.Ka.norm() + D.KS2.norm();
  for (long j = 1; j <= Np; ++j) {
    const auto Kj = pg.Kp.middleCols((j - 1) * r, r);
    R += double(j) * Kj;
    scale += double(j) * Kj.norm();
  }
  pg.ramp_residual = scale > 0.0 ? R.norm() / scale : 0.0;
  if (!(pg.ramp_residual <= tol.identity))
    throw Error(ErrorCode::kNotVerified,
                "preview gains (Np = " + std::to_string(Np) + ") fail the ramp identity "
                "sum_j j Kp_j + Np Ka + Kb = -KS2: relative residual " + fmt(pg.ramp_residual) +
                    " > " + fmt(tol.identity));
  pg.Kb = Np == 0 ? Mat(-D.KS2) : Kb;  // Np = 0: the paper's term exactly
  pg.reach = preview_reach(D.T);
  return pg;
}

}  // namespace mt
