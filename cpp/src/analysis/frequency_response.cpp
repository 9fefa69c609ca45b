#include "minimax_track/analysis/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

namespace {

// (re, im) = a b for complex a = (ar, ai), b = (br, bi): (ar br - ai bi, ar bi + ai br), the
// rounding of std::complex's product for finite operands (no FMA in the baseline build)
// without its NaN test (C99 Annex G), which keeps loops of it scalar.
inline void complex_product(double ar, double ai, double br, double bi, double& re, double& im) {
  re = ar * br - ai * bi;
  im = ar * bi + ai * br;
}

// True when t I - W is positive definite (W Hermitian): then lambda_max(W) < t, to rounding.
// Cholesky without pivoting, O(k^3 / 6) for k x k, against a Hermitian eigenproblem.
bool below(const CMat& W, double t) {
  const long k = W.rows();
  CMat L = -W;
  L.diagonal().array() += t;
  for (long j = 0; j < k; ++j) {
    double d = L(j, j).real();
    for (long i = 0; i < j; ++i) d -= std::norm(L(j, i));
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    for (long r = j + 1; r < k; ++r) {
      std::complex<double> x = L(r, j);
      for (long i = 0; i < j; ++i) x -= L(r, i) * std::conj(L(j, i));
      L(r, j) = x / d;
    }
  }
  return true;
}

}  // namespace

FrequencyResponse::FrequencyResponse(const Mat& A, const Mat& B, const Mat& C, const Mat& D)
    : D_(D.cast<std::complex<double>>()) {
  if (A.rows() == 0) {
    Tr_.resize(0, 0);
    Ti_.resize(0, 0);
    Btr_.resize(0, B.cols());
    Bti_.resize(0, B.cols());
    Ctr_.resize(C.rows(), 0);
    Cti_.resize(C.rows(), 0);
    return;
  }
  CMat T, U;
  if (!complex_schur(A, T, U))  // LAPACK's when the run-time BLAS is loaded (blas.hpp)
    throw Error(ErrorCode::kBreakdown, "frequency response: the complex Schur form of A did not converge");
  Tr_ = T.real();
  Ti_ = T.imag();
  const CMat Bt = U.adjoint() * B.cast<std::complex<double>>();
  Btr_ = Bt.real();
  Bti_ = Bt.imag();
  const CMat Ct = C.cast<std::complex<double>>() * U;
  Ctr_ = Ct.real();
  Cti_ = Ct.imag();
  poles_ = T.diagonal();
}

CMat FrequencyResponse::at(double w) const {
  const long n = Tr_.rows(), m = Btr_.cols(), p = Ctr_.rows();
  CMat G = D_;
  if (n == 0 || m == 0 || p == 0) return G;  // G = D (no empty products)
  const double zr = std::cos(w), zi = std::sin(w);  // e^{jw}, as std::polar(1, w)
  // (zI - T) X = Bt from the last row: X_i = (Bt_i + T_i,i+1: X_i+1:) / (z - T_ii). No
  // n x n matrix is formed: O(n^2 m) per frequency. X's real parts, then its imaginary
  // parts, row by row. At a pole 1 / 0 makes the response non-finite.
  Vec work(2 * n * m + 2 * p);
  double* xr = work.data();
  double* xi = xr + n * m;
  for (long i = n - 1; i >= 0; --i) {
    double* ar = xr + i * m;
    double* ai = xi + i * m;
    const double* tr = &Tr_(i, 0);
    const double* ti = &Ti_(i, 0);
    for (long c = 0; c < m; ++c) ar[c] = Btr_(i, c), ai[c] = Bti_(i, c);
    for (long k = i + 1; k < n; ++k) {
      const double a = tr[k], b = ti[k];
      const double* kr = xr + k * m;
      const double* ki = xi + k * m;
      for (long c = 0; c < m; ++c) {
        double re, im;
        complex_product(a, b, kr[c], ki[c], re, im);
        ar[c] += re;
        ai[c] += im;
      }
    }
    // 1 / d as conj(d) / |d|^2 where |d|^2 neither overflows nor underflows; the general
    // division otherwise (|T_ii| ~ 1e200 in the fuzz).
    const double dr = zr - tr[i], di = zi - ti[i], d2 = dr * dr + di * di;
    double vr, vi;
    if (d2 > 1e-290 && d2 < 1e290) {
      vr = dr / d2, vi = -di / d2;
    } else {
      const std::complex<double> v = 1.0 / std::complex<double>(dr, di);
      vr = v.real(), vi = v.imag();
    }
    for (long c = 0; c < m; ++c) complex_product(ar[c], ai[c], vr, vi, ar[c], ai[c]);
  }
  // G = D + Ct X, a column at a time: column k of Ct times X(k, c), down G's column.
  double* gr = xi + n * m;
  double* gi = gr + p;
  for (long c = 0; c < m; ++c) {
    for (long i = 0; i < p; ++i) gr[i] = D_(i, c).real(), gi[i] = D_(i, c).imag();
    for (long k = 0; k < n; ++k) {
      const double a = xr[k * m + c], b = xi[k * m + c];
      const double* cr = &Ctr_(0, k);
      const double* ci = &Cti_(0, k);
      for (long i = 0; i < p; ++i) {
        double re, im;
        complex_product(cr[i], ci[i], a, b, re, im);
        gr[i] += re;
        gi[i] += im;
      }
    }
    for (long i = 0; i < p; ++i) G(i, c) = {gr[i], gi[i]};
  }
  return G;
}

double FrequencyResponse::sigma_max(double w, CVec* u, CVec* y) const {
  return largest_singular_value(w, -1.0, u, y);
}

double FrequencyResponse::sigma_max_above(double w, double level) const {
  return largest_singular_value(w, level, nullptr, nullptr);
}

double FrequencyResponse::largest_singular_value(double w, double level, CVec* u, CVec* y) const {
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
  const double frobenius = scale * Gs.norm();  // >= sigma_max
  if (G.rows() == 1 || G.cols() == 1 || frobenius <= level) return frobenius;
  const CMat W = Gs.rows() < Gs.cols() ? CMat(Gs.lazyProduct(Gs.adjoint()))
                                        : CMat(Gs.adjoint().lazyProduct(Gs));
  // level < frobenius, so (level / scale)^2 < |Gs|_F^2 <= rows x cols does not overflow.
  if (level > 0.0 && below(W, (level / scale) * (level / scale))) return level;
  // The largest eigenvalue of the smaller Gram matrix: sigma_max^2 to relative rounding (only
  // small singular values lose digits by squaring), several times cheaper than a complex SVD.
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
