#include "minimax_track/analysis/observed_part.hpp"

#include <algorithm>

namespace mt {

namespace {

// Orthonormal columns for the part of X outside span(V) whose singular values exceed tol.
Mat new_directions(const Mat& V, Mat X, double tol) {
  for (int pass = 0; pass < 2; ++pass)  // twice is enough (Kahan's "twice is enough")
    if (V.cols()) X -= V * (V.transpose() * X);
  if (X.cols() == 0) return Mat(X.rows(), 0);
  Eigen::JacobiSVD<Mat> svd(X, Eigen::ComputeThinU);
  long r = 0;
  while (r < svd.singularValues().size() && svd.singularValues()(r) > tol) ++r;
  return svd.matrixU().leftCols(r);
}

}  // namespace

Mat reachable_subspace(const Mat& A, const Mat& B, double rtol) {
  const long n = A.rows();
  Mat V(n, 0);
  // stableNorm: |B| = 1e300 must not overflow to Inf (B / Inf = 0 would look unreachable).
  const double bn = B.size() ? B.stableNorm() : 0.0;
  if (n == 0 || bn == 0.0) return V;
  const double tol = rtol * std::max(1.0, A.stableNorm());
  Mat fresh = new_directions(V, B / bn, tol);
  while (fresh.cols() > 0 && V.cols() < n) {
    Mat grown(n, V.cols() + fresh.cols());
    grown << V, fresh;
    V.swap(grown);
    fresh = new_directions(V, A * fresh, tol);
  }
  return V.leftCols(std::min<long>(V.cols(), n));
}

ObservedPart observed_part(const Mat& A, const Mat& B, const Mat& C, double rtol) {
  const Mat Vc = reachable_subspace(A, B, rtol);
  const Mat Ac = Vc.transpose() * A * Vc, Cc = C * Vc;
  // The observable part of (Ac, Cc) is the reachable part of the dual (Ac', Cc').
  const Mat Vo = reachable_subspace(Ac.transpose(), Cc.transpose(), rtol);
  ObservedPart out;
  out.V = Vc * Vo;
  out.A = out.V.transpose() * A * out.V;
  out.B = out.V.transpose() * B;
  out.C = C * out.V;
  return out;
}

}  // namespace mt
