#include "minimax_track/riccati/dare_control.hpp"

#include <cmath>
#include <limits>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/riccati/stein.hpp"

namespace mt {

DareEvaluation evaluate_dare(const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
                             const Mat& S, const Mat& X) {
  DareEvaluation ev;
  // The products by gemm (the small kernels or the BLAS, linalg/blas.hpp).
  const Mat XA = matmul(X, false, A, false), XB = matmul(X, false, B, false);
  Mat N = matmul(B, true, XA, false);  // B'XA + S'
  if (S.size()) N += S.transpose();
  Mat Rg = R + matmul(B, true, XB, false);
  Rg = 0.5 * (Rg + Rg.transpose()).eval();
  Lu lu(Rg);
  const double rc = Rg.size() ? lu.rcond() : 1.0;
  ev.gain_condition = 1.0 / std::max(rc, 1e-300);
  if (!(rc > std::numeric_limits<double>::epsilon())) {
    ev.residual = std::numeric_limits<double>::infinity();
    return ev;
  }
  ev.K = Rg.size() ? Mat(lu.solve(N)) : Mat::Zero(0, A.cols());
  ev.Ac = A - matmul(B, false, ev.K, false);
  const Mat AXA = matmul(A, true, XA, false);
  const Mat NK = matmul(N, true, ev.K, false);
  ev.residual_matrix = AXA - NK + Q - X;
  ev.residual_matrix = 0.5 * (ev.residual_matrix + ev.residual_matrix.transpose()).eval();
  double denom = Q.norm() + AXA.norm() + NK.norm();
  if (denom == 0.0) denom = 1.0;
  ev.residual = ev.residual_matrix.norm() / denom;
  if (!std::isfinite(ev.residual)) ev.residual = std::numeric_limits<double>::infinity();
  return ev;
}

Mat newton_step(const DareEvaluation& ev, const Mat& X, const SteinSolver& stein) {
  Mat dX = stein.solve_symmetric(-ev.residual_matrix);  // the residual is symmetrised
  Mat Xn = X + dX;
  return 0.5 * (Xn + Xn.transpose());
}

}  // namespace mt
