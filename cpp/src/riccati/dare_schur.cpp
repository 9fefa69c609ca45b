#include "minimax_track/riccati/dare_schur.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/schur_reorder.hpp"

namespace mt {

namespace {

using Cplx = std::complex<double>;

}  // namespace

PencilSolution dare_pencil(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S) {
  const long n = A.rows(), m = B.cols();
  // Columns of the extended pencil that multiply u: [B; -S; R]. Their range holds the m
  // infinite eigenvalues; its orthogonal complement compresses the pencil to 2n x 2n.
  Mat Cc = Mat::Identity(2 * n + m, 2 * n);  // (2n + m) x 2n, orthonormal complement
  if (m > 0) {  // (Eigen's QR of a matrix without columns is not defined)
    // The rank, which decides "no solution", is tested with each block and then each column
    // scaled by a power of 2 to max |entry| ~ 1 (exact; the rank does not change): relative
    // to the stack's norm, a B of 1e150 graded over 1e+-50 was "rank 1 < m = 2" beside R = I,
    // and R + B'XB is I at X = 0. A v that each block nearly annihilates relative to its own
    // size, in any scaling of the inputs, is what makes R + B'XB singular for every X. Also no
    // squared column norm over- or underflows (R = 1e200 was "rank 0").
    const Mat Sm = S.size() ? Mat(-S) : Mat::Zero(n, m);
    Mat Zb(2 * n + m, m);
    Zb << B, Sm, R;
    auto unit = [](Mat M) {
      scale_by_power_of_two(M, -magnitude_exponent(M));
      return M;
    };
    Zb.topRows(n) = unit(Zb.topRows(n));
    Zb.middleRows(n, n) = unit(Zb.middleRows(n, n));
    Zb.bottomRows(m) = unit(Zb.bottomRows(m));
    for (long j = 0; j < m; ++j) Zb.col(j) = unit(Zb.col(j));
    Eigen::ColPivHouseholderQR<Mat> rank_qr(Zb);
    rank_qr.setThreshold(1e3 * std::numeric_limits<double>::epsilon());
    if (rank_qr.rank() < m)
      throw Error(ErrorCode::kAssumption,
                  "[B; -S; R] has rank " + std::to_string(rank_qr.rank()) + " < m = " + std::to_string(m) +
                      ": R + B'XB is singular for every X, the DARE has no solution");
    // The compression needs the range of the stack itself (the pencil's columns), each
    // column scaled by a power of 2 (exact; the range does not change, where scaling rows
    // would change it): R = diag(1, 1e-30) beside B = [1 0] failed as one scale.
    Mat Z(2 * n + m, m);
    Z << B, Sm, R;
    for (long j = 0; j < m; ++j) Z.col(j) = unit(Z.col(j));
    Eigen::ColPivHouseholderQR<Mat> qr(Z);
    Cc = Mat(qr.householderQ()).rightCols(2 * n);
  }

  Mat L(2 * n + m, 2 * n), M(2 * n + m, 2 * n);
  L.setZero();
  M.setZero();
  L.topLeftCorner(n, n) = A;
  L.block(n, 0, n, n) = -Q;
  L.block(n, n, n, n).setIdentity();
  if (S.size()) L.bottomLeftCorner(m, n) = S.transpose();
  M.topLeftCorner(n, n).setIdentity();
  M.block(n, n, n, n) = A.transpose();
  M.bottomRightCorner(m, n) = -B.transpose();
  const Mat Lc = Cc.transpose() * L, Mc = Cc.transpose() * M;

  // Cayley transform with the better conditioned of L +- M (singular only when -+1 is an
  // eigenvalue of the pencil, i.e. one on the unit circle).
  Lu plus(Lc + Mc), minus(Lc - Mc);
  const double rp = plus.rcond(), rm = minus.rcond();
  PencilSolution sol;
  sol.transform_condition = 1.0 / std::max(std::max(rp, rm), 1e-300);
  if (!(std::max(rp, rm) > std::numeric_limits<double>::epsilon()))
    throw Error(ErrorCode::kNoSolution,
                "no stabilising solution: the symplectic pencil has eigenvalues at both +1 and -1 "
                "(on the unit circle) or is singular (reciprocal condition of L +- M " +
                    fmt(std::max(rp, rm)) + ")");
  const bool use_plus = rp >= rm;
  const double s = use_plus ? 1.0 : -1.0;
  Mat W = use_plus ? Mat(plus.solve(Lc - Mc)) : Mat(minus.solve(Lc + Mc));
  // eigenvalue of W: mu = (lambda - s) / (lambda + s); |lambda| < 1 <=> Re mu < 0.
  if (!all_finite(W))  // the rcond test passed, yet the solve overflowed
    throw Error(ErrorCode::kBreakdown,
                "the Cayley-transformed pencil overflowed (reciprocal condition of L " +
                    std::string(use_plus ? "+" : "-") + " M " + fmt(std::max(rp, rm)) + ")");

  CMat T, U;
  if (!complex_schur(W, T, U))  // LAPACK's when the run-time BLAS is loaded (blas.hpp)
    throw Error(ErrorCode::kBreakdown, "the Schur form of the Cayley-transformed pencil did not converge");
  const long N = 2 * n;
  std::vector<bool> stable(N);
  for (long k = 0; k < N; ++k) stable[k] = T(k, k).real() < 0.0;
  const long top = schur_move_to_front(T, U, stable);
  // The pencil eigenvalues lambda = s (1 + mu) / (1 - mu), for the message and the gap.
  sol.circle_gap = std::numeric_limits<double>::infinity();
  long closest = 0;
  for (long k = 0; k < N; ++k) {
    const Cplx mu = T(k, k);
    const Cplx lam = s * (1.0 + mu) / (1.0 - mu);
    const double gap = std::abs(std::abs(lam) - 1.0);
    if (std::isfinite(gap) && gap < sol.circle_gap) {
      sol.circle_gap = gap;
      closest = k;
    }
  }
  if (top != n) {
    const Cplx mu = T(closest, closest);
    throw Error(ErrorCode::kNoSolution,
                "no stabilising solution: the symplectic pencil has " + std::to_string(top) +
                    " eigenvalues inside the unit circle, not n = " + std::to_string(n) +
                    " (eigenvalues on the circle: the closest is " +
                    fmt(Cplx(s * (1.0 + mu) / (1.0 - mu))) + ")");
  }
  const CMat U1 = U.topLeftCorner(n, n), U2 = U.bottomLeftCorner(n, n);
  ComplexLu lu1(U1.transpose());
  const double r1 = n ? lu1.rcond() : 1.0;
  sol.basis_condition = 1.0 / std::max(r1, 1e-300);
  if (!(r1 > std::numeric_limits<double>::epsilon()))
    throw Error(ErrorCode::kNoSolution,
                "no stabilising solution: the stable deflating subspace has no [I; X] basis "
                "(reciprocal condition of U1 " + fmt(r1) + "), the solution is unbounded");
  const CMat Xc = lu1.solve_rhs_transposed(U2).transpose();
  const double imag = Xc.imag().norm(), real = Xc.real().norm();
  // A poorly determined subspace (eigenvalues near the circle) leaves an imaginary part;
  // the real part is refined and verified by the caller, so only nonsense is refused here.
  if (!(imag <= 0.1 * std::max(real, 1e-300)))
    throw Error(ErrorCode::kNotVerified,
                "the stable subspace gave a complex solution: ||Im X|| / ||Re X|| = " +
                    fmt(imag / std::max(real, 1e-300)));
  sol.X = 0.5 * (Xc.real() + Xc.real().transpose());
  return sol;
}

}  // namespace mt
