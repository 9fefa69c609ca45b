// Eigen's dense eigenvalue and singular value decompositions behind plain functions, so that
// each is compiled once (decompositions.cpp) instead of in every file that uses it: GCC
// instantiates a decomposition in each translation unit, at 6-11 s of compile CPU apiece at
// -O3 (measured: EigenSolver 11 s, JacobiSVD 7 s, SelfAdjointEigenSolver 6 s; issue 13).
// The results are Eigen's, bit for bit, except eigenvalues() (francis_schur.hpp's).
//
// Every eigenvalue function throws Error kNoConvergence when the QR iteration does not
// converge, naming `what` (the caller's matrix) and its size; every one needs finite input
// (the callers check it). Singular values always converge (one-sided Jacobi).
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// Eigenvalues of the real square A (the diagonal of francis_schur's Schur form up to its
/// size limit, else or on its failure Eigen's EigenSolver); a complex pair is adjacent, in
/// no particular order otherwise.
CVec eigenvalues(const Mat& A, const char* what);

/// Eigenvalues and eigenvectors of a real square matrix: A V = V diag(values), the columns
/// of V of unit 2-norm.
struct EigenPairs {
  CVec values;
  CMat vectors;
};
EigenPairs eigen_pairs(const Mat& A, const char* what);

/// Eigenvalues of a symmetric (Hermitian) matrix, ascending, with orthonormal eigenvectors
/// when asked for (else `vectors` is empty). Only the lower triangle is read.
struct SymmetricEigen {
  Vec values;
  Mat vectors;
};
struct HermitianEigen {
  Vec values;
  CMat vectors;
};
SymmetricEigen symmetric_eigen(const Mat& S, bool vectors, const char* what);
HermitianEigen hermitian_eigen(const CMat& H, bool vectors, const char* what);

/// The same for the symmetric tridiagonal matrix with diagonal `diag` (k) and sub-diagonal
/// `sub` (k - 1).
SymmetricEigen tridiagonal_eigen(const Vec& diag, const Vec& sub, bool vectors,
                                 const char* what);

/// A = U diag(values) V^H, values descending. `options` are Eigen's ComputeThinU,
/// ComputeFullU, ComputeThinV, ComputeFullV (or 0 for the values only); U, V are empty
/// when not asked for. An Eigen expression must be evaluated to Mat or CMat first (it
/// converts to both, so the call would be ambiguous).
struct Svd {
  Vec values;
  Mat U, V;
};
struct ComplexSvd {
  Vec values;
  CMat U, V;
};
Svd svd(const Mat& A, int options);
ComplexSvd svd(const CMat& A, int options);

/// Singular values of a complex matrix, largest first.
Vec singular_values(const CMat& A);

/// Eigen's real Schur form S = U T U' (T quasi-triangular); false when the QR iteration did
/// not converge. Callers use blas.hpp's real_schur, which calls LAPACK instead for large
/// matrices; this is its fallback (here, so that EigenSolver and the Schur form share one
/// compiled RealSchur).
bool eigen_real_schur(const Mat& S, Mat& T, Mat& U);
bool eigen_real_schur(const Mat& S, Mat& T);  // T alone (no U accumulated)
/// The complex Schur form S = Uc Tc U^H from a real one S = U T U' (as real_schur gives):
/// each 2 x 2 block of T is made triangular by one complex rotation, O(n) per block (a
/// real QR iteration costs about a quarter of a complex one). Tc is exactly upper triangular.
/// Preconditions: T quasi-triangular (nothing below its first subdiagonal), U square.
void complex_from_real_schur(const Mat& T, const Mat& U, CMat& Tc, CMat& Uc);
/// Eigen's QZ: the generalized eigenvalues alpha_i / beta_i of the pencil (F, E); false when
/// the iteration did not converge (with retry: nor on two equivalent pencils, see blas.hpp's
/// generalized_eigenvalues, whose fallback this is).
bool eigen_generalized_eigenvalues(const Mat& F, const Mat& E, CVec& alpha, Vec& beta,
                                   bool retry = false);

}  // namespace mt
