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

// 1 / (re + j im) as (vr, vi): conj(d) / |d|^2 where |d|^2 neither overflows nor
// underflows; the general division otherwise (|T_ii| ~ 1e200 in the fuzz). At 0 (a pole)
// the result is not finite.
inline void reciprocal(double re, double im, double& vr, double& vi) {
  const double d2 = re * re + im * im;
  if (d2 > 1e-290 && d2 < 1e290) {
    vr = re / d2, vi = -im / d2;
  } else {
    const std::complex<double> v = 1.0 / std::complex<double>(re, im);
    vr = v.real(), vi = v.imag();
  }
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

FrequencyResponse::FrequencyResponse(const Mat& A, const Mat& B, const Mat& C, const Mat& D) {
  Mat T, U;
  if (A.rows() > 0 && !real_schur(A, T, U))  // LAPACK's when the run-time BLAS is loaded
    throw Error(ErrorCode::kBreakdown, "frequency response: the real Schur form of A did not converge");
  set_factors(T, U, B, C, D);
}

FrequencyResponse FrequencyResponse::from_schur(const Mat& T, const Mat& U, const Mat& B,
                                                const Mat& C, const Mat& D) {
  FrequencyResponse G;
  G.set_factors(T, U, B, C, D);
  return G;
}

void FrequencyResponse::set_factors(const Mat& T, const Mat& U, const Mat& B, const Mat& C,
                                    const Mat& D) {
  D_ = D;
  if (T.rows() == 0) {
    T_.resize(0, 0);
    Bt_.resize(0, B.cols());
    Ct_.resize(C.rows(), 0);
    poles_.resize(0);
    return;
  }
  T_ = T;
  Bt_ = U.transpose() * B;
  Ct_ = C * U;
  poles_ = schur_eigenvalues(T);
}

CMat FrequencyResponse::at(double w) const {
  const long n = T_.rows(), m = Bt_.cols(), p = Ct_.rows();
  CMat G = D_.cast<std::complex<double>>();
  if (n == 0 || m == 0 || p == 0) return G;  // G = D (no empty products)
  const double zr = std::cos(w), zi = std::sin(w);  // e^{jw}, as std::polar(1, w)
  // (zI - T) X = Bt from the last row, T real quasi-triangular: a 1 x 1 block gives
  // X_i = (Bt_i + T_i,i+1: X_i+1:) / (z - T_ii), a 2 x 2 block a 2 x 2 complex solve. Real
  // T, Bt and Ct halve the work of complex ones. No n x n matrix is formed: O(n^2 m) per
  // frequency. X's real parts, then its imaginary parts, row by row.
  Vec work(2 * n * m + 2 * p);
  double* xr = work.data();
  double* xi = xr + n * m;
  // Row i of X: Bt_i + T_i,j: X_j: for the rows j from `from` down (those already solved).
  auto accumulate = [&](long i, long from) {
    double* ar = xr + i * m;
    double* ai = xi + i * m;
    const double* t = &T_(i, 0);
    for (long c = 0; c < m; ++c) ar[c] = Bt_(i, c), ai[c] = 0.0;
    for (long k = from; k < n; ++k) {
      const double a = t[k];
      const double* kr = xr + k * m;
      const double* ki = xi + k * m;
      for (long c = 0; c < m; ++c) {
        ar[c] += a * kr[c];
        ai[c] += a * ki[c];
      }
    }
  };
  for (long i = n - 1; i >= 0;) {
    if (i > 0 && T_(i, i - 1) != 0.0) {
      // Rows i-1, i: [z - a, -b; -c, z - d] [x1; x2] = [r1; r2], scaled by the block's
      // largest entry s first, so that the determinant neither overflows nor underflows.
      const long h = i - 1;
      accumulate(h, i + 1);
      accumulate(i, i + 1);
      const double a = T_(h, h), b = T_(h, i), c = T_(i, h), d = T_(i, i);
      const double s = std::max({std::hypot(zr - a, zi), std::hypot(zr - d, zi), std::abs(b), std::abs(c)});
      const std::complex<double> za((zr - a) / s, zi / s), zd((zr - d) / s, zi / s);
      const double bs = b / s, cs = c / s;
      const std::complex<double> det = za * zd - bs * cs;
      double vr, vi;
      reciprocal(det.real() * s, det.imag() * s, vr, vi);  // 1 / (s det)
      const std::complex<double> inv(vr, vi);
      double* r1r = xr + h * m;
      double* r1i = xi + h * m;
      double* r2r = xr + i * m;
      double* r2i = xi + i * m;
      for (long col = 0; col < m; ++col) {
        const std::complex<double> r1(r1r[col], r1i[col]), r2(r2r[col], r2i[col]);
        const std::complex<double> x1 = (zd * r1 + bs * r2) * inv, x2 = (cs * r1 + za * r2) * inv;
        r1r[col] = x1.real(), r1i[col] = x1.imag();
        r2r[col] = x2.real(), r2i[col] = x2.imag();
      }
      i -= 2;
    } else {
      accumulate(i, i + 1);
      double vr, vi;
      reciprocal(zr - T_(i, i), zi, vr, vi);
      double* ar = xr + i * m;
      double* ai = xi + i * m;
      for (long col = 0; col < m; ++col) {
        const double re = ar[col] * vr - ai[col] * vi, im = ar[col] * vi + ai[col] * vr;
        ar[col] = re, ai[col] = im;
      }
      i -= 1;
    }
  }
  // G = D + Ct X, a column at a time: column k of Ct times X(k, c), down G's column.
  double* gr = xi + n * m;
  double* gi = gr + p;
  for (long c = 0; c < m; ++c) {
    for (long i = 0; i < p; ++i) gr[i] = D_(i, c), gi[i] = 0.0;
    for (long k = 0; k < n; ++k) {
      const double a = xr[k * m + c], b = xi[k * m + c];
      const double* ct = &Ct_(0, k);
      for (long i = 0; i < p; ++i) {
        gr[i] += ct[i] * a;
        gi[i] += ct[i] * b;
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
