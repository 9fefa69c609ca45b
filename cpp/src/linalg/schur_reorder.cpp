#include "minimax_track/linalg/schur_reorder.hpp"

#include <utility>

namespace mt {

void schur_swap_adjacent(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, long k) {
  using Cplx = std::complex<double>;
  const long n = T.rows();
  const Cplx t11 = T(k, k), t22 = T(k + 1, k + 1);
  Eigen::Vector2cd v(T(k, k + 1), t22 - t11);
  const double nv = v.norm();
  if (nv == 0.0) return;  // equal eigenvalues, nothing to order
  v /= nv;
  Eigen::Matrix2cd G;
  G << v(0), -std::conj(v(1)), v(1), std::conj(v(0));
  T.block(k, k, 2, n - k) = (G.adjoint() * T.block(k, k, 2, n - k)).eval();
  T.block(0, k, k + 2, 2) = (T.block(0, k, k + 2, 2) * G).eval();
  U.middleCols(k, 2) = (U.middleCols(k, 2) * G).eval();
  T(k + 1, k) = 0.0;
  T(k, k) = t22;
  T(k + 1, k + 1) = t11;
}

long schur_move_to_end(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, std::vector<bool> selected) {
  const long n = T.rows();
  long end = n;  // [end, n) holds the selected entries moved so far
  for (long i = n - 1; i >= 0; --i) {
    if (!selected[i]) continue;
    for (long j = i; j < end - 1; ++j) {
      schur_swap_adjacent(T, U, j);
      std::vector<bool>::swap(selected[j], selected[j + 1]);
    }
    --end;
  }
  return n - end;
}

long schur_move_to_front(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, const std::vector<bool>& selected) {
  long top = 0;  // [0, top) holds the selected entries moved so far
  for (long i = 0; i < T.rows(); ++i) {
    if (!selected[i]) continue;
    for (long j = i; j > top; --j) schur_swap_adjacent(T, U, j - 1);
    ++top;
  }
  return top;
}

}  // namespace mt
