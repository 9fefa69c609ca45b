#include "minimax_track/sim/wide_matrix.hpp"

#include <algorithm>

namespace mt {

namespace {

#if defined(__GNUC__)
typedef double v4 __attribute__((vector_size(32), aligned(8), may_alias));

// y[0 .. R) for R <= 4 rows of a (row-major, leading dimension ld, n columns): per row two v4 partial
// sums over groups of 8 columns, then the remaining columns one by one, then the lanes and
// partial sums added in a fixed order. always_inline: see packed_matrix.cpp.
template <int R>
__attribute__((always_inline)) inline void rows_kernel(const double* a, long ld, long n,
                                                       const double* x, double* y) {
  v4 acc[R][2];
  for (int i = 0; i < R; ++i) acc[i][0] = acc[i][1] = v4{0.0, 0.0, 0.0, 0.0};
  long j = 0;
  for (; j + 8 <= n; j += 8) {
    const v4 x0 = *reinterpret_cast<const v4*>(x + j);
    const v4 x1 = *reinterpret_cast<const v4*>(x + j + 4);
    for (int i = 0; i < R; ++i) {
      acc[i][0] += *reinterpret_cast<const v4*>(a + i * ld + j) * x0;
      acc[i][1] += *reinterpret_cast<const v4*>(a + i * ld + j + 4) * x1;
    }
  }
  for (int i = 0; i < R; ++i) {
    const v4 s = acc[i][0] + acc[i][1];
    double t = (s[0] + s[1]) + (s[2] + s[3]);
    for (long k = j; k < n; ++k) t += a[i * ld + k] * x[k];
    y[i] = t;
  }
}

#define MT_ROWS_SWITCH                                  \
  for (long i0 = 0; i0 < rows; i0 += 4) {               \
    const double* ai = a + i0 * ld;                         \
    switch (std::min(4L, rows - i0)) {                      \
      case 1: rows_kernel<1>(ai, ld, n, x, y + i0); break;  \
      case 2: rows_kernel<2>(ai, ld, n, x, y + i0); break;  \
      case 3: rows_kernel<3>(ai, ld, n, x, y + i0); break;  \
      default: rows_kernel<4>(ai, ld, n, x, y + i0); break; \
    }                                                       \
  }

using RowsFn = void (*)(const double*, long, long, long, const double*, double*);

void rows_gemv_baseline(const double* a, long rows, long ld, long n, const double* x,
                        double* y) {
  MT_ROWS_SWITCH
}

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) void rows_gemv_avx2(const double* a, long rows, long ld,
                                                        long n, const double* x, double* y) {
  MT_ROWS_SWITCH
}

RowsFn choose_rows_gemv() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? rows_gemv_avx2
                                                                         : rows_gemv_baseline;
}
#else
RowsFn choose_rows_gemv() { return rows_gemv_baseline; }
#endif
#undef MT_ROWS_SWITCH

void rows_gemv(const double* a, long rows, long ld, long n, const double* x, double* y) {
  static const RowsFn chosen = choose_rows_gemv();
  chosen(a, rows, ld, n, x, y);
}
#define MT_HAVE_ROWS_KERNEL 1
#endif

}  // namespace

WideMatrix::WideMatrix(const Mat& M)
    : rows_(M.rows()), cols_(M.cols()), ld_((M.cols() + 7) / 8 * 8) {
  data_.assign(std::size_t(rows_ * ld_ + 8), 0.0);
  offset_ = aligned_offset(data_.data());
  for (long i = 0; i < rows_; ++i)
    for (long j = 0; j < cols_; ++j) data_[std::size_t(offset_ + i * ld_ + j)] = M(i, j);
}

void WideMatrix::apply(const double* x, double* y) const {
#ifdef MT_HAVE_ROWS_KERNEL
  rows_gemv(data_.data() + offset_, rows_, ld_, cols_, x, y);
#else
  for (long i = 0; i < rows_; ++i) {
    double t = 0.0;
    for (long j = 0; j < cols_; ++j) t += data_[std::size_t(offset_ + i * ld_ + j)] * x[j];
    y[i] = t;
  }
#endif
}

}  // namespace mt
