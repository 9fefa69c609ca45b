// Dense kernels for small matrices (up to kSmallMax rows and columns): products, LU
// factorisations and LU solves by AVX2 + FMA code, for the sizes where neither the run-time BLAS (blas.hpp: its
// call and packing overhead) nor Eigen's kernels (baseline x86-64: SSE2, no FMA) are fast.
// At n = 14 (the quadrotor's Riccati equations) Eigen's product runs ~4.7 instructions per
// multiply-add and its triangular solves more; these kernels do about one per two.
//
// Each returns false, writing nothing, when the kernels are the baseline ones (isa.hpp) or
// a dimension exceeds kSmallMax: the caller then uses Eigen's. Their sums run over the
// inner index in order, one FMA per term, so results depend on the shapes alone (not on
// alignment or threads); they differ from Eigen's by rounding.
#pragma once

namespace mt {

/// Largest dimension the kernels take: their padded copies (rows rounded up to 4) then take
/// at most 34 KB of stack, about a first-level cache.
constexpr long kSmallMax = 64;

/// C = op(A) op(B) (or C += op(A) op(B) when `accumulate`) for column-major A, B, C with
/// leading dimensions lda, ldb, ldc; op(A) is m x k, op(B) k x n.
/// Preconditions: m, n, k >= 0; each leading dimension at least its matrix's stored rows
/// (and >= 1); C overlaps neither A nor B.
bool small_gemm(long m, long n, long k, const double* A, long lda, bool transpose_a,
                const double* B, long ldb, bool transpose_b, double* C, long ldc, bool accumulate);

/// X = W^-1 B from an LU factorisation P W = L U with partial pivoting: `lu` holds L
/// (unit lower, below the diagonal) and U (upper) as LAPACK and Eigen store them, n x n
/// with leading dimension ldlu; row i of P B is row `source_row[i]` of B. B is n x nrhs
/// (leading dimension ldb), X likewise (ldx). A zero pivot gives Inf/NaN, as a division.
/// Preconditions: n, nrhs >= 0; source_row a permutation of 0 .. n-1; X overlaps neither
/// lu nor B.
bool small_lu_solve(long n, const double* lu, long ldlu, const int* source_row, long nrhs,
                    const double* B, long ldb, double* X, long ldx);

/// P W = L U with partial pivoting, in place on the column-major n x n `lu` (leading
/// dimension ldlu), as LAPACK's dgetrf stores it: L unit lower below the diagonal, U on and
/// above; pivots[k] = the 1-based row swapped with row k (the first largest |entry| of the
/// column, as idamax). An exact zero pivot is left in U (the column is not scaled), as
/// dgetrf does. Preconditions: n >= 0; pivots has n entries.
bool small_lu_factor(long n, double* lu, long ldlu, int* pivots);

}  // namespace mt
