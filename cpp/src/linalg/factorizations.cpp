#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

namespace {
// Eigen solves a transposed right-hand side inside a larger expression into a temporary of
// the right-hand side's storage, row-major; the rounding of the solve depends on it.
template <class MatT>
using RowMajorOf = Eigen::Matrix<typename MatT::Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

template <class MatT>
LuOf<MatT>::LuOf(const MatT& A) : lu_(A) {}

template <class MatT>
MatT LuOf<MatT>::solve(const MatT& B) const {
  return lu_.solve(B);
}

template <class MatT>
MatT LuOf<MatT>::solve_transposed(const MatT& B) const {
  const RowMajorOf<MatT> X = lu_.solve(B.transpose());
  return X;
}

template <class MatT>
MatT LuOf<MatT>::inverse() const {
  return lu_.inverse();
}

template <class MatT>
double LuOf<MatT>::rcond() const {
  return lu_.rcond();
}

template <class MatT>
const MatT& LuOf<MatT>::factors() const {
  return lu_.matrixLU();
}

template class LuOf<Mat>;
template class LuOf<CMat>;

Cholesky::Cholesky(const Mat& A) : llt_(A) {}

bool Cholesky::ok() const { return llt_.info() == Eigen::Success; }

Mat Cholesky::solve(const Mat& B) const { return llt_.solve(B); }

Mat Cholesky::solve_transposed(const Mat& B) const {
  const RowMajorOf<Mat> X = llt_.solve(B.transpose());
  return X;
}

Mat Cholesky::solve_lower(const Mat& B) const { return llt_.matrixL().solve(B); }

Mat Cholesky::solve_lower_transposed(const Mat& B) const {
  const RowMajorOf<Mat> X = llt_.matrixL().solve(B.transpose());
  return X;
}

Mat Cholesky::upper() const { return llt_.matrixU(); }

Mat Cholesky::upper_times(const Mat& X) const { return llt_.matrixU() * X; }

Mat ldlt_solve(const Mat& A, const Mat& B) { return A.ldlt().solve(B); }

Mat ldlt_solve_transposed(const Mat& A, const Mat& B) {
  const RowMajorOf<Mat> X = A.ldlt().solve(B.transpose());
  return X;
}

}  // namespace mt
