#include "minimax_track/riccati/stein.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/error.hpp"

namespace mt {

namespace {

// A diagonal block of the quasi-triangular factor (1 x 1, or 2 x 2 for a complex pair).
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;

// y with K y = r for order N <= 4, by Gaussian elimination with complete pivoting (as
// LAPACK's dlasy2 solves these small Sylvester systems), on the stack: the Stein solves
// call this once per pair of diagonal blocks, so at n ~ 14 a general dynamic-size LU here
// was a quarter of a Riccati solve's verification (issue 14). A zero pivot gives Inf/NaN,
// as the scalar division would.
void solve_small(double K[4][4], double r[4], int N, double y[4]) {
  int col[4] = {0, 1, 2, 3};
  for (int k = 0; k < N; ++k) {
    int pi = k, pj = k;
    double best = -1.0;
    for (int i = k; i < N; ++i)
      for (int j = k; j < N; ++j)
        if (std::abs(K[i][j]) > best) best = std::abs(K[i][j]), pi = i, pj = j;
    if (pi != k) {
      for (int j = 0; j < N; ++j) std::swap(K[k][j], K[pi][j]);
      std::swap(r[k], r[pi]);
    }
    if (pj != k) {
      for (int i = 0; i < N; ++i) std::swap(K[i][k], K[i][pj]);
      std::swap(col[k], col[pj]);
    }
    for (int i = k + 1; i < N; ++i) {
      const double f = K[i][k] / K[k][k];
      for (int j = k + 1; j < N; ++j) K[i][j] -= f * K[k][j];
      r[i] -= f * r[k];
    }
  }
  double z[4];
  for (int k = N - 1; k >= 0; --k) {
    double t = r[k];
    for (int j = k + 1; j < N; ++j) t -= K[k][j] * z[j];
    z[k] = t / K[k][k];
  }
  for (int k = 0; k < N; ++k) y[col[k]] = z[k];
}

// Y with Ma Y Mb - Y = rhs for blocks of order <= 2: vec(Ma Y Mb) = (Mb' kron Ma) vec(Y),
// a linear system of order <= 4. Its eigenvalues are lambda(Ma) lambda(Mb) - 1 (never 0
// when solvable()); a singular one gives Inf/NaN, as the scalar division would.
Small small_stein(const Small& Ma, const Small& Mb, const Small& rhs) {
  const int p = int(Ma.rows()), q = int(Mb.rows());
  if (p == 1 && q == 1) return Small::Constant(1, 1, rhs(0, 0) / (Ma(0, 0) * Mb(0, 0) - 1.0));
  double K[4][4], r[4], y[4];
  for (int b = 0; b < q; ++b)
    for (int d = 0; d < q; ++d)
      for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j) K[b * p + i][d * p + j] = Mb(d, b) * Ma(i, j) - (b * p + i == d * p + j);
  for (int b = 0; b < q; ++b)
    for (int i = 0; i < p; ++i) r[b * p + i] = rhs(i, b);
  solve_small(K, r, p * q, y);
  Small Y(p, q);
  for (int b = 0; b < q; ++b)
    for (int i = 0; i < p; ++i) Y(i, b) = y[b * p + i];
  return Y;
}

}  // namespace

SteinSolver::SteinSolver(const Mat& S, bool allow_singular) {
  const long n = S.rows();
  if (n == 0) return;
  if (!real_schur(S, T_, U_))  // LAPACK's when the run-time BLAS is loaded (blas.hpp)
    throw Error(ErrorCode::kBreakdown, "Stein equation: the Schur form of the closed loop failed");
  Tt_ = T_.transpose();  // solve() walks T by rows: contiguous as the columns of T'
  // Diagonal blocks: 2 x 2 where the subdiagonal is nonzero (Eigen splits real pairs).
  lambda_.resize(n);
  for (long i = 0; i < n;) {
    if (i + 1 < n && T_(i + 1, i) != 0.0) {
      const double p = 0.5 * (T_(i, i) + T_(i + 1, i + 1));
      const double q = 0.5 * (T_(i, i) - T_(i + 1, i + 1));
      const double im = std::sqrt(std::max(0.0, -(q * q + T_(i, i + 1) * T_(i + 1, i))));
      lambda_(i) = {p, im};
      lambda_(i + 1) = {p, -im};
      blocks_.push_back({i, 2});
      i += 2;
    } else {
      lambda_(i) = T_(i, i);
      blocks_.push_back({i, 1});
      i += 1;
    }
  }
  // The operator W -> S'WS - W has eigenvalues conj(lambda_i) lambda_j - 1.
  double smallest = std::numeric_limits<double>::infinity();
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      smallest = std::min(smallest, std::abs(std::conj(lambda_(i)) * lambda_(j) - 1.0));
  solvable_ = smallest > 64 * std::numeric_limits<double>::epsilon();
  if (!solvable_ && !allow_singular)
    throw Error(ErrorCode::kBreakdown,
                "Stein equation is singular: the closed loop has eigenvalues with "
                "lambda_i conj(lambda_j) = 1 (distance " + fmt(smallest) + ")");
}

Mat SteinSolver::solve(const Mat& C) const {
  if (T_.rows() == 0) return Mat(0, 0);
  return U_ * solve_schur(U_.transpose() * C * U_) * U_.transpose();
}

Mat SteinSolver::solve_adjoint(const Mat& C) const {
  if (T_.rows() == 0) return Mat(0, 0);
  return U_ * solve_adjoint_schur(U_.transpose() * C * U_) * U_.transpose();
}

Mat SteinSolver::solve_schur(Mat Y) const {
  const long n = T_.rows();
  if (n == 0) return Mat(0, 0);
  // T'YT - Y = C by column blocks j (Bartels-Stewart / Kitagawa on the real Schur form):
  //   T' Y_j T_jj - Y_j = C_j - T' sum_{l<j} Y_l T_lj,
  // then by row blocks i of the lower quasi-triangular T', each an order <= 4 system, the
  // solved block updating the rows below in place.
  Mat acc(n, 2);
  for (const Block& bj : blocks_) {
    const long c = bj.start, q = bj.size;
    auto Yj = Y.middleCols(c, q);
    if (c > 0) {
      auto a = acc.leftCols(q);
      a.noalias() = Y.leftCols(c) * T_.block(0, c, c, q);
      Yj.noalias() -= Tt_.triangularView<Eigen::Lower>() * a;
      // T' has T's subdiagonal above its diagonal (the 2 x 2 blocks' lower entries).
      for (const Block& b : blocks_)
        if (b.size == 2) Yj.row(b.start) -= T_(b.start + 1, b.start) * a.row(b.start + 1);
    }
    const Small Tjj = T_.block(c, c, q, q);
    for (const Block& bi : blocks_) {
      const long r = bi.start, p = bi.size;
      const Small Z = small_stein(T_.block(r, r, p, p).transpose(), Tjj, Yj.middleRows(r, p));
      Yj.middleRows(r, p) = Z;
      const long rest = n - r - p;
      if (rest > 0) Yj.bottomRows(rest).noalias() -= Tt_.block(r + p, r, rest, p) * (Z * Tjj);
    }
  }
  return Y;
}

Mat SteinSolver::solve_adjoint_schur(Mat Z) const {
  const long n = T_.rows();
  if (n == 0) return Mat(0, 0);
  // T Z T' - Z = C from the last column block:
  //   T Z_j T_jj' - Z_j = C_j - T sum_{l>j} Z_l T_jl',
  // then by row blocks of the upper quasi-triangular T from the bottom.
  Mat acc(n, 2);
  for (auto bj = blocks_.rbegin(); bj != blocks_.rend(); ++bj) {
    const long c = bj->start, q = bj->size, k = n - c - q;
    auto Zj = Z.middleCols(c, q);
    if (k > 0) {
      auto a = acc.leftCols(q);
      a.noalias() = Z.rightCols(k) * T_.block(c, c + q, q, k).transpose();
      Zj.noalias() -= T_.triangularView<Eigen::Upper>() * a;
      for (const Block& b : blocks_)
        if (b.size == 2) Zj.row(b.start + 1) -= T_(b.start + 1, b.start) * a.row(b.start);
    }
    const Small Tjj_t = T_.block(c, c, q, q).transpose();
    for (auto bi = blocks_.rbegin(); bi != blocks_.rend(); ++bi) {
      const long r = bi->start, p = bi->size;
      const Small W = small_stein(T_.block(r, r, p, p), Tjj_t, Zj.middleRows(r, p));
      Zj.middleRows(r, p) = W;
      if (r > 0) Zj.topRows(r).noalias() -= T_.block(0, r, r, p) * (W * Tjj_t);
    }
  }
  return Z;
}

}  // namespace mt
