#include "minimax_track/design/finite_horizon.hpp"

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

FiniteHorizon finite_horizon(const Design& D, const Mat& B, const Mat& Ru, const Mat& dr) {
  const long n = D.phi.rows();
  check_shape(B, "B", n, -1);
  check_shape(Ru, "Ru", B.cols(), B.cols());
  check_shape(dr, "dr", -1, D.Hr.cols());
  check_finite(dr, "dr");
  const long N = dr.rows() - 1;
  if (N < 1) throw Error(ErrorCode::kShape, "dr must have at least 2 rows (N >= 1), got " +
                                                std::to_string(dr.rows()));
  const Mat In = Mat::Identity(n, n);
  const Mat QH = D.Q * D.Hr;
  Cholesky Ru_llt(Ru);
  FiniteHorizon fh;
  fh.P.assign(N + 1, Mat());
  fh.Kx2.assign(N, Mat());
  fh.s.resize(N + 1, n);
  fh.feedforward.resize(N, B.cols());
  fh.P[N] = D.Q;
  fh.s.row(N) = (QH * dr.row(N).transpose()).transpose();
  for (long k = N - 1; k >= 0; --k) {
    const Mat& Pn = fh.P[k + 1];
    Mat W = In + Pn * D.M;  // I + P_{k+1} M
    Lu lu(W);
    if (!(lu.rcond() > 1e-14))
      throw Error(ErrorCode::kBreakdown, "I + P_k M is singular at k = " + std::to_string(k + 1) +
                                             " (reciprocal condition " + fmt(lu.rcond()) + ")");
    Mat WiP = lu.solve(Pn);  // (I + P M)^-1 P, symmetric in exact arithmetic
    Mat Pk = D.Q + D.phi.transpose() * WiP * D.phi;
    fh.P[k] = 0.5 * (Pk + Pk.transpose());
    Vec Wis = lu.solve_vector(fh.s.row(k + 1).transpose());
    fh.s.row(k) = (QH * dr.row(k).transpose() + D.phi.transpose() * Wis).transpose();
    fh.Kx2[k] = Ru_llt.solve(B.transpose() * WiP * D.phi);
    fh.feedforward.row(k) = Ru_llt.solve_vector(B.transpose() * Wis).transpose();
    if (!all_finite(fh.P[k]))
      throw Error(ErrorCode::kBreakdown, "finite-horizon recursion overflowed at k = " +
                                             std::to_string(k));
  }
  return fh;
}

}  // namespace mt
