// l-infinity (peak-to-peak) bounds of a discrete-time system x+ = A x + B u, y = C x + D u,
// as used by the paper's Theorems 1 and 2:
//
// * decay_bound: a verified ||A^k||_2 <= K R^k for all k >= 0 (the paper's K, R_sigma in
//   (21) and (23)), from the Stein equation (A/R)' W (A/R) - W = -I: then
//   (A/R)' W (A/R) <= W, so ||A^k x||_W <= R^k ||x||_W and K = sqrt(lambda_max(W) / lambda_min(W)).
// * peak_gain: the l1 norms of the impulse responses of the scalar channels,
//   g_ij = |D_ij| + sum_{k>=0} |C_i A^k B_j|, which are the exact l-infinity-induced gains
//   sup |y_i| / sup |u_j| (attained by u_j(k) = sign of the impulse response, reversed), so
//   |y_i| <= sum_j g_ij max_k |u_j(k)|. Summed until a verified tail bound is below tol.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

struct DecayBound {
  double K = 1.0;       ///< ||A^k||_2 <= K R^k for every k >= 0
  double R = 0.0;       ///< R_sigma in (rho(A), 1)
  double radius = 0.0;  ///< rho(A), the spectral radius (computed eigenvalues)
  /// n x n, W >= I: (A/R)' W (A/R) - W = -I (verified residual), so ||A^k x||_W <= R^k ||x||_W.
  Mat W;
};

/// The decay bound of a stable A at R_sigma, or (nullopt) at the R_sigma that minimises
/// K / (1 - R) over the grid R = rho + (1 - rho) t, t = 0.05, 0.10, ..., 0.95: that factor
/// multiplies every term of the paper's state bound (21) and most of (23), so the default
/// makes (21) smallest over the grid. This K (not the best constant: 1 / sqrt(1 - rho^2 /
/// R^2) for a normal A) grows without bound as R -> rho, where W = sum_k (S')^k S^k
/// diverges, and 1 / (1 - R) as R -> 1, so the minimum is inside. In A's own coordinates
/// (the paper's 2-norm; no balancing).
/// Errors: kShape / kNotFinite (A), kAssumption when rho(A) >= 1 or R_sigma <= rho(A),
/// kInvalidOption when R_sigma is not in (0, 1), kNotVerified when W fails its residual or
/// positivity check (only at the given R; grid points that fail are skipped).
DecayBound decay_bound(const Mat& A, std::optional<double> R_sigma = std::nullopt);

/// The verified decay bounds of a stable A at the grid points above (those whose W passes
/// its checks; empty when none does). Preconditions: A square, finite, rho(A) < 1.
std::vector<DecayBound> decay_bound_grid(const Mat& A);

struct PeakGainOptions {
  /// Relative accuracy: every entry stops when its verified tail bound (upper - lower) is
  /// at most rtol times its partial sum, in [1e-14, 1e-2] (see peak_gain for the floor).
  double rtol = 1e-9;
  long max_steps = 1000000;  ///< cap on the number of impulse-response terms, in [1, 1e9]
  /// A channel sees a mode on or outside the unit circle when a Markov parameter of its
  /// outer part exceeds rank_tol times its scale (split_at_circle's rtol).
  double rank_tol = 1e-8;
  std::vector<std::string> state_names;  ///< for messages (x<i> where absent)
  Tolerances tol;  ///< tol.circle: |lambda| >= 1 - tol.circle counts as on or outside the circle
};

/// Throws Error(kInvalidOption) unless every option is finite and in range.
void validate(const PeakGainOptions& options);

struct UnboundedChannel {
  long output = 0, input = 0;  ///< the channel C_i <- B_j
  std::string modes;           ///< the modes on or outside the circle it sees (describe_seen_modes)
};

struct PeakGain {
  /// p x m: lower <= g_ij <= upper (partial sum, and partial sum + verified tail bound);
  /// +Inf for a channel that sees a mode on or outside the unit circle.
  Mat lower, upper;
  Vec row_lower, row_upper;  ///< p: sum_j of the above, the gain of output i from the vector inf-norm
  long steps = 0;            ///< N: impulse-response terms summed
  double radius = 0.0;       ///< spectral radius of the system summed (the stable part)
  std::vector<UnboundedChannel> unbounded;  ///< the +Inf entries and why
};

/// The l1 gains of (A, B, C, D) (see the top of the file), computed on the balanced system
/// (linalg/balance.hpp, a similarity). A stable A (spectral radius below 1 - tol.circle):
/// X_k = A^k B (n x m) is propagated once and C X_k
/// serves every channel; the tail after N terms is bounded, for every (R, W) of the
/// decay_bound grid, by ||C_i||_{W^-1} ||X_N e_j||_W / (1 - R) (tighter than
/// ||C_i|| ||B_j|| K R^N / (1 - R), as verified). An entry is done when that bound is at
/// most rtol times its partial sum, or at most 1e-13 times its a-priori bound (N = 0): below
/// that the sum is rounding (a channel the output does not see, computed as ~1e-17 terms).
/// Otherwise A is split at the circle (split_at_circle): a channel whose outer part
/// vanishes (its unit-circle and unstable modes unreached or unobserved) is summed on the
/// stable part, the others have an infinite gain (listed in `unbounded`).
/// Errors: kShape / kNotFinite, kInvalidOption, kNoConvergence at max_steps (naming the
/// channel, its partial sum and tail bound, and the spectral radius), kNotVerified when no
/// decay bound can be verified, kBreakdown / kNotVerified from split_at_circle.
PeakGain peak_gain(const Mat& A, const Mat& B, const Mat& C, const Mat& D,
                   const PeakGainOptions& options = {});

}  // namespace mt
