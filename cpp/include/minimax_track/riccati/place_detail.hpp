// Internals of place() (riccati/place*.cpp), not part of the API: the pole checks, the
// KNV0 iteration on the eigenvector matrix and the helpers they share.
#pragma once

#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/place.hpp"

namespace mt {
namespace place_detail {

using cd = std::complex<double>;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Relative tolerance for "the same pole" and "the conjugate partner": it absorbs the
// roundoff of the caller's own arithmetic (e.g. exp(s dt) of a pair), nothing more.
constexpr double kPoleTol = 1e3 * kEps;

inline std::string fmtc(cd z) {
  if (z.imag() == 0.0) return fmt(z.real());
  return fmt(z.real()) + (z.imag() < 0 ? "-" : "+") + fmt(std::abs(z.imag())) + "i";
}

inline double norm2(const Mat& M) {
  if (M.size() == 0) return 0.0;
  return singular_values(M)(0);
}

inline bool lex_less(cd a, cd b) {
  return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
}

// One column (real pole) or a pair of columns (conjugate pair) of X and its space S_j.
struct Column {
  long j = 0;       // first column in X_r
  bool pair = false;
  cd lambda;        // the pole of x = X_r(:, j) (+ i X_r(:, j+1) for a pair)
  Mat Nr;           // orthonormal basis of S_j (real pole)
  CMat Nc;          // orthonormal basis of S_j (complex pole)
  long dim() const { return pair ? Nc.cols() : Nr.cols(); }
};

/// Real poles ascending, then conjugate pairs (negative imaginary part first, exact
/// conjugates). Throws unless finite, closed under conjugation and of multiplicity <= m.
CVec order_poles(const CVec& poles, long m);

/// Throws kAssumption unless every uncontrollable eigenvalue of (A, B) (controllability
/// staircase) is among the poles.
void check_controllable(const Mat& A, const Mat& B, const CVec& poles, double rank_tol);

/// The columns of X (one per real pole, one per conjugate pair) with their spaces S_j
/// (B = [U0 U1] [Z; 0]), and a nonsingular starting X_r in Xr.
std::vector<Column> initial_columns(const Mat& A, const Mat& U1, const CVec& p, long m,
                                    double rank_tol, Mat& Xr);

/// KNV0 sweeps; returns the number done and the last relative change of |det X_r|.
int knv0_sweeps(std::vector<Column>& cols, Mat& Xr, const PlaceOptions& opt, double* change);

}  // namespace place_detail
}  // namespace mt
