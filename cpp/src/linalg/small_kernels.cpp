#include "minimax_track/linalg/small_kernels.hpp"

#include <algorithm>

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


// The LU solve, 4 right-hand sides at a time: P B padded with zero rows to a multiple of 4,
// then L y = P b and U x = y by row blocks of 4. A block's update from the rows solved
// before it is vectorised over its 4 rows (4 independent sums, one per right-hand side);
// the 4 x 4 triangle on the diagonal is solved by scalars. Padded rows stay 0 and are
// never divided by.
__attribute__((target("avx2,fma"))) void small_lu_solve_avx2(long n, const double* lu, long ldlu,
                                                             const int* source_row, long nrhs,
                                                             const double* B, long ldb, double* X,
                                                             long ldx) {
  alignas(32) double F[kPackRows * kSmallMax];  // the factors, column p at F + p np
  alignas(32) double Y[4 * kPackRows];          // 4 right-hand sides, column c at Y + c np
  const long np = (n + 3) / 4 * 4;
  for (long p = 0; p < n; ++p) {
    std::copy(lu + p * ldlu, lu + p * ldlu + n, F + p * np);
    for (long i = n; i < np; ++i) F[p * np + i] = 0.0;
  }
  for (long j0 = 0; j0 < nrhs; j0 += 4) {
    const long nc = std::min(4L, nrhs - j0);
    for (long c = 0; c < 4; ++c)
      for (long i = 0; i < np; ++i)
        Y[c * np + i] = c < nc && i < n ? B[source_row[i] + (j0 + c) * ldb] : 0.0;
    for (long i0 = 0; i0 < np; i0 += 4) {  // L y = P b
      __m256d acc[4];
      for (int c = 0; c < 4; ++c) acc[c] = _mm256_loadu_pd(Y + c * np + i0);
      for (long p = 0; p < i0; ++p) {
        const __m256d l = _mm256_loadu_pd(F + p * np + i0);
        for (int c = 0; c < 4; ++c)
          acc[c] = _mm256_fnmadd_pd(l, _mm256_broadcast_sd(Y + c * np + p), acc[c]);
      }
      for (int c = 0; c < 4; ++c) _mm256_storeu_pd(Y + c * np + i0, acc[c]);
      for (long r = 1; r < 4 && i0 + r < n; ++r)
        for (long c = 0; c < 4; ++c) {
          double t = Y[c * np + i0 + r];
          for (long q = 0; q < r; ++q) t -= F[(i0 + q) * np + i0 + r] * Y[c * np + i0 + q];
          Y[c * np + i0 + r] = t;
        }
    }
    for (long i0 = np - 4; i0 >= 0; i0 -= 4) {  // U x = y
      __m256d acc[4];
      for (int c = 0; c < 4; ++c) acc[c] = _mm256_loadu_pd(Y + c * np + i0);
      for (long p = i0 + 4; p < n; ++p) {
        const __m256d u = _mm256_loadu_pd(F + p * np + i0);
        for (int c = 0; c < 4; ++c)
          acc[c] = _mm256_fnmadd_pd(u, _mm256_broadcast_sd(Y + c * np + p), acc[c]);
      }
      for (int c = 0; c < 4; ++c) _mm256_storeu_pd(Y + c * np + i0, acc[c]);
      for (long r = std::min(3L, n - 1 - i0); r >= 0; --r)
        for (long c = 0; c < 4; ++c) {
          double t = Y[c * np + i0 + r];
          for (long q = r + 1; q < 4 && i0 + q < n; ++q)
            t -= F[(i0 + q) * np + i0 + r] * Y[c * np + i0 + q];
          Y[c * np + i0 + r] = t / F[(i0 + r) * np + i0 + r];
        }
    }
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
  small_gemm_avx2(m, n, k, A, lda, transpose_a, B, ldb, transpose_b, C, ldc, accumulate);
  return true;
#else
  (void)m, (void)n, (void)k, (void)A, (void)lda, (void)transpose_a, (void)B, (void)ldb;
  (void)transpose_b, (void)C, (void)ldc, (void)accumulate;
  return false;
#endif
}

bool small_lu_solve(long n, const double* lu, long ldlu, const int* source_row, long nrhs,
                    const double* B, long ldb, double* X, long ldx) {
#if defined(MT_HAVE_SMALL_KERNELS)
  if (kernel_isa() != KernelIsa::kAvx2Fma || n > kSmallMax) return false;
  small_lu_solve_avx2(n, lu, ldlu, source_row, nrhs, B, ldb, X, ldx);
  return true;
#else
  (void)n, (void)lu, (void)ldlu, (void)source_row, (void)nrhs, (void)B, (void)ldb, (void)X;
  (void)ldx;
  return false;
#endif
}

}  // namespace mt
