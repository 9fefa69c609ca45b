// Diagonal balancing of a square matrix (Osborne's iteration, as LAPACK's gebal without
// permutations): scales d, powers of two, with D^-1 A D having comparable off-diagonal row
// and column norms per state. Exact in floating point, and a similarity: transfer
// functions (D^-1 A D, D^-1 B, C D) are unchanged. Badly scaled systems (the quadrotor's
// loop: rotor speeds next to angles, ||A|| ~ 3e3 for a spectral radius of 1) otherwise
// give rank decisions relative to ||A|| and Stein certificates that rounding defeats.
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// The scales d (n), each within 1e+-290: D = diag(d). D^-1 A D can still overflow when A's
/// entries are extreme; callers check it. Preconditions: A square and finite.
Vec balancing_scales(const Mat& A);

/// D^-1 A D with D = diag(d), d = balancing_scales(A) (an exact similarity); A itself with d
/// all ones when D^-1 A D overflows (extreme entries), so that callers work on A as given.
/// Preconditions: A square and finite.
Mat balanced(const Mat& A, Vec& d);

/// The smaller of the 1-norm condition estimates (linalg.hpp's condition_estimate) of M and
/// of D^-1 M D, D = diag(balancing_scales(M)): whether M is singular to working precision
/// whatever the units of its states (singularity is a similarity invariant; balancing can
/// also raise the estimate by a small factor, hence the smaller). I - phi of a plant in states
/// 1e8 apart had 1e14 as given and 100 balanced, its eigenvalues 0.07 and more from 1; the
/// quadrotor's I + P M 3.3e6 and 7.4. Preconditions: M square and finite.
double balanced_condition_estimate(const Mat& M);

}  // namespace mt
