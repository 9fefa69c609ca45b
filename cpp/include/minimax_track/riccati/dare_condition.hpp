// Relative condition number of the DARE (first order, as SLICOT SB02SD estimates it): with
// the closed loop Ac = A - B K and the Stein operator Omega(W) = W - Ac' W Ac, a perturbation
// of the data moves X by
//
//     Omega(dX) = dQ + K' dR K + dA' X Ac + Ac' X dA - Ac' X dB K - K' dB' X Ac,
//
// so ||dX|| / ||X|| <= cond * max relative data error with
//
//     cond = ||Omega^-1|| (||Q|| + ||K||^2 ||R|| + 2 ||X Ac|| (||A|| + ||K|| ||B||)) / ||X||.
//
// ||Omega^-1|| = 1 / sep(Ac', Ac) is estimated by a few power steps with Omega^-1 and its
// adjoint (Frobenius norms). About cond * eps is the relative accuracy any backward-stable
// solver can promise.
#pragma once

#include "minimax_track/riccati/dare_control.hpp"
#include "minimax_track/riccati/stein.hpp"

namespace mt {

/// ||Omega^-1|| for the closed loop factored in `stein` (lower bound, usually within 2x).
/// identity_solution: Y with T'YT - Y = -I in stein's Schur basis when the caller has it
/// (check_stable's), which saves the first of the three solves.
double stein_inverse_norm(const SteinSolver& stein, long n, const Mat* identity_solution = nullptr);

/// The relative condition number above. Preconditions: ev = evaluate_dare(A, B, Q, R, S, X)
/// with a stable ev.Ac factored in `stein`.
double dare_condition(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& X,
                      const DareEvaluation& ev, const SteinSolver& stein,
                      const Mat* identity_solution = nullptr);

}  // namespace mt
