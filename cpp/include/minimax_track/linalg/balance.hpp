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

}  // namespace mt
