#include "minimax_track/analysis/circle_split.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/modes.hpp"
#include "minimax_track/linalg/schur_reorder.hpp"

namespace mt {

namespace {

using cd = std::complex<double>;

// Invariance of a computed subspace, relative to ||A||: the Schur vectors are backward
// stable (~eps n ||A||), so 1e-8 only fails when the reordering lost the subspace.
constexpr double kInvariance = 1e-8;
// [Qo, Qs] above this condition number: the outer and stable subspaces are too close to
// decouple (an outer and a stable mode nearly coalescing).
constexpr double kMaxCondition = 1e12;

// A real orthonormal basis of the invariant subspace of the eigenvalues with
// (|lambda| >= bound) == outer: the leading Schur vectors after moving them first, made
// real (the set is closed under conjugation, so span[Re U1, Im U1] has their number as
// its dimension).
Mat invariant_subspace(const Mat& A, CMat T, CMat U, double bound, bool outer) {
  const long n = A.rows();
  std::vector<bool> selected(n);
  for (long i = 0; i < n; ++i) selected[i] = (std::abs(T(i, i)) >= bound) == outer;
  const long k = schur_move_to_front(T, U, selected);
  if (k == 0) return Mat(n, 0);
  Mat M(n, 2 * k);
  M << U.leftCols(k).real(), U.leftCols(k).imag();
  Mat Q = svd(M, Eigen::ComputeThinU).U.leftCols(k);
  const double res = (A * Q - Q * (Q.transpose() * A * Q)).stableNorm();
  if (!(res <= kInvariance * std::max(1.0, A.stableNorm())))
    throw Error(ErrorCode::kNotVerified,
                std::string("split_at_circle: the ") + (outer ? "outer" : "stable") +
                    " invariant subspace (" + std::to_string(k) + " modes) fails its "
                    "invariance check: ||A Q - Q Q'AQ|| = " + fmt(res) + " (||A|| = " +
                    fmt(A.stableNorm()) + ")");
  return Q;
}

}  // namespace

CircleSplit split_at_circle(const Mat& A0, const Mat& B0, const Mat& C0, double circle,
                            double rtol) {
  const long n = A0.rows(), p = C0.rows(), m = B0.cols();
  // On the balanced system; Qo goes back to the original coordinates at the end.
  const Vec dsc = balancing_scales(A0);
  const Mat A = dsc.cwiseInverse().asDiagonal() * A0 * dsc.asDiagonal();
  const Mat B = dsc.cwiseInverse().asDiagonal() * B0, C = C0 * dsc.asDiagonal();
  CircleSplit s;
  s.seen = Eigen::MatrixXi::Zero(p, m);
  Mat Qo(n, 0), Qs = Mat::Identity(n, n);
  if (n > 0) {
    CMat T, U;
    if (!complex_schur(A, T, U))  // LAPACK's when the run-time BLAS is loaded (blas.hpp)
      throw Error(ErrorCode::kBreakdown, "split_at_circle: the Schur form failed");
    Qo = invariant_subspace(A, T, U, 1.0 - circle, true);
    Qs = invariant_subspace(A, T, U, 1.0 - circle, false);
  }
  const long no = Qo.cols();
  Mat S(n, n);
  S << Qo, Qs;
  const double cond = n ? condition_number(S) : 1.0;
  if (!(cond <= kMaxCondition))
    throw Error(ErrorCode::kBreakdown,
                "split_at_circle: the modes on or outside the circle and the stable ones "
                "span nearly the same subspace (condition " + fmt(cond) + ")");
  // No solve with an empty right-hand side (UBSan: Eigen's triangular solve binds a null
  // reference when m = 0).
  const Mat SB = (n > 0 && m > 0) ? Lu(S).solve(B) : Mat::Zero(n, m);
  s.Qo = dsc.asDiagonal() * Qo;
  s.To = Qo.transpose() * A * Qo;
  s.Bo = SB.topRows(no);
  s.Co = C * Qo;
  s.Ts = Qs.transpose() * A * Qs;
  s.Bs = SB.bottomRows(n - no);
  s.Cs = C * Qs;
  // Which channels of the outer part are nonzero: its first no Markov parameters.
  const Vec cn = C.rowwise().stableNorm(), bn = B.colwise().stableNorm().transpose();  // balanced
  const double grow = std::max(1.0, s.To.stableNorm());
  Mat X = s.Bo;
  double scale = rtol;
  for (long k = 0; k < no; ++k, scale *= grow) {
    const Mat M = s.Co * X;
    for (long i = 0; i < p; ++i)
      for (long j = 0; j < m; ++j)
        if (std::abs(M(i, j)) > scale * cn(i) * bn(j)) s.seen(i, j) = 1;
    X = (s.To * X).eval();
  }
  return s;
}

std::string describe_seen_modes(const CircleSplit& s, long i, long j, double rtol,
                                const std::vector<std::string>& names) {
  std::vector<Mode> all, seen;
  if (s.To.rows() == 0) return "";
  const EigenPairs es = eigen_pairs(s.To, "the outer part");
  const CMat& V = es.vectors;
  // Left eigenvectors from V^-1 only when the outer part is diagonalisable enough.
  const Vec sv = singular_values(V);
  const bool modal = sv(sv.size() - 1) > 1e-8 * sv(0);
  const Eigen::MatrixXcd W = modal ? ComplexLu(V).inverse() : Eigen::MatrixXcd();
  const Eigen::VectorXcd b = s.Bo.col(j).cast<cd>();
  const Eigen::RowVectorXcd c = s.Co.row(i).cast<cd>();
  for (long k = 0; k < s.To.rows(); ++k) {
    const cd lambda = es.values(k);
    if (lambda.imag() < 0.0) continue;
    const Eigen::VectorXcd x = s.Qo.cast<cd>() * V.col(k);
    const Mode md{lambda, x.cwiseAbs() / x.norm(), x / x.norm()};
    all.push_back(md);
    if (modal && std::abs((W.row(k) * b)(0)) >
                     rtol * W.row(k).norm() * b.norm() &&
        std::abs((c * V.col(k))(0)) > rtol * c.norm() * V.col(k).norm())
      seen.push_back(md);
  }
  return describe_modes(seen.empty() ? all : seen, names);
}

}  // namespace mt
