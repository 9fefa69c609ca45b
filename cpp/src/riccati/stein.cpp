#include "minimax_track/riccati/stein.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/stein_detail.hpp"

namespace mt {

using stein_detail::axpy;
using stein_detail::block_product;
using stein_detail::kSweepRows;

namespace {
// Pairs of diagonal blocks whose factors are kept (blocks^2 of them, 168 bytes each: 0.69 MB
// at this limit); above it the O(n^3) sweeps dominate and the factors are made per use.
constexpr std::size_t kCachedBlocks = 64;
}  // namespace

// The pairs' systems K y = r (order N <= 4) by Gaussian elimination with complete pivoting
// (as LAPACK's dlasy2 solves these small Sylvester systems), on the stack: at n ~ 14 a
// general dynamic-size LU here was a quarter of a Riccati solve's verification (issue 14).
// Each pair is factored once, in the constructor, and serves every solve and, transposed,
// every adjoint solve (a verified DARE makes three). A zero pivot gives Inf/NaN, as the
// scalar division would.

// The factors of Mb' kron Ma - I, the matrix of Ma Y Mb - Y = R for blocks of order <= 2
// (vec(Ma Y Mb) = (Mb' kron Ma) vec(Y)); its eigenvalues are lambda(Ma) lambda(Mb) - 1.
SteinSolver::PairLu SteinSolver::factor_pair(const Small& Ma, const Small& Mb) {
  PairLu f;
  const int p = int(Ma.rows()), q = int(Mb.rows()), N = p * q;
  f.N = N;
  for (int b = 0; b < q; ++b)
    for (int d = 0; d < q; ++d)
      for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j) f.K[b * p + i][d * p + j] = Mb(d, b) * Ma(i, j) - (b * p + i == d * p + j);
  auto& K = f.K;
  for (int k = 0; k < N; ++k) f.col[k] = k;
  for (int k = 0; k < N; ++k) {
    int pi = k, pj = k;
    double best = -1.0;
    for (int i = k; i < N; ++i)
      for (int j = k; j < N; ++j)
        if (std::abs(K[i][j]) > best) best = std::abs(K[i][j]), pi = i, pj = j;
    f.row[k] = pi;
    if (pi != k)
      for (int j = 0; j < N; ++j) std::swap(K[k][j], K[pi][j]);
    if (pj != k) {
      for (int i = 0; i < N; ++i) std::swap(K[i][k], K[i][pj]);
      std::swap(f.col[k], f.col[pj]);
    }
    for (int i = k + 1; i < N; ++i) {
      K[i][k] /= K[k][k];
      for (int j = k + 1; j < N; ++j) K[i][j] -= K[i][k] * K[k][j];
    }
  }
  return f;
}

// Y with Ma Y Mb - Y = R (transposed: the system of K', i.e. Ma' Y Mb' - Y = R), from the
// pair's factors P K Q = L U: K y = r is L U Q' y = P r, K' y = r is U' L' P y = Q' r.
// In place: the p x q block at y (leading dimension ld) holds R and receives Y.
void SteinSolver::solve_pair(const PairLu& f, double* yb, long ld, int p, int q, bool transposed) {
  const int N = f.N;
  const auto& K = f.K;
  double r[4] = {}, z[4] = {};  // zeroed: GCC cannot see that N = p q bounds every read
  for (int b = 0; b < q; ++b)
    for (int i = 0; i < p; ++i) r[b * p + i] = yb[i + b * ld];
  double y[4] = {};
  if (N == 1) {
    y[0] = r[0] / K[0][0];
  } else if (!transposed) {
    for (int k = 0; k < N; ++k) std::swap(r[k], r[f.row[k]]);  // P r (the multipliers moved
    for (int k = 0; k < N; ++k)                                  // with their rows), L w = P r
      for (int i = k + 1; i < N; ++i) r[i] -= K[i][k] * r[k];
    for (int k = N - 1; k >= 0; --k) {
      double t = r[k];
      for (int j = k + 1; j < N; ++j) t -= K[k][j] * z[j];
      z[k] = t / K[k][k];
    }
    for (int k = 0; k < N; ++k) y[f.col[k]] = z[k];
  } else {
    for (int k = 0; k < N; ++k) {  // U' w = Q' r
      double t = r[f.col[k]];
      for (int j = 0; j < k; ++j) t -= K[j][k] * z[j];
      z[k] = t / K[k][k];
    }
    for (int k = N - 1; k >= 0; --k)  // L' v = w
      for (int j = k + 1; j < N; ++j) z[k] -= K[j][k] * z[j];
    for (int k = N - 1; k >= 0; --k) std::swap(z[k], z[f.row[k]]);  // y = P' v
    for (int k = 0; k < N; ++k) y[k] = z[k];
  }
  for (int b = 0; b < q; ++b)
    for (int i = 0; i < p; ++i) yb[i + b * ld] = y[b * p + i];
}

SteinSolver::PairLu SteinSolver::factor_blocks(std::size_t bi, std::size_t bj) const {
  const Block &a = blocks_[bi], &b = blocks_[bj];
  if (a.size == 1 && b.size == 1) {  // two real eigenvalues: factor_pair's one entry, directly
    PairLu f;
    f.N = 1;
    f.K[0][0] = T_(b.start, b.start) * T_(a.start, a.start) - 1.0;
    f.row[0] = f.col[0] = 0;
    return f;
  }
  return factor_pair(T_.block(a.start, a.start, a.size, a.size).transpose(),
                     T_.block(b.start, b.start, b.size, b.size));
}

const SteinSolver::PairLu& SteinSolver::pair(std::size_t bi, std::size_t bj,
                                             PairLu& scratch) const {
  if (pair_lu_.empty()) return scratch = factor_blocks(bi, bj);
  return pair_lu_[bi * blocks_.size() + bj];  // (by reference: 168 bytes per block pair)
}

SteinSolver::SteinSolver(const Mat& S, bool allow_singular, SteinBasis basis) : basis_(basis) {
  const long n = S.rows();
  if (n == 0) return;
  // LAPACK's above kFrancisMaxSize when the run-time BLAS is loaded (blas.hpp)
  if (!(basis == SteinBasis::kOriginal ? real_schur(S, T_, U_) : real_schur(S, T_)))
    throw Error(ErrorCode::kBreakdown, "Stein equation: the Schur form of the closed loop failed");
  Tt_ = T_.transpose();  // solve() walks T by rows: contiguous as the columns of T'
  // Diagonal blocks: 2 x 2 where the subdiagonal is nonzero (Eigen splits real pairs).
  lambda_ = schur_eigenvalues(T_);
  for (long i = 0; i < n;) {
    const long size = i + 1 < n && T_(i + 1, i) != 0.0 ? 2 : 1;
    blocks_.push_back({i, size});
    i += size;
  }
  // The operator W -> S'WS - W has eigenvalues conj(lambda_i) lambda_j - 1. Compared
  // squared (std::norm): std::abs's hypot on all n^2 of them was 8 % of this constructor.
  double smallest_sq = std::numeric_limits<double>::infinity();
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      smallest_sq = std::min(smallest_sq, std::norm(std::conj(lambda_(i)) * lambda_(j) - 1.0));
  const double smallest = std::sqrt(smallest_sq);
  solvable_ = smallest > 64 * std::numeric_limits<double>::epsilon();
  if (!solvable_ && !allow_singular)
    throw Error(ErrorCode::kBreakdown,
                "Stein equation is singular: the closed loop has eigenvalues with "
                "lambda_i conj(lambda_j) = 1 (distance " + fmt(smallest) + ")");
  const std::size_t nb = blocks_.size();
  if (nb <= kCachedBlocks) {
    pair_lu_.reserve(nb * nb);
    for (std::size_t bi = 0; bi < nb; ++bi)
      for (std::size_t bj = 0; bj < nb; ++bj) pair_lu_.push_back(factor_blocks(bi, bj));
  }
}

void SteinSolver::require_vectors() const {
  if (basis_ != SteinBasis::kOriginal)
    throw Error(ErrorCode::kInvalidOption,
                "Stein solver: made with SteinBasis::kSchurOnly, it has no Schur vectors U "
                "(only the Schur-basis solves)");
}

Mat SteinSolver::solve(const Mat& C) const {
  if (T_.rows() == 0) return Mat(0, 0);
  return to_original(solve_schur(to_schur(C)));
}

Mat SteinSolver::solve_adjoint(const Mat& C) const {
  if (T_.rows() == 0) return Mat(0, 0);
  return to_original(solve_adjoint_schur(to_schur(C)));
}

Mat SteinSolver::to_schur(const Mat& C) const {
  require_vectors();
  return matmul(matmul(U_, true, C, false), false, U_, false);
}

Mat SteinSolver::to_original(const Mat& Y) const {
  require_vectors();
  return matmul(matmul(U_, false, Y, false), false, U_, true);
}

std::size_t SteinSolver::middle_block(std::size_t b0, std::size_t b1) const {
  // The block boundary nearest the middle of the rows of [b0, b1), strictly inside.
  const long half = (blocks_[b0].start + end_of(b1)) / 2;
  std::size_t m = b0 + 1;
  while (m + 1 < b1 && blocks_[m].start < half) ++m;
  return m;
}

SteinSolver::Split SteinSolver::split_of(std::size_t a0, std::size_t a1, std::size_t b0,
                                         std::size_t b1) const {
  // Swept when both sides are at most kSweepRows (or single blocks); else the longer side
  // is halved (the columns when they tie, or when only they have two blocks).
  const long m = end_of(a1) - blocks_[a0].start, k = end_of(b1) - blocks_[b0].start;
  if (std::max(m, k) <= kSweepRows || (a1 - a0 < 2 && b1 - b0 < 2)) return {Split::kSweep, 0};
  if (k >= m && b1 - b0 >= 2) return {Split::kColumns, middle_block(b0, b1)};
  return {Split::kRows, middle_block(a0, a1)};
}

Mat SteinSolver::solve_schur(Mat Y) const {
  if (T_.rows() == 0) return Mat(0, 0);
  solve_range(Y, 0, blocks_.size(), 0, blocks_.size());
  return Y;
}

Mat SteinSolver::solve_adjoint_schur(Mat Z) const {
  if (T_.rows() == 0) return Mat(0, 0);
  solve_adjoint_range(Z, 0, blocks_.size(), 0, blocks_.size());
  return Z;
}

// T_aa' Y T_bb - Y = C on the rows a and columns b (T_aa' is lower quasi-triangular):
//   columns split, b = (1, 2):  T_aa' Y_1 T_11 - Y_1 = C_1, then
//                               T_aa' Y_2 T_22 - Y_2 = C_2 - T_aa' (Y_1 T_12);
//   rows split, a = (1, 2):     T_11' Y_1 T_bb - Y_1 = C_1, then
//                               T_22' Y_2 T_bb - Y_2 = C_2 - T_12' (Y_1 T_bb).
// The products run in gemm (T's zeros below the diagonal included: twice the flops of a
// triangular product, at the kernels' speed rather than an axpy's).
void SteinSolver::solve_range(Mat& Y, std::size_t a0, std::size_t a1, std::size_t b0,
                              std::size_t b1) const {
  const Split split = split_of(a0, a1, b0, b1);
  if (split.kind == Split::kSweep) return sweep(Y, a0, a1, b0, b1);
  const long r0 = blocks_[a0].start, m = end_of(a1) - r0;
  const long c0 = blocks_[b0].start, k = end_of(b1) - c0;
  Mat W, V;
  if (split.kind == Split::kColumns) {
    const std::size_t bm = split.mid;
    const long c1 = blocks_[bm].start, k1 = c1 - c0, k2 = end_of(b1) - c1;
    solve_range(Y, a0, a1, b0, bm);
    gemm(Y.block(r0, c0, m, k1), false, T_.block(c0, c1, k1, k2), false, W);
    gemm(T_.block(r0, r0, m, m), true, W, false, V);
    Y.block(r0, c1, m, k2) -= V;
    solve_range(Y, a0, a1, bm, b1);
  } else {
    const std::size_t am = split.mid;
    const long r1 = blocks_[am].start, m1 = r1 - r0, m2 = end_of(a1) - r1;
    solve_range(Y, a0, am, b0, b1);
    gemm(Y.block(r0, c0, m1, k), false, T_.block(c0, c0, k, k), false, W);
    gemm(T_.block(r0, r1, m1, m2), true, W, false, V);
    Y.block(r1, c0, m2, k) -= V;
    solve_range(Y, am, a1, b0, b1);
  }
}

// T_aa Z T_bb' - Z = C (T_aa upper quasi-triangular), the mirror image: the last half first,
//   columns split:  T_aa Z_2 T_22' - Z_2 = C_2, then T_aa Z_1 T_11' - Z_1 = C_1 - T_aa (Z_2 T_12');
//   rows split:     T_22 Z_2 T_bb' - Z_2 = C_2, then T_11 Z_1 T_bb' - Z_1 = C_1 - T_12 (Z_2 T_bb').
void SteinSolver::solve_adjoint_range(Mat& Z, std::size_t a0, std::size_t a1, std::size_t b0,
                                      std::size_t b1) const {
  const Split split = split_of(a0, a1, b0, b1);
  if (split.kind == Split::kSweep) return sweep_adjoint(Z, a0, a1, b0, b1);
  const long r0 = blocks_[a0].start, m = end_of(a1) - r0;
  const long c0 = blocks_[b0].start, k = end_of(b1) - c0;
  Mat W, V;
  if (split.kind == Split::kColumns) {
    const std::size_t bm = split.mid;
    const long c1 = blocks_[bm].start, k1 = c1 - c0, k2 = end_of(b1) - c1;
    solve_adjoint_range(Z, a0, a1, bm, b1);
    gemm(Z.block(r0, c1, m, k2), false, T_.block(c0, c1, k1, k2), true, W);
    gemm(T_.block(r0, r0, m, m), false, W, false, V);
    Z.block(r0, c0, m, k1) -= V;
    solve_adjoint_range(Z, a0, a1, b0, bm);
  } else {
    const std::size_t am = split.mid;
    const long r1 = blocks_[am].start, m1 = r1 - r0, m2 = end_of(a1) - r1;
    solve_adjoint_range(Z, am, a1, b0, b1);
    gemm(Z.block(r1, c0, m2, k), false, T_.block(c0, c0, k, k), true, W);
    gemm(T_.block(r0, r1, m1, m2), false, W, false, V);
    Z.block(r0, c0, m1, k) -= V;
    solve_adjoint_range(Z, a0, am, b0, b1);
  }
}

void SteinSolver::sweep(Mat& Y, std::size_t a0, std::size_t a1, std::size_t b0,
                        std::size_t b1) const {
  check_cancelled();  // a solve at n = 700 is ~0.1 s; each sweep is at most 32 x 32 blocks
  // By column blocks j (Bartels-Stewart / Kitagawa on the real Schur form):
  //   T_aa' Y_j T_jj - Y_j = C_j - T_aa' sum_{l<j} Y_l T_lj,
  // then by row blocks i of the lower quasi-triangular T_aa', each an order <= 4 system, the
  // solved block updating the rows below in place.
  const long r0 = blocks_[a0].start, r1 = end_of(a1), m = r1 - r0, c0 = blocks_[b0].start;
  Mat acc(m, 2);
  PairLu scratch;
  for (std::size_t j = b0; j < b1; ++j) {
    const long c = blocks_[j].start, q = blocks_[j].size;
    if (c > c0) {
      acc.leftCols(q).setZero();  // acc = Y(a, c0:c) T(c0:c, c:c+q)
      for (long b = 0; b < q; ++b)
        for (long l = c0; l < c; ++l) axpy(&acc(0, b), &Y(r0, l), T_(l, c + b), m);
      // Y_j -= tril(T_aa') acc, by the columns of T' (rows l..r1 of column l)
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < r1; ++l) axpy(&Y(l, c + b), &Tt_(l, l), -acc(l - r0, b), r1 - l);
      // T' has T's subdiagonal above its diagonal (the 2 x 2 blocks' lower entries).
      for (std::size_t i = a0; i < a1; ++i) {
        const long s = blocks_[i].start;
        if (blocks_[i].size == 2)
          for (long b = 0; b < q; ++b) Y(s, c + b) -= T_(s + 1, s) * acc(s + 1 - r0, b);
      }
    }
    for (std::size_t i = a0; i < a1; ++i) {
      const long r = blocks_[i].start, p = blocks_[i].size;
      if (p == 1 && q == 1) {  // two real eigenvalues: solve_pair and the update, unrolled
        const double z = Y(r, c) / pair(i, j, scratch).K[0][0];
        Y(r, c) = z;
        if (r + 1 < r1) axpy(&Y(r + 1, c), &Tt_(r + 1, r), -(z * T_(c, c)), r1 - r - 1);
        continue;
      }
      solve_pair(pair(i, j, scratch), &Y(r, c), Y.rows(), int(p), int(q), /*transposed=*/false);
      const long rest = r1 - r - p;
      if (rest > 0)  // the rows below: Y_j(r+p:r1, :) -= T'(r+p:r1, r:r+p) Z T_jj
        for (long b = 0; b < q; ++b)
          for (long e = 0; e < p; ++e)
            axpy(&Y(r + p, c + b), &Tt_(r + p, r + e), -block_product(Y, r + e, c, T_, c + b, q), rest);
    }
  }
}

void SteinSolver::sweep_adjoint(Mat& Z, std::size_t a0, std::size_t a1, std::size_t b0,
                                std::size_t b1) const {
  check_cancelled();
  // From the last column block:
  //   T_aa Z_j T_jj' - Z_j = C_j - T_aa sum_{l>j} Z_l T_jl',
  // then by row blocks of the upper quasi-triangular T_aa from the bottom.
  const long r0 = blocks_[a0].start, r1 = end_of(a1), m = r1 - r0, c1 = end_of(b1);
  Mat acc(m, 2);
  PairLu scratch;
  for (std::size_t j = b1; j-- > b0;) {
    const long c = blocks_[j].start, q = blocks_[j].size;
    if (c + q < c1) {
      acc.leftCols(q).setZero();  // acc = Z(a, c+q:c1) T(c:c+q, c+q:c1)'
      for (long b = 0; b < q; ++b)
        for (long l = c + q; l < c1; ++l) axpy(&acc(0, b), &Z(r0, l), T_(c + b, l), m);
      // Z_j -= triu(T_aa) acc, by the columns of T (rows r0..l of column l)
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < r1; ++l) axpy(&Z(r0, c + b), &T_(r0, l), -acc(l - r0, b), l - r0 + 1);
      for (std::size_t i = a0; i < a1; ++i) {
        const long s = blocks_[i].start;
        if (blocks_[i].size == 2)
          for (long b = 0; b < q; ++b) Z(s + 1, c + b) -= T_(s + 1, s) * acc(s - r0, b);
      }
    }
    for (std::size_t i = a1; i-- > a0;) {
      const long r = blocks_[i].start, p = blocks_[i].size;
      if (p == 1 && q == 1) {  // as in sweep
        const double w = Z(r, c) / pair(i, j, scratch).K[0][0];
        Z(r, c) = w;
        if (r > r0) axpy(&Z(r0, c), &T_(r0, r), -(w * T_(c, c)), r - r0);
        continue;
      }
      // T_rr W T_jj' - W: the transpose of the forward pair's system (Tjj' kron T_rr' - I)
      solve_pair(pair(i, j, scratch), &Z(r, c), Z.rows(), int(p), int(q), /*transposed=*/true);
      if (r > r0)  // the rows above: Z_j(r0:r, :) -= T(r0:r, r:r+p) W T_jj'
        for (long b = 0; b < q; ++b)
          for (long e = 0; e < p; ++e)
            axpy(&Z(r0, c + b), &T_(r0, r + e), -block_product(Z, r + e, c, Tt_, c + b, q), r - r0);
    }
  }
}

}  // namespace mt
