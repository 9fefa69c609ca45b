// The H-infinity norm of a discrete-time system, ||G||_inf = max_w sigma_max(G(e^{jw})),
// G(z) = C (zI - A)^-1 B + D, by the level-set method of Boyd-Balakrishnan and
// Bruinsma-Steinbuch in discrete time: at a level gamma > sigma_max(D) the frequencies with
// sigma_max(G(e^{jw})) = gamma are the unit-circle eigenvalues e^{jw} of a symplectic pencil
// (analysis/level_set.hpp), so the midpoints of the crossing frequencies raise a lower bound
// quadratically until no crossing is left at (1 + 2 rtol) times it.
//
// Each level is first tested by its bounded-real Riccati equation, its lower bound having been
// climbed to the top of its peak (golden section: from the start frequencies' best, and after
// a pencil step in each interval above the level): a verified stabilising solution proves
// there is no crossing, so the level bounds the norm (no sweep needed). When that test fails
// (or is off) the pencil's eigenvalues decide (QZ, ~2-4x the cost of the doubling at
// n = 14), and a result decided by the pencil is verified on a frequency sweep.
#pragma once

#include <string>
#include <vector>

#include "minimax_track/analysis/frequency_response.hpp"
#include "minimax_track/linalg/linalg.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

struct HinfOptions {
  double rtol = 1e-8;   ///< relative accuracy of the norm, in [1e-14, 1e-2]
  int max_iter = 60;    ///< level-set iterations before Error(kNoConvergence), in [1, 1000]
  /// Relative threshold below which a channel's part on or outside the unit circle counts
  /// as vanishing (its Markov parameters are rounding; analysis/circle_split.hpp).
  double rank_tol = 1e-8;
  /// Test likely levels by their Riccati equation before the pencil (false: the pencil and
  /// the sweep decide every level, for comparisons). Off by itself for rtol < 1e-11, where
  /// rounding exceeds the test's backward error (1e-2 rtol).
  bool riccati_test = true;
  std::vector<std::string> state_names;  ///< for messages (x<i> where absent)
  Tolerances tol;  ///< tol.circle: |lambda| >= 1 - tol.circle counts as on or outside the circle
};

/// Throws Error(kInvalidOption) unless every option is finite and in range.
void validate(const HinfOptions& options);

struct HinfNorm {
  double norm = 0.0;            ///< sigma_max(G(e^{j w_peak})): attained, so never too large
  double upper = 0.0;           ///< a level with no crossing: ||G|| <= upper = norm (1 + 2 rtol)
  double peak_frequency = 0.0;  ///< w_peak, rad/sample in [0, pi]
  CVec input_direction;         ///< m: unit right singular vector of G(e^{j w_peak})
  CVec output_direction;        ///< p: unit left singular vector
  int iterations = 0;           ///< levels tested (by the Riccati test or the pencil, or both)
  int pencil_solves = 0;        ///< levels whose pencil eigenvalues were computed
  /// "riccati": the level `upper` has a verified stabilising bounded-real Riccati solution;
  /// "sweep": the pencil found no crossing there and no sweep point exceeds it.
  std::string verified_by;
  double sweep_max = 0.0;       ///< largest sigma_max on the last verification sweep (0: none)
  int sweep_points = 0;
  int removed_modes = 0;        ///< modes on or outside the circle, unseen and removed
};

/// ||G||_inf of the system (A, B, C, D). Preconditions (checked, Error naming the value):
/// shapes A n x n, B n x m, C p x n, D p x m; finite; every mode of A with
/// |lambda| >= 1 - tol.circle unreachable from B or unobserved by C (split off by their
/// invariant subspace first, split_at_circle); else Error(kAssumption) names the mode and the
/// states it lives on.
/// n = 0 gives sigma_max(D). Never hangs: the iteration is capped (kNoConvergence), polls
/// check_cancelled(), and a sweep that finds a larger value than the pencil's result
/// restarts the iteration from it once before Error(kNotVerified).
HinfNorm hinf_norm(const Mat& A, const Mat& B, const Mat& C, const Mat& D,
                   const HinfOptions& options = {});

}  // namespace mt
