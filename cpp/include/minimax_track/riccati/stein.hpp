// Discrete Stein (Lyapunov) equations with a stable matrix S:
//
//     S' W S - W = C        (solve)
//     S W S' - W = C        (solve_adjoint)
//
// by the real Schur form S = U T U' (T quasi-triangular: 1 x 1 blocks and 2 x 2 blocks for
// complex pairs; Bartels-Stewart / Kitagawa column recursion on the blocks, each step an
// order <= 4 system): O(n^3) once for the factorisation and O(n^3) per right-hand side,
// all in real arithmetic (the complex Schur form and its solves cost 3-5x as much: issue 14). Used for the
// Newton refinement of Riccati solutions, their condition estimate and the Lyapunov
// certificate of stability (linalg/stability.hpp).
#pragma once

#include <complex>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

class SteinSolver {
 public:
  /// Preconditions: S square and finite, and lambda_i(S) conj(lambda_j(S)) != 1 for all
  /// i, j (true when S is stable). Throws kBreakdown when the Schur form fails, or (unless
  /// allow_singular, for callers that only want the eigenvalues then) when the equation is
  /// singular to working precision.
  explicit SteinSolver(const Mat& S, bool allow_singular = false);
  /// False when the equation is singular to working precision (solve would divide by ~0).
  bool solvable() const { return solvable_; }
  /// W with S' W S - W = C (C n x n).
  Mat solve(const Mat& C) const;
  /// W with S W S' - W = C (the adjoint operator's inverse).
  Mat solve_adjoint(const Mat& C) const;
  /// The same equations in the Schur basis S = U T U' (T'YT - Y = C, T Z T' - Z = C; the
  /// solutions of the above are U Y U' and U Z U' for U'CU): no O(n^3) change of basis, for
  /// callers that only need norms (orthogonally invariant) or chain solves.
  Mat solve_schur(Mat C) const;
  Mat solve_adjoint_schur(Mat C) const;
  /// The orthogonal factor U of the Schur form.
  const Mat& schur_vectors() const { return U_; }
  /// Eigenvalues of S (of the Schur form's diagonal blocks).
  const Eigen::VectorXcd& eigenvalues() const { return lambda_; }

 private:
  struct Block {
    long start, size;
  };
  Mat T_, U_, Tt_;
  std::vector<Block> blocks_;
  Eigen::VectorXcd lambda_;
  bool solvable_ = true;
};

}  // namespace mt
