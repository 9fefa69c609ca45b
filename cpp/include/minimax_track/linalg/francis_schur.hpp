// The real Schur form of a small matrix by the Francis double-shift QR iteration, written
// for the core's sizes (n of a few to a few dozen).
//
// Eigen's RealSchur applies its 3 x 3 reflectors through generic block expressions, and
// LAPACK's dgees calls the BLAS for every reflector of its Hessenberg reduction: at n = 14
// both took ~21 us, a quarter of a verified Riccati solve (issue 14). Here the reduction and
// the sweeps are plain loops over columns (contiguous, so the compiler vectorises the
// column updates), following the classical algorithm (Golub and Van Loan, Alg. 7.4.2 and
// 7.5.2, with LAPACK dlahqr's deflation test, exceptional shifts and 2 x 2 standardisation).
//
// The result is what LAPACK's dgees returns: S = U T U', U orthogonal, T upper
// quasi-triangular with each 2 x 2 diagonal block standardised (equal diagonal entries and
// off-diagonal entries of opposite signs: a complex pair), so every nonzero T(i+1, i) marks
// a complex pair. It is not Eigen's bit for bit (another rounding path), and callers do not
// depend on which QR iteration produced the form.
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// The largest size for which it is the core's Schur form (blas.hpp's real_schur,
/// decompositions.hpp's eigenvalues): its loops beat Eigen's RealSchur and LAPACK's dgees up
/// to there (2.0x / 2.1x at n = 14, 1.6x / 1.7x at n = 100, about even at 150-200, half
/// LAPACK's speed at n = 400, where dgees' blocked multishift sweeps win).
constexpr long kFrancisMaxSize = 128;

/// S = U T U' as above; U is accumulated only when `U` is given. Returns false (T, U then
/// unspecified) when S has a NaN or Inf entry, when the iteration has not converged after
/// 30 max(10, n) sweeps without a deflation (LAPACK's cap), or when T overflows (entries near
/// the largest double), so that the caller can fall back to another QR iteration or report
/// the failure. Preconditions: S square.
bool francis_schur(const Mat& S, Mat& T, Mat* U);

/// The eigenvalues of a real Schur form T (this one's, LAPACK's or Eigen's): its 1 x 1
/// diagonal blocks, and the pair of each 2 x 2 block (where T(i+1, i) != 0).
/// Preconditions: T quasi-triangular.
CVec schur_eigenvalues(const Mat& T);

}  // namespace mt
