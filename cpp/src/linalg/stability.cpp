#include "minimax_track/linalg/stability.hpp"

#include <cmath>
#include <limits>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/riccati/stein.hpp"

namespace mt {

std::string StabilityCheck::describe() const {
  std::string s = "spectral radius " + fmt(radius);
  if (radius >= 1.0) return s + " >= 1 (eigenvalue " + fmt(worst) + ")";
  return s + " (eigenvalue " + fmt(worst) + ", 1 - |lambda| = " + fmt(1.0 - radius) +
         ") but no Lyapunov certificate: S'WS - W = -I is too ill-conditioned for its "
         "solution to prove stability, which rounding cannot then be told from";
}

namespace {

// Doublings of Smith's iteration at most: 2^20 terms of the series, enough for a radius up
// to about 1 - 2e-5 (the quadrotor's gamma trials settle in 13); beyond, or when the powers
// overflow on the way down, the Stein solver's W is used instead.
constexpr int kSmithDoublings = 20;

// W = sum_k S'^k S^k, the solution of S'WS - W = -I for a stable S, by Smith's doubling
// (W += P'WP, P = P^2, so W_j sums the first 2^j terms): products only, through gemm. Stops
// when ||P||^2 <= eps (the rest of the series, P'WP, is below rounding); false when it does
// not get there. On success `radius` is ||P||_F^(2^-j) for P = S^(2^j), which bounds
// rho(S) from above (rho(P) = rho(S)^(2^j)), as computed.
bool smith_lyapunov(const Mat& S, Mat& W, double& radius) {
  const long n = S.rows();
  Mat P = S, PW, P2;
  W = Mat::Identity(n, n);
  for (int j = 0; j < kSmithDoublings; ++j) {
    gemm(P, true, W, false, PW);
    gemm_add(PW, false, P, false, W);
    gemm(P, false, P, false, P2);
    P.swap(P2);
    const double p = P.norm();
    if (!std::isfinite(p) || !all_finite(W)) return false;
    if (p * p <= std::numeric_limits<double>::epsilon()) {
      radius = std::pow(p, std::ldexp(1.0, -(j + 1)));
      return true;
    }
  }
  return false;
}

// The Lyapunov certificate on a candidate W (however it was computed): fills c.stable and
// c.bound when it holds; true then.
bool lyapunov_certificate(const Mat& S, Mat W, StabilityCheck& c) {
  const long n = S.rows();
  const double eps = std::numeric_limits<double>::epsilon();
  W = 0.5 * (W + W.transpose()).eval();
  // The products by gemm (the small kernels or the BLAS): O(n^3), like the solve itself.
  Mat E = matmul(matmul(S, true, W, false), false, S, false) - W;
  E.diagonal().array() += 1.0;
  // Rounding of forming E, entrywise: |fl(S'WS) - S'WS| <= gamma |S'| |W| |S|.
  const Mat Sa = S.cwiseAbs();
  const double wn = W.norm();
  const double rounding = matmul(matmul(Sa, true, W.cwiseAbs(), false), false, Sa, false).norm() + wn;
  const double err = E.norm() + 16.0 * double(n + 1) * eps * rounding;
  Cholesky llt(W);
  if (!(err < 1.0) || !llt.ok() || !std::isfinite(wn)) return false;
  c.stable = true;
  c.bound = std::sqrt(std::max(0.0, 1.0 - (1.0 - err) / wn));  // lambda_max(W) <= ||W||_F
  return true;
}

// The radius and the worst eigenvalue; stable = false and bound = Inf until certified.
StabilityCheck from_eigenvalues(const Eigen::VectorXcd& ev) {
  StabilityCheck c;
  for (long i = 0; i < ev.size(); ++i)
    if (std::abs(ev(i)) >= c.radius) {
      c.radius = std::abs(ev(i));
      c.worst = ev(i);
    }
  c.stable = false;
  c.bound = INFINITY;
  return c;
}

}  // namespace

StabilityCheck check_stable(const Mat& S) {
  if (S.rows() == 0) return StabilityCheck();
  // W from Smith's doubling first: when it certifies, its powers bound the radius too, and
  // no eigenvalue problem is solved (the Schur form was half of this check at n = 14).
  // Otherwise the eigenvalues from the Schur form without its vectors (the verdict when
  // one has |lambda| >= 1), then the Stein solver's W. Either W is checked the same way, so
  // the verdict is as rigorous.
  StabilityCheck c;
  c.stable = false;
  Mat W;
  double powers = INFINITY;
  if (smith_lyapunov(S, W, powers) && lyapunov_certificate(S, W, c)) {
    c.radius = std::min(powers, c.bound);
    c.worst = NAN;  // not computed
    return c;
  }
  Mat T;
  if (!real_schur(S, T))
    throw Error(ErrorCode::kBreakdown, "stability check: the Schur form of the closed loop failed");
  c = from_eigenvalues(schur_eigenvalues(T));
  if (!(c.radius < 1.0)) return c;
  return check_stable(S, SteinSolver(S, /*allow_singular=*/true));
}

StabilityCheck check_stable(const Mat& S, const SteinSolver& stein, Mat* identity_solution) {
  const long n = S.rows();
  if (n == 0) return StabilityCheck();
  StabilityCheck c = from_eigenvalues(stein.eigenvalues());
  if (!(c.radius < 1.0) || !stein.solvable()) return c;
  // U'(-I)U = -I: the equation starts in the Schur basis; one change of basis back.
  Mat Y = stein.solve_symmetric_schur(-Mat::Identity(n, n));
  Mat W = stein.to_original(Y);
  if (identity_solution) *identity_solution = std::move(Y);
  lyapunov_certificate(S, std::move(W), c);
  return c;
}

}  // namespace mt
