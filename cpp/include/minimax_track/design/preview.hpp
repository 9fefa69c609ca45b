// Preview tracking (ERRATA E9, N5): law (17) when the reference is known Np steps ahead.
//
// Derivation. In the infinite horizon P_k = P (the MDARE solution), so the costate
// recursion of E4, s_k = Q Hr dr_k + phi' (I + P M)^-1 s_{k+1} = Q Hr dr_k + T s_{k+1}
// with T = phi' M2, M2 = (I + P M)^-1 (T' is the game's closed loop, stable), has the
// bounded solution
//   s_k = sum_{j>=0} T^j Q Hr dr_{k+j}                                        (E9)
// and the law u = -Ru^-1 B' lambda_{k+1}, lambda_{k+1} = M2 (P phi dx_k - s_{k+1}) of E4 is
//   du_k = -Kx2 dx_k + W s_{k+1},   W = Ru^-1 B' M2                             (16)
// (M2 P = P (I + M P)^-1, so W P phi = Kx2). The final law (17) centres the problem on
// r_inf = r_{k+1} (E6): dr_{k+1+j} = r_{k+1+j} - r_{k+1}, the j = 0 term vanishes and the
// feedforward is W sum_{j>=1} T^j Q Hr (r_{k+1+j} - r_{k+1}). With r_{k+1+j} known for
// j <= Np, and beyond the window the ramp through the last two known references,
// r_{k+1+j} = r_{k+1+Np} + (j - Np) b for j > Np, with
//   a = r_{k+1+Np} - r_{k+1},   b = r_{k+1+Np} - r_{k+Np},
// the tail sums in closed form, sum_{j>Np} T^j = T^{Np+1} (I - T)^-1 and
// sum_{j>Np} (j - Np) T^j = T^{Np+1} (I - T)^-2 (N5), and the law is
//   ut_k = -Kx xhat_k + Kr r_{k+1} + Kd dhat_k
//          + sum_{j=1..Np} Kp_j (r_{k+1+j} - r_{k+1}) + Ka a + Kb b,
//   Kp_j = W T^j Q Hr,   Ka = W (I - T)^-1 T^{Np+1} Q Hr,   Kb = W (I - T)^-2 T^{Np+1} Q Hr.
// Np = 0: a = 0, b = r_{k+1} - r_k and Kb = W T (I - T)^-2 Q Hr = -W S2 = -KS2 (E9): the
// paper's term -KS2 (r_{k+1} - r_k) (returned as the design's own -KS2, bit for bit).
// Ramp identity: on a ramp, r_{k+1+j} - r_{k+1} = j b, the feedforward is
// (sum_j j Kp_j + Np Ka + Kb) b, and sum_{j=1..Np} j T^j + Np T^{Np+1} (I - T)^-1 +
// T^{Np+1} (I - T)^-2 = T (I - T)^-2, so it is -KS2 b for every Np: preview changes nothing
// on ramps. preview_gains() checks this identity on the computed gains before returning.
#pragma once

#include "minimax_track/design/result.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

/// ||T^j|| below this times the largest power's norm: preview beyond j cannot help (the
/// gains Kp_j = W T^j Q Hr are that small relative to the first ones).
constexpr double kPreviewReachTol = 1e-6;

/// The gains of the preview law (see the file comment). m inputs, r tracking outputs.
struct PreviewGains {
  long Np = 0;           ///< preview steps (>= 0)
  Mat Kp;                ///< m x (Np r): [Kp_1, .., Kp_Np], Kp_j on r_{k+1+j} - r_{k+1}
  Mat Ka;                ///< m x r, on a = r_{k+1+Np} - r_{k+1} (irrelevant at Np = 0: a = 0)
  Mat Kb;                ///< m x r, on b = r_{k+1+Np} - r_{k+Np} (Np = 0: -KS2)
  long reach = 0;        ///< preview_reach(T)
  double ramp_residual = 0.0;  ///< relative residual of the ramp identity (<= tol.identity)
};

/// The preview gains of design D with Np steps of preview. B (n x m) and Ru (m x m) are the
/// design's (like finite_horizon). Cost O(Np (n^2 r + m n r)): T is applied once per step
/// to the n x r block T^j Q Hr. Throws kInvalidOption for Np < 0, kShape on B / Ru, and
/// kNotVerified when the ramp identity's residual exceeds tol.identity.
PreviewGains preview_gains(const Design& D, const Mat& B, const Mat& Ru, long Np,
                           const Tolerances& tol = {});

/// The reach of preview: the smallest j >= 1 at which ||T^j||_F <= rel max_i ||T^i||_F, the
/// maximum over the powers the search computes (T^0 = I, T^(2^i), and the bisection's).
/// Repeated squaring brackets j in (2^(i-1), 2^i], bisection finds the crossing in it: O(n^3
/// log^2 j). Throws kInvalidOption unless T is square with spectral radius < 1, kNotVerified
/// if no power up to 2^62 is small enough.
long preview_reach(const Mat& T, double rel = kPreviewReachTol);

}  // namespace mt
