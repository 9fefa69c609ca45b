#include "minimax_track/linalg/linalg.hpp"

#include <cmath>
#include <limits>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

double spectral_radius_of(const CVec& eigenvalues) {
  return eigenvalues.size() ? eigenvalues.cwiseAbs().maxCoeff() : 0.0;
}

double spectral_radius(const Mat& A) {
  if (A.size() == 0) return 0.0;
  try {
    return spectral_radius_of(eigenvalues(A, "spectral_radius"));
  } catch (const Error&) {
    return std::numeric_limits<double>::infinity();  // not converged: no stability claim
  }
}

Vec singular_values(const Mat& A) {
  if (A.size() == 0) return Vec();
  return svd(A, 0).values;
}

double condition_number(const Mat& A) {
  if (A.size() == 0) return std::numeric_limits<double>::infinity();
  Vec s = singular_values(A);
  double smin = s(s.size() - 1);
  if (!(smin > 0.0)) return std::numeric_limits<double>::infinity();
  return s(0) / smin;
}

double condition_estimate(const Mat& A) {
  if (A.size() == 0) return std::numeric_limits<double>::infinity();
  double rc = Lu(A).rcond();
  return rc > 0.0 ? 1.0 / rc : std::numeric_limits<double>::infinity();
}

int numerical_rank(const Mat& A, double rtol) {
  if (A.size() == 0) return 0;
  Vec s = singular_values(A);
  int rank = 0;
  for (int i = 0; i < s.size(); ++i)
    if (s(i) > rtol * s(0)) ++rank;
  return rank;
}

Mat pinv(const Mat& A, double rtol) {
  if (A.size() == 0) return Mat::Zero(A.cols(), A.rows());
  const Svd d = svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vec& s = d.values;
  Vec sinv = Vec::Zero(s.size());
  for (int i = 0; i < s.size(); ++i)
    if (s(i) > rtol * s(0)) sinv(i) = 1.0 / s(i);
  return d.V * sinv.asDiagonal() * d.U.transpose();
}

double asymmetry(const Mat& A) {
  double nrm = A.norm();
  if (nrm == 0.0) return 0.0;
  return (A - A.transpose()).norm() / nrm;
}

double min_eig_relative(const Mat& A) {
  if (A.size() == 0) return 0.0;
  Mat S = 0.5 * (A + A.transpose());
  const Vec ev = symmetric_eigen(S, false, "min_eig_relative").values;
  double scale = ev.cwiseAbs().maxCoeff();
  if (scale == 0.0) return 0.0;
  return ev(0) / scale;
}

// NaN and Inf make the (vectorised) sum non-finite, so the entries are looked at one by one
// only then (the sum may also have overflowed). allFinite alone, a branch per entry, was
// ~5 % of a Riccati doubling step at n = 14.
bool all_finite(const Mat& A) { return std::isfinite(A.sum()) || A.allFinite(); }

int magnitude_exponent(const Mat& M) {
  int e = 0;
  if (M.size() > 0) std::frexp(M.cwiseAbs().maxCoeff(), &e);
  return e;
}

void scale_by_power_of_two(Mat& M, int e) {
  M = M.unaryExpr([e](double x) { return std::ldexp(x, e); });
}

}  // namespace mt
