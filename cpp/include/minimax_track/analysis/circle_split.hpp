// A system split at the unit circle: its modes with |lambda| >= 1 - circle (the outer part)
// decoupled from the others (the stable part) by their real invariant subspaces,
//
//   C (zI - A)^-1 B = Co (zI - To)^-1 Bo + Cs (zI - Ts)^-1 Bs,
//
// so that a channel whose outer part vanishes is exactly the stable system (Ts, Bs, Cs).
// Used instead of reachability staircases (observed_part), whose rank decisions relative
// to ||A|| fail on badly scaled loops: on the quadrotor's closed loop (||A|| ~ 3e3, modes
// at 1 reached only to 1e-16) they kept an unreached mode at 1 or dropped reached stable
// directions, depending on the scaling. Here the one decision is whether a channel's
// outer transfer function vanishes, which is clear-cut when the outer modes are unreached
// or unobserved (their Markov parameters are rounding).
#pragma once

#include <string>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// Computed on the balanced system (linalg/balance.hpp); the parts are in coordinates of
/// their own, only their transfer functions are meaningful.
struct CircleSplit {
  Mat Ts, Bs, Cs;  ///< the stable part: ns states, every |lambda(Ts)| < 1 - circle
  Mat To, Bo, Co;  ///< the outer part: no states (none when A is stable)
  /// n x no: the outer modes' directions in the original coordinates (x = Qo x_o; a
  /// basis, orthonormal only when A needed no balancing).
  Mat Qo;
  /// p x m, 0 or 1: channel (i, j) of the outer part is nonzero (a Markov parameter
  /// Co_i To^k Bo_j, k < no, above rtol ||C_i|| ||B_j|| max(1, ||To||)^k).
  Eigen::MatrixXi seen;
};

/// Preconditions: A n x n, B n x m, C p x n, finite; circle in (0, 1), rtol in (0, 1e-2].
/// Throws Error(kBreakdown) when the Schur form fails or the two invariant subspaces are
/// too close to separate (condition of [Qo, Qs] above 1e12), Error(kNotVerified) when a
/// computed subspace fails its invariance check ||A Q - Q Q'A Q|| <= 1e-8 ||A||.
CircleSplit split_at_circle(const Mat& A, const Mat& B, const Mat& C, double circle,
                            double rtol);

/// "lambda = 1 along u v; ..." for channel (i, j) of a split: the outer modes it reaches
/// and sees (relative threshold rtol; all outer modes when the outer part is too close to
/// defective for left eigenvectors), their directions named by `names`.
std::string describe_seen_modes(const CircleSplit& split, long i, long j, double rtol,
                                const std::vector<std::string>& names);

}  // namespace mt
