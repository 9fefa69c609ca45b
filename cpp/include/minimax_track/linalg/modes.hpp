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

/// The PBH tests of one A against several matrices, for A in any units. A is balanced
/// first, Ab = D^-1 A D (linalg/balance.hpp: powers of 2, exact), and Ab's complex Schur form
/// made once: its eigenvalues are accurate to ||Ab||, where an A graded over 1e+-50 gave
/// eigenvalues of 1e12-1e46 for a radius of 0.5 unbalanced. A mode found on the balanced
/// system is kept only if the test also holds in A's states (||w^H M|| <= rtol max(1,
/// ||Ab||) ||M||) for its w mapped back there or for the null vector found there directly
/// (w then a left eigenvector to that componentwise relative residual): D grades M too, and
/// a B of full rank graded by D^-1 left modes along its small rows looking unreached (46 of
/// 400 graded systems with a Gaussian B). A mode named is a claim about the caller's data,
/// so it must hold in both.
class ModeTests {
 public:
  /// Preconditions: A square and finite. Throws kBreakdown when the Schur form fails.
  explicit ModeTests(const Mat& A);
  /// Modes with |lambda| >= min_modulus that B (n x m) does not reach; directions and
  /// vectors are left null vectors in A's states.
  std::vector<Mode> unreachable(const Mat& B, double min_modulus, double rtol) const;
  /// Modes with |lambda| >= min_modulus that C (p x n) does not see: the unreachable modes
  /// of (A', C'), with right eigenvectors v (C v = 0) as directions.
  std::vector<Mode> unobservable(const Mat& C, double min_modulus, double rtol) const;

 private:
  // The modes found on the balanced system, mapped back (w = scale .* w_b) and kept when the
  // test holds in A's own states (At: A or A') for that w or for the null vector found there.
  std::vector<Mode> confirmed(std::vector<Mode> modes, const Mat& At, const Vec& scale,
                              const Mat& M, double tol) const;
  Vec d_;
  Mat A_, Ab_;
  SchurForm schur_;
};

/// "lambda = 1 along x0 x1; ..." for messages: each mode's eigenvalue and the (at most
/// four) states its direction weighs more than 0.1, named by `names` (x<i> past its end).
std::string describe_modes(const std::vector<Mode>& modes, const std::vector<std::string>& names);

}  // namespace mt
