// KNV0 (Kautsky, Nichols, Van Dooren 1985, method 0) on the eigenvector matrix X: each
// column (or conjugate pair of columns) in turn is the exact maximiser of |det X| given
// the others (see place.cpp for the method).
#include <algorithm>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/riccati/place_detail.hpp"

namespace mt {
namespace place_detail {

namespace {

// Null space of the (n - m) x n matrix M by SVD, at least m columns.
template <class MatT>
MatT null_space(const MatT& M, long n, double tol_abs) {
  if (M.rows() == 0) return MatT::Identity(n, n);
  const auto d = svd(M, Eigen::ComputeFullV);
  const Vec& s = d.values;
  long r = 0;
  for (long i = 0; i < s.size(); ++i)
    if (s(i) > tol_abs) ++r;
  return d.V.rightCols(n - r);
}

// Orthonormal basis (n x k) of the complement of X_r without columns j .. j+k-1.
Mat complement(const Mat& Xr, long j, long k) {
  const long n = Xr.rows();
  if (n == k) return Mat::Identity(n, n);
  Mat rest(n, n - k);
  rest << Xr.leftCols(j), Xr.rightCols(n - j - k);
  Eigen::HouseholderQR<Mat> qr(rest);
  Mat E = Mat::Zero(n, k);
  E.bottomRows(k) = Mat::Identity(k, k);
  return qr.householderQ() * E;
}

double log_abs_det(const Mat& X) {
  Lu lu(X);
  double s = 0.0;
  for (long i = 0; i < X.rows(); ++i) s += std::log(std::abs(lu.factors()(i, i)));
  return s;  // -inf when singular
}

}  // namespace

int knv0_sweeps(std::vector<Column>& cols, Mat& Xr, const PlaceOptions& opt,
                double* change) {
  const double tiny = 1e-14;
  double ld_old = log_abs_det(Xr);
  *change = std::numeric_limits<double>::infinity();
  int sweep = 0;
  while (sweep < opt.max_sweeps) {
    ++sweep;
    for (Column& c : cols) {
      if (c.dim() <= 1) continue;  // no freedom: x_j is fixed up to scale (or phase)
      if (!c.pair) {
        Vec q = complement(Xr, c.j, 1).col(0);
        Vec coef = c.Nr.transpose() * q;
        if (coef.norm() <= tiny) continue;  // q orthogonal to S_j: every choice is as bad
        Xr.col(c.j) = c.Nr * (coef / coef.norm());
      } else {
        Mat Q = complement(Xr, c.j, 2);
        CVec u = Q.col(0).cast<cd>() + cd(0, 1) * Q.col(1).cast<cd>();
        CVec a = c.Nc.adjoint() * u;
        CVec b = c.Nc.adjoint() * u.conjugate();
        CMat H = a * a.adjoint() - b * b.adjoint();
        const HermitianEigen es = hermitian_eigen(H, true, "the KNV0 pair update");
        const Vec& ev = es.values;
        long k = std::abs(ev(0)) >= std::abs(ev(ev.size() - 1)) ? 0 : ev.size() - 1;
        if (std::abs(ev(k)) <= tiny) continue;
        CVec x = c.Nc * es.vectors.col(k);
        x /= x.norm();
        Xr.col(c.j) = x.real();
        Xr.col(c.j + 1) = x.imag();
      }
    }
    double ld_new = log_abs_det(Xr);
    if (std::isinf(ld_new)) *change = std::numeric_limits<double>::infinity();
    else *change = std::abs(1.0 - std::exp(ld_old - ld_new));
    ld_old = ld_new;
    if (*change < opt.tol) break;
  }
  return sweep;
}


std::vector<Column> initial_columns(const Mat& A, const Mat& U1, const CVec& p, long m,
                                    double rank_tol, Mat& Xr) {
  const long n = A.rows();
  std::vector<Column> cols;
  for (long j = 0; j < n; ++j) {
    Column c;
    c.j = j;
    c.lambda = p(j);
    c.pair = p(j).imag() != 0.0;
    cols.push_back(c);
    if (c.pair) ++j;
  }
  Xr = Mat::Identity(n, n);
  if (m >= n) return cols;  // S_j is everything: any nonsingular X will do
  const double normA = A.norm();
  const Mat U1tA = U1.transpose() * A;
  for (Column& c : cols) {
    const double tol_abs = rank_tol * (normA + std::abs(c.lambda));
    // Occurrence of this pole among the earlier ones: repeated poles start from
    // different vectors of their common S_j (independent, so X_r starts nonsingular).
    long occ = 0;
    for (const Column& e : cols) {
      if (e.j >= c.j) break;
      if (std::abs(e.lambda - c.lambda) <=
          kPoleTol * std::max(std::abs(e.lambda), std::abs(c.lambda)))
        ++occ;
    }
    if (!c.pair) {
      c.Nr = null_space<Mat>(U1tA - c.lambda.real() * U1.transpose(), n, tol_abs);
      const long d = c.Nr.cols();
      Vec v = Vec::Ones(d);
      v(occ % d) += static_cast<double>(d);
      Xr.col(c.j) = c.Nr * v.normalized();
    } else {
      CMat M = U1tA.cast<cd>() - c.lambda * U1.transpose().cast<cd>();
      c.Nc = null_space<CMat>(M, n, tol_abs);
      const long d = c.Nc.cols();
      CVec v = CVec::Ones(d);
      v(occ % d) += static_cast<double>(d);
      CVec x = c.Nc * v.normalized();
      Xr.col(c.j) = x.real();
      Xr.col(c.j + 1) = x.imag();
    }
  }
  return cols;
}

}  // namespace place_detail
}  // namespace mt
