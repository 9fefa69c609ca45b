// The worst input of finite length: the unit u (N x m) maximising ||L u|| with L the N-step
// convolution of lti_response (zero initial state), i.e. the top eigenvector of L'L, by
// Lanczos with full reorthogonalisation. Each step applies L'L once (a forward and an
// adjoint run). The top Ritz value rises monotonically to lambda_max(L'L); since the top
// singular values of a long convolution cluster (gaps ~ 1/N^2), its residual falls long
// after the value has settled (measured with ARPACK's residual test: 2661 products at
// N = 10240 for a value settled after ~100), so the iteration stops when the value has settled,
//   theta_k - theta_{k-kStallSteps} <= tol theta_k,
// or the Krylov space is invariant or complete (k = N m; exact). Capped at max_iter steps.
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

struct WorstInputOptions {
  double tol = 1e-8;  ///< relative settling tolerance of gain^2, in (0, 1e-2]
  int max_iter = 300; ///< Lanczos steps before Error(kNoConvergence), in [1, 100000]
  /// Cap on the basis memory, (min(max_iter, N m) + 1) N m doubles; Error(kInvalidOption) above.
  double max_basis_bytes = 2.0 * 1024 * 1024 * 1024;
};

/// Lanczos steps over which the top Ritz value must have settled (one step of little change
/// can be a pause before the next rise).
constexpr int kStallSteps = 3;

struct WorstInput {
  Mat input;          ///< N x m, unit Frobenius norm, sign aligned with the start
  double gain = 0.0;  ///< ||L input||, computed from the returned input (attained)
  int steps = 0;      ///< Lanczos steps (applications of L'L)
  double residual = 0.0;  ///< ||L'L v - theta v|| / theta of the Ritz pair
};

/// Preconditions (checked, Error naming the value): shapes as lti_response, start N x m with
/// N >= 1, finite and nonzero; valid options. Polls check_cancelled() every step.
WorstInput worst_finite_input(const Mat& A, const Mat& B, const Mat& C, const Mat& D,
                              const Mat& start, const WorstInputOptions& options = {});

}  // namespace mt
