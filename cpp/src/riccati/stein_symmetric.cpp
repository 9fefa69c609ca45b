// SteinSolver's equations for a symmetric right-hand side C, whose solutions are symmetric:
// only the blocks (i, j) on and below the block diagonal are solved, each solved column of
// blocks mirrored into its row before the next needs it. With T = [T11 T12; 0 T22]:
//
//   T'YT - Y = C, Y = [Y11 Y21'; Y21 Y22]:
//     T11' Y11 T11 - Y11 = C11                                   (symmetric, recursively)
//     T22' Y21 T11 - Y21 = C21 - T12' (Y11 T11)                  (the general solve)
//     T22' Y22 T22 - Y22 = C22 - T12' Y11 T12 - F - F',  F = (Y21 T12)' T22
//   TZT' - Z = C, the mirror image from the last block, Z = [Z11 Z12; Z12' Z22]:
//     T22 Z22 T22' - Z22 = C22
//     T11 Z12 T22' - Z12 = C12 - T12 (Z22 T22')
//     T11 Z11 T11' - Z11 = C11 - T12 Z22 T12' - F - F',  F = T11 (Z12 T12')
//
// The sweeps below kSweepRows are the general ones (stein.cpp) restricted to the lower (or,
// for the adjoint, upper) blocks; the terms of the mirrored blocks, which the general sweep
// adds as it solves them, are added before the column's own blocks are solved.
#include <algorithm>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/riccati/stein.hpp"
#include "minimax_track/riccati/stein_detail.hpp"

namespace mt {

namespace {
// C's lower triangle copied into its upper one: the solves read whole diagonal blocks.
void symmetrize_from_lower(Mat& C) {
  for (long j = 0; j < C.cols(); ++j)
    for (long i = j + 1; i < C.rows(); ++i) C(j, i) = C(i, j);
}
}  // namespace

Mat SteinSolver::solve_symmetric_schur(Mat Y) const {
  if (T_.rows() == 0) return Mat(0, 0);
  symmetrize_from_lower(Y);
  solve_symmetric_range(Y, 0, blocks_.size());
  return Y;
}

Mat SteinSolver::solve_adjoint_symmetric_schur(Mat Z) const {
  if (T_.rows() == 0) return Mat(0, 0);
  symmetrize_from_lower(Z);
  solve_adjoint_symmetric_range(Z, 0, blocks_.size());
  return Z;
}

Mat SteinSolver::solve_symmetric(const Mat& C) const {
  if (T_.rows() == 0) return Mat(0, 0);
  return to_original(solve_symmetric_schur(to_schur(C)));
}

void SteinSolver::solve_symmetric_range(Mat& Y, std::size_t a0, std::size_t a1) const {
  const long r0 = blocks_[a0].start, r2 = end_of(a1);
  if (r2 - r0 <= stein_detail::kSweepRows || a1 - a0 < 2) return sweep_symmetric(Y, a0, a1);
  const std::size_t mid = middle_block(a0, a1);
  const long r1 = blocks_[mid].start, n1 = r1 - r0, n2 = r2 - r1;
  const auto T11 = T_.block(r0, r0, n1, n1), T12 = T_.block(r0, r1, n1, n2);
  const auto T22 = T_.block(r1, r1, n2, n2);
  solve_symmetric_range(Y, a0, mid);
  Mat W, V, F;
  gemm(Y.block(r0, r0, n1, n1), false, T11, false, W);
  gemm(T12, true, W, false, V);
  Y.block(r1, r0, n2, n1) -= V;
  solve_range(Y, mid, a1, a0, mid);
  Y.block(r0, r1, n1, n2) = Y.block(r1, r0, n2, n1).transpose();
  gemm(Y.block(r0, r0, n1, n1), false, T12, false, W);  // T12' Y11 T12
  gemm(T12, true, W, false, V);
  gemm(Y.block(r1, r0, n2, n1), false, T12, false, W);  // F = (Y21 T12)' T22
  gemm(W, true, T22, false, F);
  Y.block(r1, r1, n2, n2) -= V + F + F.transpose();
  solve_symmetric_range(Y, mid, a1);
}

void SteinSolver::solve_adjoint_symmetric_range(Mat& Z, std::size_t a0, std::size_t a1) const {
  const long r0 = blocks_[a0].start, r2 = end_of(a1);
  if (r2 - r0 <= stein_detail::kSweepRows || a1 - a0 < 2) return sweep_adjoint_symmetric(Z, a0, a1);
  const std::size_t mid = middle_block(a0, a1);
  const long r1 = blocks_[mid].start, n1 = r1 - r0, n2 = r2 - r1;
  const auto T11 = T_.block(r0, r0, n1, n1), T12 = T_.block(r0, r1, n1, n2);
  const auto T22 = T_.block(r1, r1, n2, n2);
  solve_adjoint_symmetric_range(Z, mid, a1);
  Mat W, V, F;
  gemm(Z.block(r1, r1, n2, n2), false, T22, true, W);
  gemm(T12, false, W, false, V);
  Z.block(r0, r1, n1, n2) -= V;
  solve_adjoint_range(Z, a0, mid, mid, a1);
  Z.block(r1, r0, n2, n1) = Z.block(r0, r1, n1, n2).transpose();
  gemm(Z.block(r1, r1, n2, n2), false, T12, true, W);  // T12 Z22 T12'
  gemm(T12, false, W, false, V);
  gemm(Z.block(r0, r1, n1, n2), false, T12, true, W);  // F = T11 (Z12 T12')
  gemm(T11, false, W, false, F);
  Z.block(r0, r0, n1, n1) -= V + F + F.transpose();
  solve_adjoint_symmetric_range(Z, a0, mid);
}

void SteinSolver::sweep_symmetric(Mat& Y, std::size_t a0, std::size_t a1) const {
  using stein_detail::axpy;
  using stein_detail::block_product;
  check_cancelled();
  const long r0 = blocks_[a0].start, r1 = end_of(a1), m = r1 - r0;
  Mat acc(m, 2), z(m, 2);
  PairLu scratch;
  for (std::size_t j = a0; j < a1; ++j) {
    const long c = blocks_[j].start, q = blocks_[j].size;
    if (c > r0) {
      // acc = Y(a, r0:c) T(r0:c, c:c+q) over every row: the solved columns are whole.
      acc.leftCols(q).setZero();
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < c; ++l) axpy(&acc(0, b), &Y(r0, l), T_(l, c + b), m);
      // Y(c:r1, j) -= (tril(T_aa') acc)(c:r1), by the columns of T' from row max(l, c)
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < r1; ++l) {
          const long from = std::max(l, c);
          axpy(&Y(from, c + b), &Tt_(from, l), -acc(l - r0, b), r1 - from);
        }
      for (std::size_t i = j; i < a1; ++i) {  // T' above its diagonal, from block j on
        const long s = blocks_[i].start;
        if (blocks_[i].size == 2)
          for (long b = 0; b < q; ++b) Y(s, c + b) -= T_(s + 1, s) * acc(s + 1 - r0, b);
      }
      // The mirrored blocks above (Y(r0:c, j)): T'(c:r1, r0:c) (Y(r0:c, j) T_jj).
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < c; ++l) z(l - r0, b) = block_product(Y, l, c, T_, c + b, q);
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < c; ++l) axpy(&Y(c, c + b), &Tt_(c, l), -z(l - r0, b), r1 - c);
    }
    for (std::size_t i = j; i < a1; ++i) {
      const long r = blocks_[i].start, p = blocks_[i].size;
      if (p == 1 && q == 1) {  // as in sweep
        const double y = Y(r, c) / pair(i, j, scratch).K[0][0];
        Y(r, c) = y;
        if (r + 1 < r1) axpy(&Y(r + 1, c), &Tt_(r + 1, r), -(y * T_(c, c)), r1 - r - 1);
        continue;
      }
      if (i == j) Y(r, r + 1) = Y(r + 1, r);  // the diagonal block's system, symmetric
      solve_pair(pair(i, j, scratch), &Y(r, c), Y.rows(), int(p), int(q), /*transposed=*/false);
      const long rest = r1 - r - p;
      if (rest > 0)
        for (long b = 0; b < q; ++b)
          for (long e = 0; e < p; ++e)
            axpy(&Y(r + p, c + b), &Tt_(r + p, r + e), -block_product(Y, r + e, c, T_, c + b, q), rest);
    }
    if (q == 2) Y(c, c + 1) = Y(c + 1, c);
    for (long b = 0; b < q; ++b)  // the column's blocks below, into its row
      for (long x = c + q; x < r1; ++x) Y(c + b, x) = Y(x, c + b);
  }
}

void SteinSolver::sweep_adjoint_symmetric(Mat& Z, std::size_t a0, std::size_t a1) const {
  using stein_detail::axpy;
  using stein_detail::block_product;
  check_cancelled();
  const long r0 = blocks_[a0].start, r1 = end_of(a1), m = r1 - r0;
  Mat acc(m, 2), z(m, 2);
  PairLu scratch;
  for (std::size_t j = a1; j-- > a0;) {
    const long c = blocks_[j].start, q = blocks_[j].size, e = c + q;  // rows r0:e are solved
    if (e < r1) {
      // acc = Z(a, e:r1) T(c:e, e:r1)' over every row: the solved columns are whole.
      acc.leftCols(q).setZero();
      for (long b = 0; b < q; ++b)
        for (long l = e; l < r1; ++l) axpy(&acc(0, b), &Z(r0, l), T_(c + b, l), m);
      // Z(r0:e, j) -= (triu(T_aa) acc)(r0:e), by the columns of T down to row min(l, e - 1)
      for (long b = 0; b < q; ++b)
        for (long l = r0; l < r1; ++l)
          axpy(&Z(r0, c + b), &T_(r0, l), -acc(l - r0, b), std::min(l + 1, e) - r0);
      for (std::size_t i = a0; i <= j; ++i) {  // T's subdiagonal, up to block j
        const long s = blocks_[i].start;
        if (blocks_[i].size == 2)
          for (long b = 0; b < q; ++b) Z(s + 1, c + b) -= T_(s + 1, s) * acc(s - r0, b);
      }
      // The mirrored blocks below (Z(e:r1, j)): T(r0:e, e:r1) (Z(e:r1, j) T_jj').
      for (long b = 0; b < q; ++b)
        for (long l = e; l < r1; ++l) z(l - e, b) = block_product(Z, l, c, Tt_, c + b, q);
      for (long b = 0; b < q; ++b)
        for (long l = e; l < r1; ++l) axpy(&Z(r0, c + b), &T_(r0, l), -z(l - e, b), e - r0);
    }
    for (std::size_t i = j + 1; i-- > a0;) {
      const long r = blocks_[i].start, p = blocks_[i].size;
      if (p == 1 && q == 1) {  // as in sweep_adjoint
        const double w = Z(r, c) / pair(i, j, scratch).K[0][0];
        Z(r, c) = w;
        if (r > r0) axpy(&Z(r0, c), &T_(r0, r), -(w * T_(c, c)), r - r0);
        continue;
      }
      if (i == j) Z(r, r + 1) = Z(r + 1, r);  // the diagonal block's system, symmetric
      solve_pair(pair(i, j, scratch), &Z(r, c), Z.rows(), int(p), int(q), /*transposed=*/true);
      if (r > r0)
        for (long b = 0; b < q; ++b)
          for (long f = 0; f < p; ++f)
            axpy(&Z(r0, c + b), &T_(r0, r + f), -block_product(Z, r + f, c, Tt_, c + b, q), r - r0);
    }
    if (q == 2) Z(c + 1, c) = Z(c, c + 1);
    for (long b = 0; b < q; ++b)  // the column's blocks above, into its row
      for (long x = r0; x < c; ++x) Z(c + b, x) = Z(x, c + b);
  }
}

}  // namespace mt
