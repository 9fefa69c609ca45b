#include "minimax_track/packed_matrix.hpp"

#include <algorithm>

namespace mt {

namespace {

#if defined(__GNUC__)
// 4 doubles; may_alias and aligned(8) make loads from a double* legal and alignment-free.
typedef double v4 __attribute__((vector_size(32), aligned(8), may_alias));

template <int B>
inline void kernel(const double* a, long n, const double* x, double* y) {
  v4 acc[B];
  for (int b = 0; b < B; ++b) acc[b] = v4{0.0, 0.0, 0.0, 0.0};
  for (long j = 0; j < n; ++j) {
    const double xj = x[j];
    const v4* c = reinterpret_cast<const v4*>(a + j * 4 * B);
    for (int b = 0; b < B; ++b) acc[b] += c[b] * xj;
  }
  for (int b = 0; b < B; ++b) *reinterpret_cast<v4*>(y + 4 * b) = acc[b];
}

constexpr int kMaxBlocks = 8;  // up to 32 rows in registers; larger falls back

#if defined(__x86_64__) && defined(__ELF__)
__attribute__((target_clones("avx2", "default")))
#endif
bool packed_gemv(const double* a, long blocks, long n, const double* x, double* y) {
  switch (blocks) {
    case 1: kernel<1>(a, n, x, y); return true;
    case 2: kernel<2>(a, n, x, y); return true;
    case 3: kernel<3>(a, n, x, y); return true;
    case 4: kernel<4>(a, n, x, y); return true;
    case 5: kernel<5>(a, n, x, y); return true;
    case 6: kernel<6>(a, n, x, y); return true;
    case 7: kernel<7>(a, n, x, y); return true;
    case 8: kernel<8>(a, n, x, y); return true;
    default: return false;
  }
}
#else
bool packed_gemv(const double*, long, long, const double*, double*) { return false; }
#endif

}  // namespace

PackedMatrix::PackedMatrix(const Mat& M)
    : rows_(M.rows()), cols_(M.cols()), blocks_((M.rows() + 3) / 4) {
  const long ld = 4 * blocks_;
  data_.assign(std::size_t(ld * std::max(cols_, 1L)), 0.0);
  for (long j = 0; j < cols_; ++j)
    for (long i = 0; i < rows_; ++i) data_[std::size_t(j * ld + i)] = M(i, j);
}

void PackedMatrix::apply(const double* x, double* y) const {
  if (packed_gemv(data_.data(), blocks_, cols_, x, y)) return;
  // Large or non-GCC: the same column-ordered sums, plainly.
  const long ld = 4 * blocks_;
  std::fill(y, y + ld, 0.0);
  for (long j = 0; j < cols_; ++j) {
    const double xj = x[j];
    const double* c = data_.data() + j * ld;
    for (long i = 0; i < ld; ++i) y[i] += c[i] * xj;
  }
}

}  // namespace mt
