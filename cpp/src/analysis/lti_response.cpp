#include "minimax_track/analysis/lti_response.hpp"

#include "minimax_track/linalg/validate.hpp"

namespace mt {

namespace {

void check_system(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& signal,
                  const char* signal_name, long signal_cols) {
  check_square(A, "A");
  check_shape(B, "B", A.rows(), -1);
  check_shape(C, "C", -1, A.rows());
  check_shape(D, "D", C.rows(), B.cols());
  check_shape(signal, signal_name, -1, signal_cols);
  for (auto [M, name] : {std::pair<const Mat*, const char*>{&A, "A"}, {&B, "B"}, {&C, "C"},
                         {&D, "D"}, {&signal, signal_name}})
    check_finite(*M, name);
}

}  // namespace

Mat lti_response(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& u) {
  check_system(A, B, C, D, u, "u", B.cols());
  // Column k of ut / yt is step k: contiguous per step (u arrives N x m, column-major).
  const Mat ut = u.transpose();
  Mat yt(C.rows(), ut.cols());
  Vec x = Vec::Zero(A.rows()), next(A.rows());
  for (long k = 0; k < ut.cols(); ++k) {
    yt.col(k).noalias() = C * x + D * ut.col(k);
    next.noalias() = A * x + B * ut.col(k);
    x.swap(next);
  }
  return yt.transpose();
}

Mat lti_adjoint_response(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& y) {
  check_system(A, B, C, D, y, "y", C.rows());
  const Mat yt = y.transpose();
  Mat ut(B.cols(), yt.cols());
  Vec lam = Vec::Zero(A.rows()), next(A.rows());  // lam_{k+1}, starting from lam_N = 0
  for (long k = yt.cols() - 1; k >= 0; --k) {
    ut.col(k).noalias() = D.transpose() * yt.col(k) + B.transpose() * lam;
    next.noalias() = A.transpose() * lam + C.transpose() * yt.col(k);
    lam.swap(next);
  }
  return ut.transpose();
}

}  // namespace mt
