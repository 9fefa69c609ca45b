#include "minimax_track/sim/packed_matrix.hpp"

#include <algorithm>

#include "minimax_track/linalg/isa.hpp"

namespace mt {

namespace {

#if defined(__GNUC__)
// 4 doubles; may_alias and aligned(8) make loads from a double* legal and alignment-free.
typedef double v4 __attribute__((vector_size(32), aligned(8), may_alias));

// y[0 .. 4(B-1) + last) = A x for one panel of B blocks (column-major, leading dimension
// 4B; the last block has `last` = 1..4 real rows, and only those are stored), with S
// independent partial sums (columns j = s mod S go to sum s): the loop is latency-bound
// otherwise, each column one dependent add. always_inline is needed: out of line GCC
// builds the template for baseline x86-64, not for the AVX2 function below, and the
// vectors spill to the stack.
template <int B, int S>
__attribute__((always_inline)) inline void kernel(const double* a, long n, const double* x,
                                                  double* y, int last) {
  v4 acc[S][B];
  for (int s = 0; s < S; ++s)
    for (int b = 0; b < B; ++b) acc[s][b] = v4{0.0, 0.0, 0.0, 0.0};
  long j = 0;
  for (; j + S <= n; j += S)
    for (int s = 0; s < S; ++s) {
      const double xj = x[j + s];
      const v4* c = reinterpret_cast<const v4*>(a + (j + s) * 4 * B);
      for (int b = 0; b < B; ++b) acc[s][b] += c[b] * xj;
    }
  for (; j < n; ++j) {
    const double xj = x[j];
    const v4* c = reinterpret_cast<const v4*>(a + j * 4 * B);
    for (int b = 0; b < B; ++b) acc[0][b] += c[b] * xj;
  }
  for (int b = 0; b < B; ++b) {
    v4 sum = acc[0][b];
    for (int s = 1; s < S; ++s) sum += acc[s][b];
    if (b < B - 1 || last == 4) {
      *reinterpret_cast<v4*>(y + 4 * b) = sum;
    } else {
      for (int i = 0; i < last; ++i) y[4 * b + i] = sum[i];
    }
  }
}

// The same products for L lanes at once (several simulations in lockstep): lane l's rows
// [4 b0, 4 (b0 + Bs)) of one panel (leading dimension ld), with exactly kernel<B, S>'s
// sums for those rows (the same partial sums, in the same order, so the same bits); only
// the loads of the panel are shared. Bs S L accumulators stay within 12 of the 16 AVX
// registers (the AVX2 build; the baseline one spills, as kernel does), so a panel is done in
// slices of Bs blocks.
template <int Bs, int S, int L>
__attribute__((always_inline)) inline void kernel_lanes(const double* a, long ld, long n,
                                                        const double* const* x, double* const* y,
                                                        long row0, long rows) {
  v4 acc[L][S][Bs];
  for (int l = 0; l < L; ++l)
    for (int s = 0; s < S; ++s)
      for (int b = 0; b < Bs; ++b) acc[l][s][b] = v4{0.0, 0.0, 0.0, 0.0};
  long j = 0;
  for (; j + S <= n; j += S)
    for (int s = 0; s < S; ++s) {
      const v4* c = reinterpret_cast<const v4*>(a + (j + s) * ld);
      for (int l = 0; l < L; ++l) {
        const double xj = x[l][j + s];
        for (int b = 0; b < Bs; ++b) acc[l][s][b] += c[b] * xj;
      }
    }
  for (; j < n; ++j) {
    const v4* c = reinterpret_cast<const v4*>(a + j * ld);
    for (int l = 0; l < L; ++l) {
      const double xj = x[l][j];
      for (int b = 0; b < Bs; ++b) acc[l][0][b] += c[b] * xj;
    }
  }
  for (int l = 0; l < L; ++l)
    for (int b = 0; b < Bs; ++b) {
      v4 sum = acc[l][0][b];
      for (int s = 1; s < S; ++s) sum += acc[l][s][b];
      const long i0 = row0 + 4 * b, count = std::min(4L, rows - 4 * b);
      if (count == 4) *reinterpret_cast<v4*>(y[l] + i0) = sum;
      else for (long i = 0; i < count; ++i) y[l][i0 + i] = sum[i];
    }
}

constexpr int lane_slice(int S, int L) { return 12 / (S * L) > 0 ? 12 / (S * L) : 1; }

// One panel of `blocks` blocks (its real rows: `rows`) for L lanes, in slices.
template <int S, int L>
__attribute__((always_inline)) inline void panel_lanes(const double* a, int blocks, long n,
                                                       const double* const* x, double* const* y,
                                                       long rows) {
  constexpr int kSlice = lane_slice(S, L);
  const long ld = 4L * blocks;
  for (int b0 = 0; b0 < blocks; b0 += kSlice) {
    const double* slice = a + 4 * b0;
    const long r0 = 4L * b0, left = rows - r0;
    switch (std::min(kSlice, blocks - b0)) {
      case 1: kernel_lanes<1, S, L>(slice, ld, n, x, y, r0, left); break;
      case 2: if constexpr (kSlice >= 2) kernel_lanes<2, S, L>(slice, ld, n, x, y, r0, left); break;
      case 3: if constexpr (kSlice >= 3) kernel_lanes<3, S, L>(slice, ld, n, x, y, r0, left); break;
      case 4: if constexpr (kSlice >= 4) kernel_lanes<4, S, L>(slice, ld, n, x, y, r0, left); break;
      case 5: if constexpr (kSlice >= 5) kernel_lanes<5, S, L>(slice, ld, n, x, y, r0, left); break;
      default: if constexpr (kSlice >= 6) kernel_lanes<6, S, L>(slice, ld, n, x, y, r0, left); break;
    }
  }
}

// The dispatch over panel heights, for one instruction set. Two partial sums while both
// sets of accumulators fit in the 16 AVX registers (the baseline build, where a v4 is two
// SSE registers, spills some of them: it is the fallback, not the tuned path). The lanes
// take the same S for the same panel height (their sums must be the single kernel's).
#define MT_PANEL_SWITCH                                 \
  switch (blocks) {                                     \
    case 1: kernel<1, 2>(a, n, x, y, last); return;     \
    case 2: kernel<2, 2>(a, n, x, y, last); return;     \
    case 3: kernel<3, 2>(a, n, x, y, last); return;     \
    case 4: kernel<4, 2>(a, n, x, y, last); return;     \
    case 5: kernel<5, 2>(a, n, x, y, last); return;     \
    case 6: kernel<6, 2>(a, n, x, y, last); return;     \
    case 7: kernel<7, 1>(a, n, x, y, last); return;     \
    default: kernel<8, 1>(a, n, x, y, last); return;    \
  }
#define MT_PANEL_LANES                                                      \
  const long rows = 4L * (blocks - 1) + last;                               \
  if (lanes == 4) {                                                         \
    if (blocks <= 6) panel_lanes<2, 4>(a, blocks, n, x, y, rows);           \
    else panel_lanes<1, 4>(a, blocks, n, x, y, rows);                       \
  } else {                                                                  \
    if (blocks <= 6) panel_lanes<2, 2>(a, blocks, n, x, y, rows);           \
    else panel_lanes<1, 2>(a, blocks, n, x, y, rows);                       \
  }

using PanelFn = void (*)(const double*, int, long, const double*, double*, int);
using LanesFn = void (*)(const double*, int, long, const double* const*, double* const*, int,
                         int);

void panel_gemv_baseline(const double* a, int blocks, long n, const double* x, double* y,
                         int last) {
  MT_PANEL_SWITCH
}
void panel_lanes_baseline(const double* a, int blocks, long n, const double* const* x,
                          double* const* y, int last, int lanes) {
  MT_PANEL_LANES
}

// The kernels of one instruction set: apply and apply_lanes must use the same one (their
// results agree bit for bit only then).
struct Kernels {
  PanelFn one;
  LanesFn lanes;
};

#if defined(__x86_64__)
// AVX2 with FMA (AVX2 alone has no FMA and leaves a multiply and a dependent add per
// column), chosen at run time so that the binary stays portable (GCC >= 6, Clang).
__attribute__((target("avx2,fma"))) void panel_gemv_avx2(const double* a, int blocks, long n,
                                                         const double* x, double* y, int last) {
  MT_PANEL_SWITCH
}
__attribute__((target("avx2,fma"))) void panel_lanes_avx2(const double* a, int blocks, long n,
                                                          const double* const* x,
                                                          double* const* y, int last, int lanes) {
  MT_PANEL_LANES
}

Kernels choose_kernels() {
  if (kernel_isa() == KernelIsa::kAvx2Fma) return {panel_gemv_avx2, panel_lanes_avx2};
  return {panel_gemv_baseline, panel_lanes_baseline};
}
#else
Kernels choose_kernels() { return {panel_gemv_baseline, panel_lanes_baseline}; }
#endif
#undef MT_PANEL_SWITCH
#undef MT_PANEL_LANES

// Chosen on first use (a function-local static: safe whatever the order in which
// translation units are initialised).
const Kernels& kernels() {
  static const Kernels chosen = choose_kernels();
  return chosen;
}
#define MT_HAVE_PANEL_KERNEL 1
#endif

}  // namespace

PackedMatrix::PackedMatrix(const Mat& M)
    : rows_(M.rows()), cols_(M.cols()), blocks_((M.rows() + 3) / 4) {
  data_.assign(std::size_t(4 * blocks_ * std::max(cols_, 1L)), 0.0);
  for (long p0 = 0; p0 < blocks_; p0 += kPanelBlocks) {
    const long pb = std::min(kPanelBlocks, blocks_ - p0), ld = 4 * pb;
    double* panel = data_.data() + 4 * p0 * cols_;
    for (long j = 0; j < cols_; ++j)
      for (long i = 0; i < ld && 4 * p0 + i < rows_; ++i)
        panel[j * ld + i] = M(4 * p0 + i, j);
  }
}

void PackedMatrix::apply(const double* x, double* y) const {
  for (long p0 = 0; p0 < blocks_; p0 += kPanelBlocks) {
    const long pb = std::min(kPanelBlocks, blocks_ - p0);
    const long rows = std::min(4 * pb, rows_ - 4 * p0);  // real rows of this panel
    const double* panel = data_.data() + 4 * p0 * cols_;
    double* out = y + 4 * p0;
#ifdef MT_HAVE_PANEL_KERNEL
    kernels().one(panel, int(pb), cols_, x, out, int(rows - 4 * (pb - 1)));
#else
    // Non-GCC compilers: column-ordered sums, plainly.
    const long ld = 4 * pb;
    std::fill(out, out + rows, 0.0);
    for (long j = 0; j < cols_; ++j)
      for (long i = 0; i < rows; ++i) out[i] += panel[j * ld + i] * x[j];
#endif
  }
}

void PackedMatrix::apply_lanes(const double* const* x, double* const* y, int lanes) const {
#ifdef MT_HAVE_PANEL_KERNEL
  for (int l0 = 0; l0 < lanes;) {
    const int group = lanes - l0 >= 4 ? 4 : lanes - l0 >= 2 ? 2 : 1;
    if (group == 1) {
      apply(x[l0], y[l0]);
    } else {
      const double* xs[4];
      double* ys[4];
      for (long p0 = 0; p0 < blocks_; p0 += kPanelBlocks) {
        const long pb = std::min(kPanelBlocks, blocks_ - p0);
        const long rows = std::min(4 * pb, rows_ - 4 * p0);
        for (int l = 0; l < group; ++l) xs[l] = x[l0 + l], ys[l] = y[l0 + l] + 4 * p0;
        kernels().lanes(data_.data() + 4 * p0 * cols_, int(pb), cols_, xs, ys,
                        int(rows - 4 * (pb - 1)), group);
      }
    }
    l0 += group;
  }
#else
  for (int l = 0; l < lanes; ++l) apply(x[l], y[l]);
#endif
}

}  // namespace mt
