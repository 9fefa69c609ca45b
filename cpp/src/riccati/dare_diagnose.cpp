#include "minimax_track/riccati/dare_diagnose.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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
  // On the balanced system, each mode confirmed in A's own states (linalg/modes.hpp).
  const ModeTests tests(A);
  const auto unstab = tests.unreachable(B, 1.0 - circle, tol.mode_rank);
  if (!unstab.empty())
    out = "(A, B) is not stabilisable: " + std::to_string(unstab.size()) +
          " mode(s) with |lambda| >= 1 that B does not reach (" + describe_modes(unstab, {}) + ")";
  std::vector<Mode> blind;
  for (const Mode& md : tests.unobservable(Q, 1.0 - circle, tol.mode_rank))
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
