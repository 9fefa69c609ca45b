#include "minimax_track/linalg/validate.hpp"

#include <cmath>

#include "minimax_track/linalg/error.hpp"

namespace mt {

namespace {
std::string dims(long r, long c) { return std::to_string(r) + " x " + std::to_string(c); }
}  // namespace

void check_shape(const Mat& A, const std::string& name, long rows, long cols) {
  if ((rows >= 0 && A.rows() != rows) || (cols >= 0 && A.cols() != cols)) {
    std::string want;
    if (rows >= 0 && cols >= 0) want = "be " + dims(rows, cols);
    else if (rows >= 0) want = "have " + std::to_string(rows) + " rows";
    else want = "have " + std::to_string(cols) + " columns";
    throw Error(ErrorCode::kShape, name + " must " + want + ", got " + dims(A.rows(), A.cols()));
  }
}

void check_square(const Mat& A, const std::string& name) {
  if (A.rows() != A.cols())
    throw Error(ErrorCode::kShape, name + " must be square, got " + dims(A.rows(), A.cols()));
}

void check_finite(const Mat& A, const std::string& name) {
  if (!all_finite(A)) {
    long nan = 0;
    for (long i = 0; i < A.size(); ++i)
      if (!std::isfinite(A.data()[i])) ++nan;
    throw Error(ErrorCode::kNotFinite,
                name + " has " + std::to_string(nan) + " NaN or Inf entries");
  }
}

void check_symmetric(const Mat& A, const std::string& name, const Tolerances& tol) {
  check_square(A, name);
  check_finite(A, name);
  double a = asymmetry(A);
  if (a > tol.symmetry)
    throw Error(ErrorCode::kNotSymmetric, name + " must be symmetric: ||A - A'||/||A|| = " +
                                              fmt(a) + " > " + fmt(tol.symmetry));
}

void check_psd(const Mat& A, const std::string& name, const Tolerances& tol) {
  check_symmetric(A, name, tol);
  double e = min_eig_relative(A);
  if (e < -tol.definite)
    throw Error(ErrorCode::kNotDefinite,
                name + " must be positive semidefinite: lambda_min/|lambda|_max = " + fmt(e));
}

void check_pd(const Mat& A, const std::string& name, const Tolerances& tol) {
  check_symmetric(A, name, tol);
  if (A.size() == 0) return;
  double e = min_eig_relative(A);
  if (!(e > tol.definite))
    throw Error(ErrorCode::kNotDefinite,
                name + " must be positive definite: lambda_min/|lambda|_max = " + fmt(e));
}

void check_symmetric_invertible(const Mat& A, const std::string& name, const Tolerances& tol) {
  check_symmetric(A, name, tol);
  double c = condition_number(A);
  if (!(c < tol.cond))
    throw Error(ErrorCode::kNotDefinite,
                name + " must be invertible: condition number " + fmt(c) + " >= " + fmt(tol.cond));
}

}  // namespace mt
