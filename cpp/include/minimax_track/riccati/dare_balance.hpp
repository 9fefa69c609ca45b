// Balancing of a DARE whose states are in very different units, as scipy's
// solve_discrete_are(balanced=True) does after Benner's symplectic balancing: the extended
// pencil [A 0 B; -Q I -S; S' 0 R] - z [I 0 0; 0 A' 0; 0 -B' 0] is balanced as one matrix
// (Osborne, powers of 2), and the scales of each state and its costate are tied, so that the
// result is a state similarity x = D x_b:
//
//     A_b = D^-1 A D,  B_b = D^-1 B,  Q_b = D Q D,  S_b = D S,  X = D^-1 X_b D^-1,
//     K = K_b D^-1 (the same closed-loop eigenvalues).
//
// Exact in floating point (powers of 2). An A graded over 1e+-8 (states in units 1e16
// apart, e.g. a Gaussian plant under D A D^-1) defeated both the doubling (cond(I + G H) =
// 2e34) and the Cayley-transformed pencil (rcond 7e-36); balanced, both solve it.
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// The scales d (n, powers of 2) of D = diag(d) above. S empty or n x m.
/// Preconditions: the shapes of solve_dare, finite entries.
Vec dare_balancing_scales(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S);

/// The same for the doubling's form X = A'XA - A'X (I + G X)^-1 G X A + H (G = B R^-1 B'
/// given, e.g. the MDARE's indefinite M): the pencil [A 0; -H I] - z [I G; 0 A'], and
/// G_b = D^-1 G D^-1, H_b = D H D. Preconditions: A, G, H n x n and finite.
Vec sda_balancing_scales(const Mat& A, const Mat& G, const Mat& H);

}  // namespace mt
