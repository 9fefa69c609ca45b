#include "minimax_track/riccati/lqr.hpp"

#include <cmath>
#include <utility>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

LqrResult riccati_gain(const Mat& A, const Mat& B, const Mat& R, const Mat& S, const Mat& X) {
  LqrResult res;
  res.S = X;
  const Mat BtX = B.transpose() * X;
  Mat rhs = BtX * A;
  if (S.size() != 0) rhs += S.transpose();
  const Mat W = R + BtX * B;
  const Lu lu(W);
  res.K = B.cols() == 0 ? Mat(0, A.rows()) : Mat(lu.solve(rhs));
  const Mat closed = A - B * res.K;
  if (!all_finite(res.K) || !all_finite(closed))
    throw Error(ErrorCode::kNotVerified,
                "the gain (R + B'XB)^-1 (B'XA + S') of the verified Riccati solution is not "
                "finite: R + B'XB is singular or the products overflow (max |X_ij| = " +
                    fmt(X.cwiseAbs().maxCoeff()) + ")");
  res.E = eigenvalues(closed, "A - B K");
  const double radius = spectral_radius_of(res.E);
  if (!(radius < 1.0))
    throw Error(ErrorCode::kNotVerified,
                "the gain of the verified Riccati solution does not stabilise: spectral radius "
                "of A - B K = " + fmt(radius, 17) + " (R + B'XB has reciprocal condition "
                "estimate " + fmt(lu.rcond()) + ")");
  return res;
}

LqrResult dare_and_gain(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S,
                        const DareOptions& opt) {
  DareResult solved = solve_dare(A, B, Q, R, S, opt);
  LqrResult res;
  const Eigen::VectorXcd& E = solved.closed_loop_eigenvalues;
  if (E.size() == A.rows() && solved.gain.rows() == B.cols() && all_finite(solved.gain) &&
      spectral_radius_of(E) < 1.0) {
    // The gain whose closed loop the solver verified, and that loop's eigenvalues from the
    // Schur form it already computed: no second solve, no second eigenvalue problem.
    res.S = solved.X;
    res.K = solved.gain;
    res.E = E;
  } else {
    res = riccati_gain(A, B, R, S, solved.X);  // computes and checks them itself, or says why
  }
  res.dare = std::move(solved);
  return res;
}

LqrResult dlqr(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& N,
               const DareOptions& opt) {
  check_square(A, "A");
  check_finite(A, "A");
  check_shape(B, "B", A.rows(), -1);
  check_finite(B, "B");
  check_shape(Q, "Q", A.rows(), A.rows());
  check_psd(Q, "Q");
  check_shape(R, "R", B.cols(), B.cols());
  check_pd(R, "R");
  if (N.size() != 0) {
    check_shape(N, "N", A.rows(), B.cols());
    check_finite(N, "N");
    check_psd(Q - N * Cholesky(R).solve_rhs_transposed(N), "Q - N R^-1 N'");
  }
  return dare_and_gain(A, B, Q, R, N, opt);
}

}  // namespace mt
