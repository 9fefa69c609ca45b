#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

template <class MatT>
LuOf<MatT>::LuOf(const MatT& A) : lu_(A) {}

template <class MatT>
MatT LuOf<MatT>::solve(const MatT& B) const {
  return lu_.solve(B);
}

template <class MatT>
typename LuOf<MatT>::VecT LuOf<MatT>::solve_vector(const VecT& b) const {
  return lu_.solve(b);
}

template <class MatT>
typename LuOf<MatT>::RowMatT LuOf<MatT>::solve_rhs_transposed(const MatT& B) const {
  return lu_.solve(B.transpose());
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
const MatT& LuOf<MatT>::factors() const& {
  return lu_.matrixLU();
}

template class LuOf<Mat>;
template class LuOf<CMat>;

Cholesky::Cholesky(const Mat& A) : llt_(A) {}

bool Cholesky::ok() const { return llt_.info() == Eigen::Success; }

Mat Cholesky::solve(const Mat& B) const { return llt_.solve(B); }

Vec Cholesky::solve_vector(const Vec& b) const { return llt_.solve(b); }

RowMat Cholesky::solve_rhs_transposed(const Mat& B) const { return llt_.solve(B.transpose()); }

Mat Cholesky::solve_lower(const Mat& B) const { return llt_.matrixL().solve(B); }

RowMat Cholesky::solve_lower_rhs_transposed(const Mat& B) const {
  return llt_.matrixL().solve(B.transpose());
}

Mat Cholesky::upper() const { return llt_.matrixU(); }

Mat Cholesky::upper_times(const Mat& X) const { return llt_.matrixU() * X; }

Mat ldlt_solve(const Mat& A, const Mat& B) { return A.ldlt().solve(B); }

}  // namespace mt
