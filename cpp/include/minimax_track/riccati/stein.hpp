// Discrete Stein (Lyapunov) equations with a stable matrix S:
//
//     S' W S - W = C        (solve)
//     S W S' - W = C        (solve_adjoint)
//
// by the real Schur form S = U T U' (T quasi-triangular: 1 x 1 blocks and 2 x 2 blocks for
// complex pairs; Bartels-Stewart / Kitagawa column recursion on the blocks, each step an
// order <= 4 system, inside a recursive splitting whose updates are matrix products, as in
// Jonsson and Kagstrom's RECSY): O(n^3) once for the factorisation and O(n^3) per right-hand side,
// all in real arithmetic (the complex Schur form and its solves cost 3-5x as much: issue 14). Used for the
// Newton refinement of Riccati solutions, their condition estimate and the Lyapunov
// certificate of stability (linalg/stability.hpp), all with symmetric right-hand sides, for
// which only the lower blocks are solved (stein_symmetric.cpp: 1.4-1.8x faster at n = 14-200).
#pragma once

#include <complex>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// What a SteinSolver keeps of the Schur form S = U T U': U too (the equations in S's own
/// basis), or T alone (the Schur-basis solves, the eigenvalues and norms: the condition
/// estimate), which costs about 30 % less (issue 14: 250 instead of 340 us at n = 50).
enum class SteinBasis { kOriginal, kSchurOnly };

class SteinSolver {
 public:
  /// Preconditions: S square and finite, and lambda_i(S) conj(lambda_j(S)) != 1 for all
  /// i, j (true when S is stable). Throws kBreakdown when the Schur form fails, or (unless
  /// allow_singular, for callers that only want the eigenvalues then) when the equation is
  /// singular to working precision. With SteinBasis::kSchurOnly, solve, solve_adjoint,
  /// solve_symmetric, to_schur, to_original and schur_vectors throw kInvalidOption (there
  /// is no U; of an empty S, the three solves return empty matrices).
  explicit SteinSolver(const Mat& S, bool allow_singular = false,
                       SteinBasis basis = SteinBasis::kOriginal);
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
  /// The same for a symmetric C, whose solution is symmetric (the certificate's -I, the
  /// condition estimate's iterates, a Newton step's residual): only the block lower triangle
  /// is solved, the rest mirrored, about 40 % fewer operations (stein_symmetric.cpp).
  /// Only C's lower triangle is read; the result is exactly symmetric.
  Mat solve_symmetric_schur(Mat C) const;
  Mat solve_symmetric(const Mat& C) const;  // in S's basis, as solve()
  Mat solve_adjoint_symmetric_schur(Mat C) const;
  /// The change of basis of those equations: U'CU, and back U Y U' (by gemm).
  Mat to_schur(const Mat& C) const;
  Mat to_original(const Mat& Y) const;
  /// The orthogonal factor U of the Schur form.
  const Mat& schur_vectors() const {
    require_vectors();
    return U_;
  }
  bool has_schur_vectors() const { return basis_ == SteinBasis::kOriginal; }
  /// Eigenvalues of S (of the Schur form's diagonal blocks).
  const Eigen::VectorXcd& eigenvalues() const { return lambda_; }

 private:
  struct Block {
    long start, size;
  };
  // A diagonal block of T (1 x 1, or 2 x 2 for a complex pair), and the factors of one pair's
  // order <= 4 system Mb' kron Ma - I (Ma = T_ii', Mb = T_jj) by complete pivoting.
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
  struct PairLu {
    double K[4][4];  // L's multipliers below the diagonal, U on and above it
    int row[4];      // step k swapped rows k and row[k]
    int col[4];      // position k holds unknown col[k]
    int N = 0;
  };
  static PairLu factor_pair(const Small& Ma, const Small& Mb);
  /// Y of the pair's system for the right-hand side R (transposed: of its transpose), in
  /// place: R is the p x q block at y with leading dimension ld.
  static void solve_pair(const PairLu& f, double* y, long ld, int p, int q, bool transposed);
  PairLu factor_blocks(std::size_t i, std::size_t j) const;
  // The pair's factors: the kept ones, or factored now into scratch.
  const PairLu& pair(std::size_t i, std::size_t j, PairLu& scratch) const;
  // The equations on the rows of blocks [a0, a1) and the columns of blocks [b0, b1) of Y,
  // in place (the right-hand side there already holds the solved parts' terms): split in
  // halves with gemm updates down to kSweepRows (stein.cpp), then swept block by block.
  void solve_range(Mat& Y, std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) const;
  void sweep(Mat& Y, std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) const;
  void solve_adjoint_range(Mat& Z, std::size_t a0, std::size_t a1, std::size_t b0,
                           std::size_t b1) const;
  void sweep_adjoint(Mat& Z, std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) const;
  // The symmetric equations on the diagonal range of blocks [a0, a1) (stein_symmetric.cpp):
  // the lower blocks solved, the upper ones mirrored.
  void solve_symmetric_range(Mat& Y, std::size_t a0, std::size_t a1) const;
  void sweep_symmetric(Mat& Y, std::size_t a0, std::size_t a1) const;
  void solve_adjoint_symmetric_range(Mat& Z, std::size_t a0, std::size_t a1) const;
  void sweep_adjoint_symmetric(Mat& Z, std::size_t a0, std::size_t a1) const;
  long end_of(std::size_t b) const { return blocks_[b - 1].start + blocks_[b - 1].size; }
  std::size_t middle_block(std::size_t b0, std::size_t b1) const;
  // How both equations treat a range: swept, or split at block `mid` of its columns or rows.
  struct Split {
    enum Kind { kSweep, kColumns, kRows } kind;
    std::size_t mid;
  };
  Split split_of(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) const;
  void require_vectors() const;
  Mat T_, U_, Tt_;
  SteinBasis basis_;
  std::vector<Block> blocks_;
  std::vector<PairLu> pair_lu_;  // (i, j) at i blocks + j, when kept (stein.cpp)
  Eigen::VectorXcd lambda_;
  bool solvable_ = true;
};

}  // namespace mt
