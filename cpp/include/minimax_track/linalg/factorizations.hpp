// Eigen's LU (partial pivoting) and Cholesky factorisations behind plain classes, so that
// each is compiled once (factorizations.cpp) instead of in every unity batch that solves
// with one: GCC instantiates PartialPivLU, LLT and LDLT again in each translation unit, at
// 1.5-3 s of compile CPU apiece at -O3 (measured beside a product alone; issue 13). The
// results are Eigen's, bit for bit. decompositions.hpp does the same for the eigenvalue and
// singular value decompositions; blas.hpp's LuFactor is the doubling's own LU (LAPACK's for
// large matrices, AVX2 solves).
#pragma once

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// A = P^-1 L U with partial pivoting (Eigen's PartialPivLU), for Mat (`Lu`) and CMat
/// (`ComplexLu`). Preconditions: A square; a singular A gives non-finite solves (check
/// rcond() first where that can happen).
template <class MatT>
class LuOf {
 public:
  explicit LuOf(const MatT& A);
  /// A^-1 B. Preconditions: B has A's row count.
  MatT solve(const MatT& B) const;
  /// A^-1 B', solved in row-major storage as Eigen solves lu.solve(B.transpose()) inside a
  /// larger expression (its rounding differs from a column-major solve of B').
  MatT solve_transposed(const MatT& B) const;
  /// A^-1.
  MatT inverse() const;
  /// Reciprocal 1-norm condition estimate (0 when singular).
  double rcond() const;
  /// L (unit lower, below the diagonal) and U (on and above it), packed as Eigen's matrixLU.
  const MatT& factors() const;

 private:
  Eigen::PartialPivLU<MatT> lu_;
};
using Lu = LuOf<Mat>;
using ComplexLu = LuOf<CMat>;
extern template class LuOf<Mat>;
extern template class LuOf<CMat>;

/// A = L L' for a symmetric positive definite A (Eigen's LLT; only the lower triangle is
/// read). ok() is false when A is not numerically positive definite; the solves are then
/// meaningless.
class Cholesky {
 public:
  explicit Cholesky(const Mat& A);
  bool ok() const;
  /// A^-1 B, and A^-1 B' (in row-major storage, as LuOf::solve_transposed).
  Mat solve(const Mat& B) const;
  Mat solve_transposed(const Mat& B) const;
  /// L^-1 B (the factor's triangular solve alone), and L^-1 B'.
  Mat solve_lower(const Mat& B) const;
  Mat solve_lower_transposed(const Mat& B) const;
  /// L' (upper triangular).
  Mat upper() const;
  /// L' X by the triangular product (rounds as Eigen's matrixU() * X, not as upper() * X).
  Mat upper_times(const Mat& X) const;

 private:
  Eigen::LLT<Mat> llt_;
};

/// A^-1 B for a symmetric A by Eigen's LDLT with pivoting (semidefinite A allowed where B
/// lies in its range; only the lower triangle is read).
Mat ldlt_solve(const Mat& A, const Mat& B);
/// A^-1 B', in row-major storage (as LuOf::solve_transposed).
Mat ldlt_solve_transposed(const Mat& A, const Mat& B);

}  // namespace mt
