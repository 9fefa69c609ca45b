// PBH (Popov-Belevitch-Hautus) tests for the modes of A that an input matrix does not
// reach: stabilisability of (A, B), detectability of (A, C) (= reachability of (A', C')),
// and which modes a noise covariance does not excite.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

struct Mode {
  std::complex<double> eigenvalue;  ///< one of a conjugate pair (imaginary part >= 0)
  Vec direction;  ///< |entries| of a unit left null vector w: w^H [lambda I - A, B] = 0
  CVec vector;    ///< that w itself (unit 2-norm), for tests of w^H B in other coordinates
};

/// Modes of A with |lambda| >= min_modulus that B does not reach, tested on one complex Schur
/// form with those modes moved to its trailing block (O(n^3) once; O(k^3) per mode for k
/// tested eigenvalues). The test is done at the mean of each eigenvalue cluster (a Jordan block of size k spreads its eigenvalue by
/// about eps^(1/k), the mean is accurate), with rank tolerance rtol relative to
/// max(1, ||A||). B is scaled by its norm first (only its range matters). A null B
/// (no columns or zero) reaches nothing.
std::vector<Mode> unreachable_modes(const Mat& A, const Mat& B, double min_modulus,
                                    double rtol = 1e-8);

/// A complex Schur form A = U T U^H (T upper triangular, U unitary), for several tests on
/// A and A' from one decomposition (empty for an empty A). Throws kBreakdown when the QR
/// iteration fails.
struct SchurForm {
  CMat T, U;
};
SchurForm schur_form(const Mat& A);

/// The Schur form of A' from A's in O(n^2): A' = conj(U) T' U^T = (conj(U) J)(J T' J)(J U^T)
/// with J the reversal permutation, and J T' J is upper triangular.
SchurForm transposed(const SchurForm& s);

/// unreachable_modes on a given Schur form `schur` of A (A itself sets the rank tolerance).
std::vector<Mode> unreachable_modes(const Mat& A, const SchurForm& schur, const Mat& B,
                                    double min_modulus, double rtol = 1e-8);

/// "lambda = 1 along x0 x1; ..." for messages: each mode's eigenvalue and the (at most
/// four) states its direction weighs more than 0.1, named by `names` (x<i> past its end).
std::string describe_modes(const std::vector<Mode>& modes, const std::vector<std::string>& names);

}  // namespace mt
