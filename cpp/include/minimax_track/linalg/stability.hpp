// Stability with a margin that rounding cannot fake. |lambda| < 1 of computed eigenvalues
// proves nothing near the unit circle (an eigenvalue of exactly 1 is routinely computed as
// 0.9999999999999999), and eigenvalue condition numbers say nothing useful for defective
// matrices (a nilpotent closed loop is as stable as can be). So stability is certified by
// Lyapunov instead: S is stable iff S' W S - W = -I has a solution W > 0, and a computed W
// whose residual E = S'WS - W + I, plus the rounding of forming E, stays below 1 in norm
// proves rho(S)^2 <= 1 - (1 - ||E||) / lambda_max(W) < 1.
#pragma once

#include <complex>
#include <string>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

class SteinSolver;  // riccati/stein.hpp

struct StabilityCheck {
  /// max |lambda_i| of the computed eigenvalues; from check_stable(S) when Smith's doubling
  /// certified it, instead min(bound, ||S^(2^j)||_F^(2^-j)) >= rho(S) (no eigenvalues)
  double radius = 0.0;
  double bound = 0.0;   ///< certified upper bound on the spectral radius (>= 1: none)
  bool stable = true;   ///< the Lyapunov certificate holds
  std::complex<double> worst = 0.0;  ///< the eigenvalue of largest modulus (NaN: not computed)
  /// Readable reason, e.g. "spectral radius 1 >= 1 (eigenvalue 1)".
  std::string describe() const;
};

/// Certifies S stable (see above). Preconditions: S square and finite. Costs W by Smith's
/// doubling, O(n^3) per doubling, at most 20; when that W does not certify (a radius
/// within ~1e-5 of 1, powers that overflow, an unstable S), a real Schur form without its
/// vectors (the eigenvalues) and, when they are inside the circle, the Stein solver's W (a
/// Schur form and a Stein solve). Throws kBreakdown when a needed Schur form fails.
StabilityCheck check_stable(const Mat& S);

/// The same on an existing factorisation: stein = SteinSolver(S, allow_singular = true),
/// so that a caller who also solves Stein equations with S factors it once. When
/// identity_solution is given and the certificate was tried, it receives Y with
/// T'YT - Y = -I in the solver's Schur basis (the condition estimate's first solve,
/// riccati/dare_condition.hpp); otherwise it is left alone.
StabilityCheck check_stable(const Mat& S, const SteinSolver& stein, Mat* identity_solution = nullptr);

}  // namespace mt
