#include "minimax_track/analysis/frequency_response.hpp"

#include <complex>
#include <limits>
#include <utility>

#include "minimax_track/linalg/validate.hpp"

namespace mt {

FrequencyResponse::FrequencyResponse(const Mat& A, const Mat& B, const Mat& C, const Mat& D)
    : D_(D.cast<std::complex<double>>()) {
  if (A.rows() == 0) {
    T_.resize(0, 0);
    Bt_.resize(0, B.cols());
    Ct_.resize(C.rows(), 0);
    return;
  }
  Eigen::ComplexSchur<CMat> schur(A.cast<std::complex<double>>());
  T_ = schur.matrixT();
  const CMat& U = schur.matrixU();
  Bt_ = U.adjoint() * B.cast<std::complex<double>>();
  Ct_ = C.cast<std::complex<double>>() * U;
}

CMat FrequencyResponse::at(double w) const {
  const long n = T_.rows();
  if (n == 0 || Bt_.cols() == 0 || Ct_.rows() == 0) return D_;  // G = D (no empty products)
  const std::complex<double> z = std::polar(1.0, w);
  // (zI - T) X = Bt from the last row: X_i = (Bt_i + T_i,i+1: X_i+1:) / (z - T_ii). No
  // n x n matrix is formed: O(n^2 m) per frequency.
  RowCMat X(n, Bt_.cols());
  for (long i = n - 1; i >= 0; --i) {
    const long k = n - 1 - i;
    if (k > 0)
      X.row(i).noalias() = Bt_.row(i) + T_.row(i).tail(k) * X.bottomRows(k);
    else
      X.row(i) = Bt_.row(i);
    X.row(i) /= z - T_(i, i);
  }
  return D_ + Ct_ * X;
}

double FrequencyResponse::sigma_max(double w, CVec* u, CVec* y) const {
  const CMat G = at(w);
  if (G.size() == 0) {
    if (u) *u = CVec::Zero(G.cols());
    if (y) *y = CVec::Zero(G.rows());
    return 0.0;
  }
  // e^{jw} on a pole: the response is unbounded there (0 / 0 and Inf - Inf give NaN).
  if (!G.allFinite()) {
    if (u) *u = CVec::Zero(G.cols());
    if (y) *y = CVec::Zero(G.rows());
    return std::numeric_limits<double>::infinity();
  }
  if (u || y) {
    Eigen::JacobiSVD<CMat> svd(G, (u ? Eigen::ComputeThinV : 0) | (y ? Eigen::ComputeThinU : 0));
    if (u) *u = svd.matrixV().col(0);
    if (y) *y = svd.matrixU().col(0);
    return svd.singularValues()(0);
  }
  // Squares below: scaled by the largest entry first, so that |G| near 1e200 or 1e-200
  // neither overflows nor underflows (JacobiSVD above scales itself).
  const double scale = G.cwiseAbs().maxCoeff();
  if (scale == 0.0) return 0.0;
  const CMat Gs = G / scale;
  if (G.rows() == 1 || G.cols() == 1) return scale * Gs.norm();
  // The largest eigenvalue of the smaller Gram matrix: sigma_max^2 to relative rounding (only
  // small singular values lose digits by squaring), several times cheaper than a complex SVD.
  const CMat W = Gs.rows() < Gs.cols() ? CMat(Gs * Gs.adjoint()) : CMat(Gs.adjoint() * Gs);
  Eigen::SelfAdjointEigenSolver<CMat> es(W, Eigen::EigenvaluesOnly);
  return scale * std::sqrt(std::max(0.0, es.eigenvalues()(W.rows() - 1)));
}

void check_system(const Mat& A, const Mat& B, const Mat& C, const Mat& D) {
  check_square(A, "A");
  const long n = A.rows();
  check_shape(B, "B", n, -1);
  check_shape(C, "C", -1, n);
  check_shape(D, "D", C.rows(), B.cols());
  for (auto [M, name] : {std::pair<const Mat*, const char*>{&A, "A"}, {&B, "B"}, {&C, "C"},
                         {&D, "D"}})
    check_finite(*M, name);
}

Vec sigma_max_response(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Vec& w) {
  check_system(A, B, C, D);
  check_finite(w, "omega");
  const FrequencyResponse G(A, B, C, D);
  Vec s(w.size());
  for (long i = 0; i < w.size(); ++i) s(i) = G.sigma_max(w(i));
  return s;
}

}  // namespace mt
