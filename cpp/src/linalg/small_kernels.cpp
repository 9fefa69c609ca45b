// The AVX2 + FMA small dense kernels (small_kernels.hpp): each compiled with a target
// attribute inside this baseline x86-64 build, and used only when isa.hpp chose them.
#include "minimax_track/linalg/small_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "minimax_track/linalg/isa.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define MT_HAVE_SMALL_KERNELS 1
#endif

namespace mt {

#if defined(MT_HAVE_SMALL_KERNELS)
namespace {

constexpr long kPackRows = (kSmallMax + 3) / 4 * 4;

// y[0 .. count) = v (or += when accumulate), count <= 4.
__attribute__((target("avx2,fma"), always_inline)) inline void small_store(double* y, long count,
                                                                           bool accumulate,
                                                                           __m256d v) {
  if (count == 4) {
    _mm256_storeu_pd(y, accumulate ? _mm256_add_pd(_mm256_loadu_pd(y), v) : v);
  } else if (count > 0) {
    alignas(32) double t[4];
    _mm256_store_pd(t, v);
    for (long i = 0; i < count; ++i) y[i] = accumulate ? y[i] + t[i] : t[i];
  }
}

// C's rows [0, rows) (rows <= 4 R) and columns [0, NC) from the packed op(A) (mp rows, 4 R
// of them from Ap on) and op(B)(p, c) = B[p bp + c bc]: R x NC accumulators of 4 rows, at
// most 12 of them + 3 loads + 1 broadcast, within the 16 AVX registers. The accumulators
// are named variables: as an array indexed in loops GCC keeps a copy in memory and stores
// every FMA's result to it. always_inline: out of line GCC would compile the template for
// baseline x86-64 (where the intrinsics are not allowed).
template <int R, int NC>
__attribute__((target("avx2,fma"), always_inline)) inline void small_gemm_block(
    const double* Ap, long mp, long k, const double* B, long bp, long bc, double* C, long ldc,
    long rows, bool accumulate) {
  const __m256d z = _mm256_setzero_pd();
  __m256d x00 = z, x01 = z, x02 = z, x03 = z, x10 = z, x11 = z, x12 = z, x13 = z, x20 = z,
          x21 = z, x22 = z, x23 = z;
  for (long p = 0; p < k; ++p) {
    const double* a = Ap + p * mp;
    const double* b = B + p * bp;
    const __m256d a0 = _mm256_loadu_pd(a);
    const __m256d a1 = R > 1 ? _mm256_loadu_pd(a + 4) : z;
    const __m256d a2 = R > 2 ? _mm256_loadu_pd(a + 8) : z;
#define MT_SMALL_GEMM_COLUMN(c)                                  \
  if constexpr (NC > c) {                                        \
    const __m256d bc_ = _mm256_broadcast_sd(b + c * bc);         \
    x0##c = _mm256_fmadd_pd(a0, bc_, x0##c);                     \
    if constexpr (R > 1) x1##c = _mm256_fmadd_pd(a1, bc_, x1##c); \
    if constexpr (R > 2) x2##c = _mm256_fmadd_pd(a2, bc_, x2##c); \
  }
    MT_SMALL_GEMM_COLUMN(0)
    MT_SMALL_GEMM_COLUMN(1)
    MT_SMALL_GEMM_COLUMN(2)
    MT_SMALL_GEMM_COLUMN(3)
#undef MT_SMALL_GEMM_COLUMN
  }
#define MT_SMALL_GEMM_STORE(c)                                                       \
  if constexpr (NC > c) {                                                            \
    small_store(C + c * ldc, std::min(4L, rows), accumulate, x0##c);                 \
    if constexpr (R > 1) small_store(C + c * ldc + 4, std::min(4L, rows - 4), accumulate, x1##c); \
    if constexpr (R > 2) small_store(C + c * ldc + 8, std::min(4L, rows - 8), accumulate, x2##c); \
  }
  MT_SMALL_GEMM_STORE(0)
  MT_SMALL_GEMM_STORE(1)
  MT_SMALL_GEMM_STORE(2)
  MT_SMALL_GEMM_STORE(3)
#undef MT_SMALL_GEMM_STORE
}

template <int R>
__attribute__((target("avx2,fma"), always_inline)) inline void small_gemm_rows(
    const double* Ap, long mp, long k, const double* B, long bp, long bc, double* C, long ldc,
    long rows, int columns, bool accumulate) {
  switch (columns) {
    case 1: small_gemm_block<R, 1>(Ap, mp, k, B, bp, bc, C, ldc, rows, accumulate); break;
    case 2: small_gemm_block<R, 2>(Ap, mp, k, B, bp, bc, C, ldc, rows, accumulate); break;
    case 3: small_gemm_block<R, 3>(Ap, mp, k, B, bp, bc, C, ldc, rows, accumulate); break;
    default: small_gemm_block<R, 4>(Ap, mp, k, B, bp, bc, C, ldc, rows, accumulate); break;
  }
}

__attribute__((target("avx2,fma"))) void small_gemm_avx2(long m, long n, long k, const double* A,
                                                         long lda, bool ta, const double* B,
                                                         long ldb, bool tb, double* C, long ldc,
                                                         bool accumulate) {
  // op(A) packed column by column, its rows padded with zeros to a multiple of 4, so that
  // every load is a whole vector; the padding's sums are computed and not stored.
  alignas(32) double Ap[kPackRows * kSmallMax];
  const long mp = (m + 3) / 4 * 4;
  for (long p = 0; p < k; ++p) {
    double* col = Ap + p * mp;
    if (ta) {
      for (long i = 0; i < m; ++i) col[i] = A[p + i * lda];
    } else {
      std::copy(A + p * lda, A + p * lda + m, col);
    }
    for (long i = m; i < mp; ++i) col[i] = 0.0;
  }
  const long bp = tb ? ldb : 1, bc = tb ? 1 : ldb;  // op(B)(p, c) = B[p bp + c bc]
  for (long j0 = 0; j0 < n; j0 += 4) {
    const int columns = int(std::min(4L, n - j0));
    const double* Bj = B + j0 * bc;
    double* Cj = C + j0 * ldc;
    for (long i0 = 0; i0 < mp; i0 += 12) {
      const long rows = std::min(12L, m - i0);
      const double* Ai = Ap + i0;
      switch (std::min(3L, (mp - i0) / 4)) {
        case 1: small_gemm_rows<1>(Ai, mp, k, Bj, bp, bc, Cj + i0, ldc, rows, columns, accumulate); break;
        case 2: small_gemm_rows<2>(Ai, mp, k, Bj, bp, bc, Cj + i0, ldc, rows, columns, accumulate); break;
        default: small_gemm_rows<3>(Ai, mp, k, Bj, bp, bc, Cj + i0, ldc, rows, columns, accumulate); break;
      }
    }
  }
}


// The 4 x 4 transpose of (r0 r1 r2 r3), in place: rows of 4 right-hand sides become each
// row's 4 right-hand sides.
__attribute__((target("avx2,fma"), always_inline)) inline void transpose_4x4(__m256d& r0, __m256d& r1,
                                                                          __m256d& r2, __m256d& r3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Entry (i, j) of the packed factors, broadcast.
__attribute__((target("avx2,fma"), always_inline)) inline __m256d lu_entry(const double* F, long np,
                                                                        long i, long j) {
  return _mm256_broadcast_sd(F + j * np + i);
}

// The 4 x 4 triangles on the diagonal of the LU solve's row block i0, over one group of 4
// right-hand sides (a_c: rows i0..i0+3 of column c), through a transpose: unit lower
// (forward) and upper with the pivots (backward).
__attribute__((target("avx2,fma"), always_inline)) inline void lower_triangle(
    const double* F, long np, long i0, __m256d& a0, __m256d& a1, __m256d& a2, __m256d& a3) {
  transpose_4x4(a0, a1, a2, a3);  // a_r: row i0 + r of the 4 right-hand sides
  a1 = _mm256_fnmadd_pd(lu_entry(F, np, i0 + 1, i0), a0, a1);
  a2 = _mm256_fnmadd_pd(lu_entry(F, np, i0 + 2, i0), a0, a2);
  a2 = _mm256_fnmadd_pd(lu_entry(F, np, i0 + 2, i0 + 1), a1, a2);
  a3 = _mm256_fnmadd_pd(lu_entry(F, np, i0 + 3, i0), a0, a3);
  a3 = _mm256_fnmadd_pd(lu_entry(F, np, i0 + 3, i0 + 1), a1, a3);
  a3 = _mm256_fnmadd_pd(lu_entry(F, np, i0 + 3, i0 + 2), a2, a3);
  transpose_4x4(a0, a1, a2, a3);
}

__attribute__((target("avx2,fma"), always_inline)) inline void upper_triangle(
    const double* F, long np, long i0, __m256d& a0, __m256d& a1, __m256d& a2, __m256d& a3) {
  transpose_4x4(a0, a1, a2, a3);
#define MT_U(i, j) lu_entry(F, np, i0 + (i), i0 + (j))
  a3 = _mm256_div_pd(a3, MT_U(3, 3));
  a2 = _mm256_div_pd(_mm256_fnmadd_pd(MT_U(2, 3), a3, a2), MT_U(2, 2));
  a1 = _mm256_fnmadd_pd(MT_U(1, 2), a2, a1);
  a1 = _mm256_div_pd(_mm256_fnmadd_pd(MT_U(1, 3), a3, a1), MT_U(1, 1));
  a0 = _mm256_fnmadd_pd(MT_U(0, 1), a1, a0);
  a0 = _mm256_fnmadd_pd(MT_U(0, 2), a2, a0);
  a0 = _mm256_div_pd(_mm256_fnmadd_pd(MT_U(0, 3), a3, a0), MT_U(0, 0));
#undef MT_U
  transpose_4x4(a0, a1, a2, a3);
}

// L y = P b and U x = y on the packed right-hand sides Y (column c at Y + c np; 4 of them,
// or 8 with Two: two independent groups in one pass, so that the chains of dependent FMAs
// and divisions of one group overlap the other's; each column's operations and their order
// are those of a group alone, so the bits are too). The accumulators are named variables
// (see small_gemm_block).
template <bool Two>
__attribute__((target("avx2,fma"), always_inline)) inline void lu_solve_packed(const double* F,
                                                                            long np, double* Y) {
  const __m256d z = _mm256_setzero_pd();
#define MT_LU_LOAD                                                                    \
  __m256d a0 = _mm256_load_pd(Y + i0), a1 = _mm256_load_pd(Y + np + i0);             \
  __m256d a2 = _mm256_load_pd(Y + 2 * np + i0), a3 = _mm256_load_pd(Y + 3 * np + i0); \
  __m256d b0 = Two ? _mm256_load_pd(Y + 4 * np + i0) : z;                             \
  __m256d b1 = Two ? _mm256_load_pd(Y + 5 * np + i0) : z;                             \
  __m256d b2 = Two ? _mm256_load_pd(Y + 6 * np + i0) : z;                             \
  __m256d b3 = Two ? _mm256_load_pd(Y + 7 * np + i0) : z;
#define MT_LU_UPDATE(p)                                                      \
  {                                                                          \
    const __m256d f = _mm256_load_pd(F + (p) * np + i0);                     \
    a0 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + (p)), a0);              \
    a1 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + np + (p)), a1);         \
    a2 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + 2 * np + (p)), a2);     \
    a3 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + 3 * np + (p)), a3);     \
    if constexpr (Two) {                                                     \
      b0 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + 4 * np + (p)), b0);   \
      b1 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + 5 * np + (p)), b1);   \
      b2 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + 6 * np + (p)), b2);   \
      b3 = _mm256_fnmadd_pd(f, _mm256_broadcast_sd(Y + 7 * np + (p)), b3);   \
    }                                                                        \
  }
#define MT_LU_STORE                                       \
  _mm256_store_pd(Y + i0, a0);                            \
  _mm256_store_pd(Y + np + i0, a1);                       \
  _mm256_store_pd(Y + 2 * np + i0, a2);                   \
  _mm256_store_pd(Y + 3 * np + i0, a3);                   \
  if constexpr (Two) {                                    \
    _mm256_store_pd(Y + 4 * np + i0, b0);                 \
    _mm256_store_pd(Y + 5 * np + i0, b1);                 \
    _mm256_store_pd(Y + 6 * np + i0, b2);                 \
    _mm256_store_pd(Y + 7 * np + i0, b3);                 \
  }
  for (long i0 = 0; i0 < np; i0 += 4) {  // L y = P b
    MT_LU_LOAD
    for (long p = 0; p < i0; ++p) MT_LU_UPDATE(p)
    lower_triangle(F, np, i0, a0, a1, a2, a3);
    if constexpr (Two) lower_triangle(F, np, i0, b0, b1, b2, b3);
    MT_LU_STORE
  }
  for (long i0 = np - 4; i0 >= 0; i0 -= 4) {  // U x = y
    MT_LU_LOAD
    for (long p = i0 + 4; p < np; ++p) MT_LU_UPDATE(p)
    upper_triangle(F, np, i0, a0, a1, a2, a3);
    if constexpr (Two) upper_triangle(F, np, i0, b0, b1, b2, b3);
    MT_LU_STORE
  }
#undef MT_LU_LOAD
#undef MT_LU_UPDATE
#undef MT_LU_STORE
}

// The LU solve: the factors padded to a multiple of 4 rows and columns with the identity,
// P B with zero rows, then L y = P b and U x = y by row blocks of 4 (lu_solve_packed), 8
// right-hand sides at a time (4 for the last ones). A block's update from the rows solved
// before it is vectorised over its 4 rows (independent sums, one per right-hand side); the
// 4 x 4 triangle on the diagonal over 4 right-hand sides, after a transpose. Padded rows
// stay 0 (their L and U rows are the identity's), so no row needs a test.
__attribute__((target("avx2,fma"))) void small_lu_solve_avx2(long n, const double* lu, long ldlu,
                                                             const int* source_row, long nrhs,
                                                             const double* B, long ldb, double* X,
                                                             long ldx) {
  alignas(32) double F[kPackRows * kPackRows];  // the factors, column p at F + p np
  alignas(32) double Y[8 * kPackRows];          // 8 right-hand sides, column c at Y + c np
  const long np = (n + 3) / 4 * 4;
  for (long p = 0; p < np; ++p) {
    double* col = F + p * np;
    if (p < n) std::copy(lu + p * ldlu, lu + p * ldlu + n, col);
    for (long i = p < n ? n : 0; i < np; ++i) col[i] = i == p ? 1.0 : 0.0;
  }
  for (long j0 = 0; j0 < nrhs; j0 += 8) {
    const long nc = std::min(8L, nrhs - j0), width = nc > 4 ? 8 : 4;
    for (long c = 0; c < width; ++c) {
      double* y = Y + c * np;
      if (c < nc) {
        const double* b = B + (j0 + c) * ldb;
        for (long i = 0; i < n; ++i) y[i] = b[source_row[i]];
        for (long i = n; i < np; ++i) y[i] = 0.0;
      } else {
        std::fill(y, y + np, 0.0);
      }
    }
    if (width == 8) lu_solve_packed<true>(F, np, Y);
    else lu_solve_packed<false>(F, np, Y);
    for (long c = 0; c < nc; ++c) std::copy(Y + c * np, Y + c * np + n, X + (j0 + c) * ldx);
  }
}

}  // namespace
#endif

bool small_gemm(long m, long n, long k, const double* A, long lda, bool transpose_a,
                const double* B, long ldb, bool transpose_b, double* C, long ldc, bool accumulate) {
#if defined(MT_HAVE_SMALL_KERNELS)
  if (kernel_isa() != KernelIsa::kAvx2Fma || m > kSmallMax || n > kSmallMax ||
      k > kSmallMax)
    return false;
  if (m == 0 || n == 0) return true;  // nothing to write (and A, B, C may be null)
  small_gemm_avx2(m, n, k, A, lda, transpose_a, B, ldb, transpose_b, C, ldc, accumulate);
  return true;
#else
  (void)m, (void)n, (void)k, (void)A, (void)lda, (void)transpose_a, (void)B, (void)ldb;
  (void)transpose_b, (void)C, (void)ldc, (void)accumulate;
  return false;
#endif
}

#if defined(MT_HAVE_SMALL_KERNELS)
namespace {

// Right-looking unblocked LU (dgetf2's order): per column the pivot, the row swap, the
// column scaled by the pivot's reciprocal (its division when tiny, as dgetf2), and the
// trailing columns' rank-1 update, 4 rows per FMA.
__attribute__((target("avx2,fma"))) void small_lu_factor_avx2(long n, double* a, long ld,
                                                              int* pivots) {
  const double tiny = std::numeric_limits<double>::min();
  for (long k = 0; k < n; ++k) {
    double* col = a + k * ld;
    long p = k;
    double best = std::abs(col[k]);
    for (long i = k + 1; i < n; ++i)
      if (std::abs(col[i]) > best) best = std::abs(col[i]), p = i;
    pivots[k] = int(p + 1);
    if (p != k)
      for (long j = 0; j < n; ++j) std::swap(a[j * ld + k], a[j * ld + p]);
    const double pivot = col[k];
    if (pivot == 0.0) continue;
    if (std::abs(pivot) >= tiny) {
      const double r = 1.0 / pivot;
      for (long i = k + 1; i < n; ++i) col[i] *= r;
    } else {
      for (long i = k + 1; i < n; ++i) col[i] /= pivot;
    }
    for (long j = k + 1; j < n; ++j) {
      double* cj = a + j * ld;
      const double t = cj[k];
      if (t == 0.0) continue;
      const __m256d tv = _mm256_set1_pd(t);
      long i = k + 1;
      for (; i + 4 <= n; i += 4)
        _mm256_storeu_pd(cj + i, _mm256_fnmadd_pd(_mm256_loadu_pd(col + i), tv, _mm256_loadu_pd(cj + i)));
      for (; i < n; ++i) cj[i] = std::fma(-col[i], t, cj[i]);
    }
  }
}

}  // namespace
#endif

bool small_lu_factor(long n, double* lu, long ldlu, int* pivots) {
#if defined(MT_HAVE_SMALL_KERNELS)
  if (kernel_isa() != KernelIsa::kAvx2Fma || n > kSmallMax) return false;
  small_lu_factor_avx2(n, lu, ldlu, pivots);
  return true;
#else
  (void)n, (void)lu, (void)ldlu, (void)pivots;
  return false;
#endif
}

bool small_lu_solve(long n, const double* lu, long ldlu, const int* source_row, long nrhs,
                    const double* B, long ldb, double* X, long ldx) {
#if defined(MT_HAVE_SMALL_KERNELS)
  if (kernel_isa() != KernelIsa::kAvx2Fma || n > kSmallMax) return false;
  if (n == 0 || nrhs == 0) return true;  // nothing to write (and the pointers may be null)
  small_lu_solve_avx2(n, lu, ldlu, source_row, nrhs, B, ldb, X, ldx);
  return true;
#else
  (void)n, (void)lu, (void)ldlu, (void)source_row, (void)nrhs, (void)B, (void)ldb, (void)X;
  (void)ldx;
  return false;
#endif
}

}  // namespace mt
