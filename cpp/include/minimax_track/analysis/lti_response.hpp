// The N-step convolution of a discrete-time system and its adjoint: for
// x_{k+1} = A x_k + B u_k, y_k = C x_k + D u_k from x_0 = 0, y = L u with L the block lower
// triangular Toeplitz matrix of the Markov parameters D, C B, C A B, ... The adjoint L' y
// runs the same system backwards with (A', C', B', D'):
//
//   lam_N = 0,  (L' y)_k = D' y_k + B' lam_{k+1},  lam_k = A' lam_{k+1} + C' y_k.
//
// Together they apply L' L without forming it (N m x N m), for the worst finite-length input
// (the top eigenvector of L' L, by Lanczos in python/minimax_track/worst_case.py).
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// y = L u: u is N x m (row k = u_k), the result N x p (row k = y_k). Checked (Error naming
/// the argument): A n x n, B n x m, C p x n, D p x m, u with m columns, all finite.
/// N = 0 gives an empty 0 x p result.
Mat lti_response(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& u);

/// L' y: y is N x p, the result N x m. Same checks, y with p columns.
Mat lti_adjoint_response(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& y);

}  // namespace mt
