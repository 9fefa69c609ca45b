// Discrete algebraic Riccati equations, verified.
//
// The structure-preserving doubling algorithm (SDA; Chu, Fan, Lin, Linear Algebra Appl.
// 396, 2005) solves
//
//     X = A' X (I + G X)^-1 A + H,      G, H symmetric,
//
// which with G = B R^-1 B' is the control DARE X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q (R may
// be indefinite: the minimax MDARE of the paper). Each doubling squares the number of
// Riccati steps represented, so convergence is quadratic when a stabilising solution exists.
//
// solve_dare (control form) adds what doubling cannot do alone: a Schur method on the
// extended pencil when doubling breaks down or R is singular or badly conditioned
// (dare_schur.hpp), a Newton refinement step (dare_control.hpp), a stability test with a
// margin that rounding cannot fake (stability.hpp) and the equation's condition number
// (dare_condition.hpp). A result is returned only when verified; otherwise mt::Error says
// why, naming the modes that leave no stabilising solution when it can find them.
#pragma once

#include <string>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/linalg.hpp"

namespace mt {

enum class DareMethod {
  kAuto,      ///< doubling when R is well conditioned, the Schur method otherwise or on failure
  kDoubling,  ///< doubling only
  kSchur,     ///< the extended-pencil Schur method only
};

struct DareOptions {
  int max_iter = 60;             ///< doubling cap (2^60 Riccati steps); at most kMaxDoublings
  double tol = 1e-13;            ///< stop when ||H_{k+1} - H_k||_F <= tol ||H_{k+1}||_F
  double residual_tol = 1e-8;    ///< accept X only when its relative residual is below this
  double breakdown_cond = 1e15;  ///< cond(I + G_k H_k) above this is a breakdown (singular to working precision)
  bool require_stabilizing = true;  ///< also require rho(closed loop) < 1 with a rounding margin
  DareMethod method = DareMethod::kAuto;
  bool estimate_condition = true;   ///< solve_dare: estimate the relative condition number
  /// Doubling stops early (kNoConvergence, "stopped early") once it has run this many
  /// doublings and ||A_k||_F has stayed at or above ||A_0||_F / 2 for the last kStallWindow
  /// (half: a unit-circle mode keeps the norm only up to rounding):
  /// A_k = (I + G_k X) S^(2^k) falls towards 0 when a stabilising X exists, and it did by
  /// the ninth doubling in every converging trial measured. 0 (the default): never. A
  /// heuristic, so only for callers that can re-check the stopped solve (the gamma search).
  int stall_doublings = 0;
};

/// Doublings over which ||A_k|| must stay up for DareOptions::stall_doublings to stop.
constexpr int kStallWindow = 5;

/// What solve_dare_sda throws when DareOptions::stall_doublings stopped the doubling: a
/// kNoConvergence Error, told apart from the cap (a solve that reached the cap would reach
/// it again without the early stop, so re-checking it is pointless).
class DoublingStalled : public Error {
 public:
  using Error::Error;
};

/// Largest accepted DareOptions::max_iter (2^200 Riccati steps is beyond any use).
constexpr int kMaxDoublings = 200;

/// Throws kInvalidOption unless every option is finite and in range.
void validate(const DareOptions& opt);

struct DareResult {
  Mat X;                       ///< the verified solution
  int iterations = 0;          ///< doublings used (0 for the Schur method)
  double residual = 0.0;       ///< relative residual (control form for solve_dare)
  double condition = 0.0;      ///< relative condition number of the equation (0: not estimated);
                               ///< about condition * 1e-16 of X's relative accuracy is lost
  double breakdown_condition = 0.0;  ///< largest condition estimate of I + G_k H_k met by doubling
  double closed_loop_radius = 0.0;   ///< rho(closed loop), or an upper bound below 1 on it
                                     ///< read off the doubling iterates (no eigenvalue problem)
  bool stabilizing = false;    ///< closed loop stable with a margin that rounding cannot fake
  std::string method;          ///< "doubling" or "schur"
  int refinement_steps = 0;    ///< Newton steps accepted after the method
  std::string fallback_reason; ///< why the first method was not used ("" when it was)
  /// solve_dare only: the gain K = (R + B'XB)^-1 (B'XA + S') whose closed loop A - B K was
  /// verified, and that loop's eigenvalues when its Schur form was computed for the
  /// certificate or the condition estimate (else empty): lqr.hpp's dare_and_gain returns
  /// them instead of solving and decomposing again.
  Mat gain;
  Eigen::VectorXcd closed_loop_eigenvalues;
};

/// One doubling sequence, exposed so that callers can stop on their own criterion
/// (the limiting Kalman gain stops on the gain, not on the covariance: ERRATA N2).
class SdaIteration {
 public:
  /// Preconditions: A square n x n with n >= 1, G and H symmetric n x n, all finite.
  SdaIteration(const Mat& A, const Mat& G, const Mat& H);
  /// One doubling; returns the 1-norm condition estimate of I + G_k H_k.
  /// Throws kBreakdown when it exceeds breakdown_cond or a result is not finite.
  double step(double breakdown_cond);
  const Mat& A() const { return A_; }
  const Mat& G() const { return G_; }
  const Mat& H() const { return H_; }  ///< converges to X
  /// Upper bound on the spectral radius of the closed loop (I + G X)^-1 A from the current
  /// iterates after `doublings` steps; Inf when it proves nothing. The bound is used only
  /// when ||(I + G_k X)^-1 A_k|| <= 1/2 and ||G_k|| ||X|| is moderate, so that no rounding of
  /// a unit-modulus mode can fake it.
  double stability_bound(int doublings) const;

 private:
  Mat A_, G_, H_, W_, rhs_, sol_, t1_, t2_;
  LuFactor lu_;
};

/// Solves X = A'X(I + G X)^-1 A + H by doubling and verifies the result (residual; with
/// require_stabilizing, closed-loop stability with a rounding margin).
/// Preconditions: A n x n with n >= 1; G, H symmetric n x n; all finite (checked).
/// Throws kNoConvergence at the cap (DoublingStalled when stall_doublings stopped it),
/// kBreakdown on a singular I + G H, kNotVerified
/// when the residual or the stability check fails.
DareResult solve_dare_sda(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt = {});

/// solve_dare_sda, and on its breakdown (kBreakdown) the same on the balanced equation
/// (riccati/dare_balance.hpp's sda_balancing_scales: A_b = D^-1 A D, G_b = D^-1 G D^-1,
/// H_b = D H D), whose I + G_k H_k can be far better conditioned: a plant in states 1e8
/// apart had 2e16 as given. `scales` is then d (D = diag(d)) and the result is the balanced
/// equation's (X_b; X = D^-1 X_b D^-1), else empty. Throws as solve_dare_sda, the balanced
/// attempt's reason appended.
DareResult solve_dare_sda_rescaled(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt,
                                   Vec& scales);

/// Relative residual of X in X = A'X(I + G X)^-1 A + H.
double dare_residual(const Mat& A, const Mat& G, const Mat& H, const Mat& X);

/// Control-form DARE X = A'XA - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q.
/// Preconditions (checked): A n x n with n >= 1, B n x m (m >= 0), Q n x n symmetric, R m x m
/// symmetric (singular or indefinite allowed), S n x m or empty, all finite. Throws
/// mt::Error: kAssumption when (A, B) is not stabilisable or Q misses a unit-circle mode
/// (the modes are named), kNoSolution when no stabilising solution exists for another reason.
DareResult solve_dare(const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
                      const Mat& S = Mat(), const DareOptions& opt = {});

}  // namespace mt
