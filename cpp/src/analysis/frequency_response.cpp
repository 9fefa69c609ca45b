#include "minimax_track/analysis/frequency_response.hpp"

#include <algorithm>
#include <complex>
#include <limits>
#include <utility>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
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
  CMat T, U;
  if (!complex_schur(A, T, U))  // LAPACK's when the run-time BLAS is loaded (blas.hpp)
    throw Error(ErrorCode::kBreakdown, "frequency response: the complex Schur form of A did not converge");
  T_ = T;
  Bt_ = U.adjoint() * B.cast<std::complex<double>>();
  Ct_ = C.cast<std::complex<double>>() * U;
}

CMat FrequencyResponse::at(double w) const {
  const long n = T_.rows();
  if (n == 0 || Bt_.cols() == 0 || Ct_.rows() == 0) return D_;  // G = D (no empty products)
  const std::complex<double> z = std::polar(1.0, w);
  // (zI - T) X = Bt from the last row: X_i = (Bt_i + T_i,i+1: X_i+1:) / (z - T_ii). No
  // n x n matrix is formed: O(n^2 m) per frequency. Plain loops: at these sizes (n in the
  // tens, m a few) Eigen's per-row products cost more in dispatch than in arithmetic (issue
  // 14: they were half of sigma_max). At a pole 1 / 0 makes the response non-finite.
  const long m = Bt_.cols();
  RowCMat X(n, m);
  for (long i = n - 1; i >= 0; --i) {
    std::complex<double>* xi = &X(i, 0);
    const std::complex<double>* ti = &T_(i, 0);
    for (long c = 0; c < m; ++c) xi[c] = Bt_(i, c);
    for (long k = i + 1; k < n; ++k) {
      const std::complex<double> t = ti[k];
      const std::complex<double>* xk = &X(k, 0);
      for (long c = 0; c < m; ++c) xi[c] += t * xk[c];
    }
    // 1 / d as conj(d) / |d|^2 (no libgcc complex division) where |d|^2 neither overflows
    // nor underflows; the general division otherwise (|T_ii| ~ 1e200 in the fuzz).
    const std::complex<double> d = z - T_(i, i);
    const double d2 = std::norm(d);
    const std::complex<double> inv = d2 > 1e-290 && d2 < 1e290 ? std::conj(d) / d2 : 1.0 / d;
    for (long c = 0; c < m; ++c) xi[c] *= inv;
  }
  CMat G = D_;
  G.noalias() += Ct_.lazyProduct(X);
  return G;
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
    const ComplexSvd d = svd(G, (u ? Eigen::ComputeThinV : 0) | (y ? Eigen::ComputeThinU : 0));
    if (u) *u = d.V.col(0);
    if (y) *y = d.U.col(0);
    return d.values(0);
  }
  // Squares below: scaled by the largest entry first, so that |G| near 1e200 or 1e-200
  // neither overflows nor underflows (JacobiSVD above scales itself).
  // (The larger of the largest |Re| and |Im|: within sqrt 2 of the largest modulus, which
  // is all the scaling needs, without a hypot per entry.)
  const double scale = std::max(G.real().cwiseAbs().maxCoeff(), G.imag().cwiseAbs().maxCoeff());
  if (scale == 0.0) return 0.0;
  const CMat Gs = G / scale;
  if (G.rows() == 1 || G.cols() == 1) return scale * Gs.norm();
  // The largest eigenvalue of the smaller Gram matrix: sigma_max^2 to relative rounding (only
  // small singular values lose digits by squaring), several times cheaper than a complex SVD.
  const CMat W = Gs.rows() < Gs.cols() ? CMat(Gs.lazyProduct(Gs.adjoint()))
                                        : CMat(Gs.adjoint().lazyProduct(Gs));
  const Vec ev = hermitian_eigen(W, false, "the Gram matrix of G(e^jw)").values;
  return scale * std::sqrt(std::max(0.0, ev(W.rows() - 1)));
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
