// Discrete-time LQR, with python-control's conventions: dlqr(A, B, Q, R) -> K, S, E; and the
// gain of a Riccati solution, as control.dare returns it: dare(A, B, Q, R, S) -> X, L, G.
#pragma once

#include "minimax_track/riccati/dare.hpp"

namespace mt {

struct LqrResult {
  Mat K;                  ///< gain, u = -K x (control.dare's G)
  Mat S;                  ///< DARE solution (control.dare's X)
  Eigen::VectorXcd E;     ///< closed-loop eigenvalues eig(A - B K) (control.dare's L)
  DareResult dare;        ///< solver figures (iterations, residual, condition)
};

/// The gain K = (R + B'XB)^-1 (B'XA + S') of a stabilising solution X and eig(A - B K), with
/// S = X (res.dare is left empty). Checked: K finite and A - B K of spectral radius < 1, so that rounding
/// in K cannot undo the stability certified for X (kNotVerified otherwise, with the radius
/// and the condition of R + B'XB).
/// Preconditions: A n x n, B n x m, R m x m, S n x m or empty, X n x n, all finite.
LqrResult riccati_gain(const Mat& A, const Mat& B, const Mat& R, const Mat& S, const Mat& X);

/// solve_dare (dare.hpp) followed by riccati_gain: the stabilising solution of the control
/// DARE with weights Q, R, S (no definiteness required of Q, R, only of the equation's
/// solvability), its gain and closed-loop eigenvalues. Throws mt::Error.
LqrResult dare_and_gain(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S,
                        const DareOptions& opt = {});

/// Minimises sum x'Qx + u'Ru + 2x'Nu for x+ = Ax + Bu.
/// Preconditions (checked): A n x n, B n x m, Q symmetric psd n x n, R symmetric pd m x m,
/// N n x m or empty with Q - N R^-1 N' psd. Throws mt::Error.
LqrResult dlqr(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& N = Mat(),
               const DareOptions& opt = {});

}  // namespace mt
