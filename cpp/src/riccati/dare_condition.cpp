#include "minimax_track/riccati/dare_condition.hpp"

#include <cmath>
#include <limits>

#include "minimax_track/linalg/blas.hpp"

namespace mt {

namespace {
// Solves of the Stein operator in the estimate (as before: ~1e-3 relative change stops early).
constexpr int kPowerSteps = 2;
}  // namespace

double stein_inverse_norm(const SteinSolver& stein, long n, const Mat* identity_solution) {
  if (n == 0) return 0.0;
  // Power steps on Omega^-* Omega^-1 in the Schur basis (Frobenius norms are orthogonally
  // invariant, so no change of basis is needed): solve, adjoint, solve, ... ending on a
  // solve, each O(n^2) per column. The start is I / sqrt(n) (I in every basis): the
  // operator and its adjoint are positive (Omega^-1 C = sum_k Ac'^k C Ac^k), so their
  // dominant singular direction is semidefinite and I, inside that cone, has a component
  // along it (trace V > 0). The Lyapunov certificate's solution of T'YT - Y = -I is that
  // first solve up to sign and scale (norms and the next direction do not see the sign).
  const double scale = 1.0 / std::sqrt(double(n));
  Mat W = identity_solution ? Mat(*identity_solution * scale)
                            : stein.solve_symmetric_schur(Mat::Identity(n, n) * scale);
  double est = 0.0;
  for (int k = 0; k < kPowerSteps; ++k) {
    if (k > 0) W = stein.solve_symmetric_schur(W);  // every iterate is symmetric
    const double nw = W.norm();
    if (!(nw > 0.0) || !std::isfinite(nw)) return std::isfinite(nw) ? est : nw;
    const double prev = est;
    est = std::max(est, nw);  // ||Omega^-1 C|| with ||C|| = 1
    if (k + 1 == kPowerSteps || (k > 0 && est <= prev * (1.0 + 1e-3))) break;
    W = stein.solve_adjoint_symmetric_schur(W / nw);
    const double nc = W.norm();
    if (!(nc > 0.0) || !std::isfinite(nc)) break;
    W /= nc;
  }
  return est;
}

double dare_condition(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& X,
                      const DareEvaluation& ev, const SteinSolver& stein, const Mat* identity_solution) {
  // Norms without over- or underflow (Eigen's norm() squares: ||R|| = 1e200 came out Inf, and
  // an equation solved to full accuracy was reported with condition Inf); ||K||^2 ||R|| as
  // ||K|| (||K|| ||R||), which stays in range when K is small because R is large.
  const double nx = frobenius_norm(X);
  if (nx == 0.0) return 1.0;
  const double inv = stein_inverse_norm(stein, A.rows(), identity_solution);
  const double nk = ev.K.size() ? frobenius_norm(ev.K) : 0.0;
  const double xac = frobenius_norm(matmul(X, false, ev.Ac, false));
  const double data = frobenius_norm(Q) + nk * (nk * (R.size() ? frobenius_norm(R) : 0.0)) +
                      2.0 * xac * (frobenius_norm(A) + nk * (B.size() ? frobenius_norm(B) : 0.0));
  return std::max(1.0, inv * data / nx);
}

}  // namespace mt
