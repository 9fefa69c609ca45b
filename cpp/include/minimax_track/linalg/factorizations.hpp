// Eigen's LU (partial pivoting) and Cholesky factorisations behind plain classes, so that
// each is compiled once (factorizations.cpp) instead of in every unity batch that solves
// with one: GCC instantiates PartialPivLU, LLT and LDLT again in each translation unit, at
// 1.5-3 s of compile CPU apiece at -O3 (measured beside a product alone; issue 13).
//
// The solves round as the Eigen expressions they replaced: a vector right-hand side has its
// own solve (Eigen's trsv divides by the pivots, its matrix solve multiplies by their
// inverses), and B' inside a larger expression was solved by Eigen into a row-major
// temporary, so the *_rhs_transposed solves return that row-major matrix (its rounding, and
// that of what is computed from it, differs from a column-major solve's).
// decompositions.hpp does the same for the eigenvalue and singular value decompositions;
// blas.hpp's LuFactor is the doubling's own LU (LAPACK's for large matrices, AVX2 solves).
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// A = P^-1 L U with partial pivoting (Eigen's PartialPivLU), for Mat (`Lu`) and CMat
/// (`ComplexLu`). Preconditions: A square; a singular A gives non-finite solves (check
/// rcond() first where that can happen).
template <class MatT>
class LuOf {
 public:
  using Scalar = typename MatT::Scalar;
  using VecT = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using RowMatT = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  explicit LuOf(const MatT& A);
  /// A^-1 B. Preconditions: B.rows() == A.rows().
  MatT solve(const MatT& B) const;
  /// A^-1 b. Preconditions: b.size() == A.rows().
  VecT solve_vector(const VecT& b) const;
  /// A^-1 B', row-major (see the top). Preconditions: B.cols() == A.rows().
  RowMatT solve_rhs_transposed(const MatT& B) const;
  /// A^-1.
  MatT inverse() const;
  /// Reciprocal 1-norm condition estimate (0, or about eps, when singular).
  double rcond() const;
  /// L (unit lower, below the diagonal) and U (on and above it), packed as Eigen's matrixLU.
  const MatT& factors() const&;
  const MatT& factors() && = delete;  // would refer into a temporary

 private:
  Eigen::PartialPivLU<MatT> lu_;
};
using Lu = LuOf<Mat>;
using ComplexLu = LuOf<CMat>;
extern template class LuOf<Mat>;
extern template class LuOf<CMat>;

/// A = L L' for a symmetric positive definite A (Eigen's LLT; only the lower triangle is
/// read). ok() is false when A is not numerically positive definite; the solves are then
/// meaningless. Preconditions of the solves: B.rows() == A.rows() (B.cols() for the
/// *_rhs_transposed ones, which return row-major matrices; see the top).
class Cholesky {
 public:
  explicit Cholesky(const Mat& A);
  bool ok() const;
  /// A^-1 B, A^-1 b, A^-1 B'.
  Mat solve(const Mat& B) const;
  Vec solve_vector(const Vec& b) const;
  RowMat solve_rhs_transposed(const Mat& B) const;
  /// L^-1 B and L^-1 B' (the factor's triangular solve alone).
  Mat solve_lower(const Mat& B) const;
  RowMat solve_lower_rhs_transposed(const Mat& B) const;
  /// L' (upper triangular).
  Mat upper() const;
  /// L' X by the triangular product (rounds as Eigen's matrixU() * X, not as upper() * X).
  Mat upper_times(const Mat& X) const;

 private:
  Eigen::LLT<Mat> llt_;
};

/// A^-1 B for a symmetric positive or negative definite A by Eigen's LDLT with diagonal
/// pivoting (only the lower triangle is read). Preconditions: B.rows() == A.rows().
Mat ldlt_solve(const Mat& A, const Mat& B);

}  // namespace mt
