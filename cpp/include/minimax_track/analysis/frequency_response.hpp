// The frequency response G(e^{jw}) = C (e^{jw} I - A)^-1 B + D of a discrete-time system,
// evaluated cheaply at many frequencies: A is reduced once to real Schur form A = U T U'
// (T quasi-triangular), so that each frequency costs one back substitution (O(n^2 m), with
// a 2 x 2 complex solve per complex pair) instead of an LU factorisation (O(n^3)).
#pragma once

#include <Eigen/Dense>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

class FrequencyResponse {
 public:
  /// Preconditions: A n x n, B n x m, C p x n, D p x m, all finite (checked by callers).
  FrequencyResponse(const Mat& A, const Mat& B, const Mat& C, const Mat& D);
  /// The same from a real Schur form A = U T U' that the caller already has (real_schur's).
  static FrequencyResponse from_schur(const Mat& T, const Mat& U, const Mat& B, const Mat& C,
                                      const Mat& D);

  /// G(e^{jw}), p x m; w in rad/sample. Undefined (Inf) where e^{jw} is an eigenvalue of A.
  CMat at(double w) const;

  /// sigma_max(G(e^{jw})); with u / y: the right (input) and left (output) unit singular
  /// vectors that belong to it. +Inf (and zero vectors) where e^{jw} is a pole.
  double sigma_max(double w, CVec* u = nullptr, CVec* y = nullptr) const;

  /// sigma_max(G(e^{jw})) when it exceeds `level`, else a value <= level: for searches that
  /// only need the frequencies above their current best. Below the level, the Hermitian
  /// eigenproblem is skipped when |G|_F or a Cholesky factor of level^2 I - G^H G shows it.
  double sigma_max_above(double w, double level) const;

  /// The eigenvalues of A (from its Schur form).
  CVec poles() const { return poles_; }

 private:
  FrequencyResponse() = default;
  void set_factors(const Mat& T, const Mat& U, const Mat& B, const Mat& C, const Mat& D);
  // sigma_max; when level >= 0 and it is not above level, possibly a bound <= level instead.
  double largest_singular_value(double w, double level, CVec* u, CVec* y) const;

  // T = U' A U (quasi-triangular), Bt = U' B, Ct = C U: real, so that the loops do real
  // arithmetic on real-times-complex products (half the work of complex Schur factors).
  // Row-major T and Bt: the back substitution of (zI - T) X = Bt reads row i of T and the
  // rows below i of X contiguously; column-major Ct: G = D + Ct X adds Ct's column k times
  // row k of X.
  RowMat T_, Bt_;
  Mat Ct_, D_;
  CVec poles_;
};

/// Checks that (A, B, C, D) is a state-space quadruple: A n x n, B n x m, C p x n, D p x m,
/// all finite. Throws Error kShape or kNotFinite naming the matrix.
void check_system(const Mat& A, const Mat& B, const Mat& C, const Mat& D);

/// sigma_max(G(e^{jw})) at each frequency of w (rad/sample): a singular-value plot.
/// Preconditions (checked): as check_system, and w finite.
Vec sigma_max_response(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Vec& w);

}  // namespace mt
