// Discrete algebraic Riccati equation by the structure-preserving doubling algorithm
// (SDA; Chu, Fan, Lin, Linear Algebra Appl. 396, 2005):
//
//     X = A' X (I + G X)^-1 A + H,      G, H symmetric.
//
// With G = B R^-1 B' this is the control DARE X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q,
// and R may be indefinite (the minimax MDARE of the paper, G = M built blockwise).
// Each doubling squares the number of Riccati steps represented, so convergence is
// quadratic when a stabilising solution exists.
#pragma once

#include "minimax_track/linalg.hpp"

namespace mt {

struct DareOptions {
  int max_iter = 60;             ///< doubling cap (2^60 Riccati steps)
  double tol = 1e-13;            ///< stop when ||H_{k+1} - H_k||_F <= tol ||H_{k+1}||_F
  double residual_tol = 1e-8;    ///< accept X only when its relative residual is below this
  double breakdown_cond = 1e15;  ///< cond(I + G_k H_k) above this is a breakdown (singular to working precision)
  bool require_stabilizing = true;  ///< also require rho((I + G X)^-1 A) < 1
};

struct DareResult {
  Mat X;                       ///< the verified solution
  int iterations = 0;          ///< doublings used
  double residual = 0.0;       ///< ||X - A'X(I+GX)^-1 A - H||_F / (||H||_F + ||A'X(I+GX)^-1 A||_F)
  double condition = 0.0;      ///< breakdown figure: largest condition estimate of I + G_k H_k met
                               ///< (pivot ratio; the 1-norm estimate when pivots exceed 1e8)
  double closed_loop_radius = 0.0;  ///< rho((I + G X)^-1 A), or an upper bound below 1 on it
                                    ///< read off the doubling iterates (no eigenvalue problem)
};

/// One doubling sequence, exposed so that callers can stop on their own criterion
/// (the limiting Kalman gain stops on the gain, not on the covariance: ERRATA N2).
class SdaIteration {
 public:
  /// Preconditions: A square n x n, G and H symmetric n x n, all finite.
  SdaIteration(const Mat& A, const Mat& G, const Mat& H);
  /// One doubling; returns the 1-norm condition estimate of I + G_k H_k.
  /// Throws kBreakdown when it exceeds breakdown_cond or a result is not finite.
  double step(double breakdown_cond);
  const Mat& A() const { return A_; }
  const Mat& G() const { return G_; }
  const Mat& H() const { return H_; }  ///< converges to X
  /// Upper bound on the spectral radius of the closed loop (I + G X)^-1 A from the current
  /// iterates after `doublings` steps (Inf when it proves nothing).
  double stability_bound(int doublings) const;

 private:
  Mat A_, G_, H_, W_, rhs_, sol_, t1_, t2_;
  Eigen::PartialPivLU<Mat> lu_;
};

/// Solves X = A'X(I + G X)^-1 A + H by doubling and verifies the result.
/// Preconditions: A n x n; G, H symmetric n x n; all finite (checked).
/// Throws kNoConvergence at the cap, kBreakdown on a singular I + G H, kNotVerified
/// when the residual or the closed-loop stability check fails.
DareResult solve_dare_sda(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt = {});

/// Relative residual of X in X = A'X(I + G X)^-1 A + H.
double dare_residual(const Mat& A, const Mat& G, const Mat& H, const Mat& X);

/// Control-form DARE X = A'XA - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q.
/// Preconditions: A n x n, B n x m, Q n x n symmetric, R m x m symmetric invertible
/// (indefinite allowed), S n x m or empty. Checked; throws mt::Error.
DareResult solve_dare(const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
                      const Mat& S = Mat(), const DareOptions& opt = {});

}  // namespace mt
