#include "minimax_track/linalg/stability.hpp"

#include <cmath>
#include <limits>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/stein.hpp"

namespace mt {

std::string StabilityCheck::describe() const {
  std::string s = "spectral radius " + fmt(radius);
  if (radius >= 1.0) return s + " >= 1 (eigenvalue " + fmt(worst) + ")";
  return s + " (eigenvalue " + fmt(worst) + ", 1 - |lambda| = " + fmt(1.0 - radius) +
         ") but no Lyapunov certificate: S'WS - W = -I is too ill-conditioned for its "
         "solution to prove stability, which rounding cannot then be told from";
}

StabilityCheck check_stable(const Mat& S) {
  if (S.rows() == 0) return StabilityCheck();
  return check_stable(S, SteinSolver(S, /*allow_singular=*/true));
}

StabilityCheck check_stable(const Mat& S, const SteinSolver& stein, Mat* identity_solution) {
  StabilityCheck c;
  const long n = S.rows();
  if (n == 0) return c;
  const double eps = std::numeric_limits<double>::epsilon();
  const Eigen::VectorXcd ev = stein.eigenvalues();
  for (long i = 0; i < n; ++i)
    if (std::abs(ev(i)) >= c.radius) {
      c.radius = std::abs(ev(i));
      c.worst = ev(i);
    }
  c.stable = false;
  c.bound = INFINITY;
  if (!(c.radius < 1.0) || !stein.solvable()) return c;
  // U'(-I)U = -I: the equation starts in the Schur basis; one change of basis back.
  Mat Y = stein.solve_schur(-Mat::Identity(n, n));
  Mat W = stein.to_original(Y);
  W = 0.5 * (W + W.transpose()).eval();
  if (identity_solution) *identity_solution = std::move(Y);
  // The products by gemm (the small kernels or the BLAS): O(n^3), like the solve itself.
  Mat E = matmul(matmul(S, true, W, false), false, S, false) - W;
  E.diagonal().array() += 1.0;
  // Rounding of forming E, entrywise: |fl(S'WS) - S'WS| <= gamma |S'| |W| |S|.
  const Mat Sa = S.cwiseAbs();
  const double wn = W.norm();
  const double rounding = matmul(matmul(Sa, true, W.cwiseAbs(), false), false, Sa, false).norm() + wn;
  const double err = E.norm() + 16.0 * double(n + 1) * eps * rounding;
  Eigen::LLT<Mat> llt(W);
  if (!(err < 1.0) || llt.info() != Eigen::Success || !std::isfinite(wn)) return c;
  c.stable = true;
  c.bound = std::sqrt(std::max(0.0, 1.0 - (1.0 - err) / wn));  // lambda_max(W) <= ||W||_F
  return c;
}

}  // namespace mt
