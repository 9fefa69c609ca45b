// One level of the H-infinity norm's iteration (hinf_norm.hpp): at gamma > sigma_max(D)
// the frequencies with sigma_max(G(e^{jw})) = gamma are the unit-circle eigenvalues e^{jw}
// of the symplectic pencil
//
//   [[Ab, G], [0, I]] - lambda [[I, 0], [H, Ab']],   R = gamma^2 I - D'D,
//   Ab = A + B R^-1 D'C,  G = B R^-1 B',  H = C'(I + D R^-1 D') C,
//
// the pencil of the bounded-real Riccati equation
//
//   X = H + Ab' X (I - G X)^-1 Ab
//
// (the DARE with Q = C'C, S = C'D and the negative definite weight D'D - gamma^2 I). A
// stabilising solution of that equation spans the pencil's n eigenvalues inside the circle;
// the other n are their reciprocals (symplectic pairs), so none lies on the circle and the
// level has no crossing. With A stable and sigma_max(G(e^{jw0})) < gamma at one w0, no
// crossing means sigma_max < gamma at every frequency (continuity): gamma > ||G||_inf.
#pragma once

#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// The level's data, of G / gamma: the level 1 of D / gamma + C~ (zI - A)^-1 B~ with
/// B~ = B t / sqrt(gamma), C~ = C / (t sqrt(gamma)), t^2 = |C| / |B|, so that neither
/// gamma^2 nor B B' overflows or underflows at extreme scales.
struct LevelSet {
  double gamma = 0.0;
  Mat Ab, G, H;  ///< n x n each; G, H symmetric positive semidefinite
  Mat Bn;        ///< n x m: B~ R^-1/2 (a Cholesky factor), G = Bn Bn'
};

/// Preconditions: shapes as in hinf_norm, finite, gamma > sigma_max(D) (else
/// Error(kBreakdown): gamma^2 I - D'D is not positive definite).
LevelSet level_set(const Mat& A, const Mat& B, const Mat& C, const Mat& D, double gamma);

/// The crossing frequencies in [0, pi], sorted: the pencil's eigenvalues within 1e-6 of
/// the circle by the QZ iteration (LAPACK's dggev from its size). Error(kNoConvergence)
/// when QZ fails.
std::vector<double> crossings(const LevelSet& level);

/// True when the bounded-real equation has a verified stabilising solution X: the closed
/// loop stable with a rounding margin (solve_dare_sda), X solving the equation with H moved
/// by at most residual_tol ||H|| (its backward error), X >= 0 and gamma^2 I - D'D - B'XB > 0
/// (the bounded-real lemma's conditions). That proves the level has no crossing, to that
/// backward error. False when doubling does not find one in 40 doublings (a crossing keeps it
/// from converging), breaks down, or its solution fails a check. O(n^3) per doubling, 11-28
/// near a peak (measured); the caller falls back to the pencil. Input errors are thrown.
bool no_crossing_certified(const LevelSet& level, double residual_tol);

}  // namespace mt
