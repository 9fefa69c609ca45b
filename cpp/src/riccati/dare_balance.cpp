#include "minimax_track/riccati/dare_balance.hpp"

#include <cmath>

#include "minimax_track/linalg/balance.hpp"

namespace mt {

namespace {

// The pencil's similarity diag(d) ties a state (scale d_i) to its costate (d_{n+i}) only
// when d_{n+i} = 1 / d_i: the geometric mean of the two wishes, rounded to a power of 2.
Vec tied_state_scales(const Vec& d, long n) {
  Vec t(n);
  for (long i = 0; i < n; ++i) {
    int ei = 0, ec = 0;
    std::frexp(d(i), &ei);
    std::frexp(d(n + i), &ec);
    t(i) = std::ldexp(1.0, int(std::lround(0.5 * double(ei - ec))));
  }
  return t;
}

}  // namespace

Vec sda_balancing_scales(const Mat& A, const Mat& G, const Mat& H) {
  const long n = A.rows();
  Mat M(2 * n, 2 * n);  // |H| + |J| of [A 0; -H I] - z [I G; 0 A'], its diagonal dropped
  M << A.cwiseAbs() + Mat::Identity(n, n), G.cwiseAbs(), H.cwiseAbs(),
      A.transpose().cwiseAbs() + Mat::Identity(n, n);
  M.diagonal().setZero();
  return tied_state_scales(balancing_scales(M), n);
}

Vec dare_balancing_scales(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S) {
  const long n = A.rows(), m = B.cols(), N = 2 * n + m;
  // |H| + |J| of the extended pencil, its diagonal dropped (balancing ignores it).
  Mat M = Mat::Zero(N, N);
  M.topLeftCorner(n, n) = A.cwiseAbs() + Mat::Identity(n, n);
  M.block(0, 2 * n, n, m) = B.cwiseAbs();
  M.block(n, 0, n, n) = Q.cwiseAbs();
  M.block(n, n, n, n) = A.transpose().cwiseAbs() + Mat::Identity(n, n);
  M.block(2 * n, n, m, n) = B.transpose().cwiseAbs();
  M.bottomRightCorner(m, m) = R.cwiseAbs();
  if (S.size()) {
    M.block(n, 2 * n, n, m) = S.cwiseAbs();
    M.block(2 * n, 0, m, n) = S.transpose().cwiseAbs();
  }
  M.diagonal().setZero();
  return tied_state_scales(balancing_scales(M), n);
}

}  // namespace mt
