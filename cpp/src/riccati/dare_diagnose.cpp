#include "minimax_track/riccati/dare_diagnose.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/modes.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

namespace {

// What leaves the control DARE without a stabilising solution, in the modes of A (Q >= 0,
// R > 0 after the cross term is removed): an unreachable mode with |lambda| >= 1 - circle,
// or a mode within `circle` of the unit circle that Q does not see. Empty when none is found.
std::string diagnose_modes(const Mat& A, const Mat& B, const Mat& Q, double circle) {
  const Tolerances tol;
  std::string out;
  // On the balanced system Ab = D^-1 A D (exact, powers of 2), whose Schur form gives the
  // eigenvalues to its own norm's accuracy: of an A with entries 1e-100 .. 1e100 the
  // unbalanced one gave an eigenvalue of 1e46 for a spectral radius of 0.5, and named it
  // unreachable. Reachability is a similarity invariant: (Ab, D^-1 B) and (Ab', D Q D) have
  // the modes of (A, B) and (A', Q), with left null vectors D w and D^-1 w.
  const Vec d = balancing_scales(A);
  const Mat Ab = d.cwiseInverse().asDiagonal() * A * d.asDiagonal();
  const Mat Bb = d.cwiseInverse().asDiagonal() * B;
  const Mat Qb = d.asDiagonal() * Q * d.asDiagonal();
  // Each mode found is mapped back to A's states and kept only if its w also passes the test
  // in them: ||w^H M|| <= rtol max(1, ||Ab||) ||M|| for the unit w (M = B or Q). The balanced
  // coordinates give accurate eigenvectors, but a B of full rank can be graded there by D^-1
  // (entries 1e92 .. 1e161 from a B whose singular values are all near 1e115), so that a mode
  // along its small rows looks unreached; in A's states the same w meets B at 7 % of ||B||.
  // Naming a mode unreached is an InputError, so it must hold in both.
  const double rtol = tol.mode_rank * std::max(1.0, Ab.norm());
  auto back = [rtol](std::vector<Mode> modes, const Vec& scale, const Mat& M) {
    std::vector<Mode> kept;
    const double mn = M.size() ? frobenius_norm(M) : 0.0;
    const CMat unit = mn > 0.0 ? CMat((M / mn).cast<std::complex<double>>()) : CMat();
    for (Mode& md : modes) {
      md.vector = md.vector.cwiseProduct(scale);
      md.vector /= std::max(md.vector.stableNorm(), 1e-300);  // scales reach 1e150
      md.direction = md.vector.cwiseAbs();
      if (!(mn > 0.0) || (md.vector.adjoint() * unit).norm() <= rtol) kept.push_back(std::move(md));
    }
    return kept;
  };
  const SchurForm schur = schur_form(Ab);  // one for both tests
  auto unstab = back(unreachable_modes(Ab, schur, Bb, 1.0 - circle, tol.mode_rank), d.cwiseInverse(), B);
  if (!unstab.empty())
    out = "(A, B) is not stabilisable: " + std::to_string(unstab.size()) +
          " mode(s) with |lambda| >= 1 that B does not reach (" + describe_modes(unstab, {}) + ")";
  std::vector<Mode> blind;
  for (const Mode& md : back(unreachable_modes(Ab.transpose(), transposed(schur), Qb, 1.0 - circle,
                                               tol.mode_rank), d, Q))
    if (std::abs(std::abs(md.eigenvalue) - 1.0) <= circle) blind.push_back(md);
  if (!blind.empty())
    out += (out.empty() ? "" : "; ") + std::to_string(blind.size()) +
           " mode(s) on the unit circle that Q does not see (" + describe_modes(blind, {}) + ")";
  return out;
}

}  // namespace

std::string diagnose_problem(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S,
                             double circle) {
  const Tolerances tol;
  if (B.cols() == 0) return diagnose_modes(A, B, Q, circle);
  if (!(min_eig_relative(R) > tol.definite)) return "";
  Cholesky Rc(R);
  Mat Ad = S.size() ? Mat(A - B * Rc.solve_rhs_transposed(S)) : A;
  Mat Qd = S.size() ? Mat(Q - S * Rc.solve_rhs_transposed(S)) : Q;
  if (min_eig_relative(Qd) < -tol.definite) return "";
  return diagnose_modes(Ad, B, Qd, circle);
}

}  // namespace mt
