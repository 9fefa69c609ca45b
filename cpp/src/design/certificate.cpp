#include "minimax_track/design/certificate.hpp"

#include <algorithm>

#include "minimax_track/analysis/hinf_norm.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

GameChannel game_channel(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Kx2,
                         const Mat& Cr, const Weights& w) {
  GameChannel g;
  g.A = phi - B * Kx2;
  // w = L' dd with Rd = L L': dd = L'^-1 w, so the input matrix is Bd L'^-1 = (L^-1 Bd')'.
  Cholesky rd(w.Rd);
  g.B = rd.solve_lower_rhs_transposed(Bd).transpose();
  // Q2 >= 0 may be singular: its symmetric square root from the eigen-decomposition.
  const SymmetricEigen q2 = symmetric_eigen(w.Q2, true, "Q2");
  const Mat Q2h =
      q2.vectors * q2.values.cwiseMax(0.0).cwiseSqrt().asDiagonal() * q2.vectors.transpose();
  Cholesky ru(w.Ru);
  g.C.resize(Cr.rows() + Kx2.rows(), phi.rows());
  g.C << Q2h * Cr, -ru.upper_times(Kx2);
  return g;
}

double game_l2_gain(const GameChannel& g) {
  return hinf_norm(g.A, g.B, g.C, Mat::Zero(g.C.rows(), g.B.cols())).norm;
}

}  // namespace mt
