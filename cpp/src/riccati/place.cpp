// KNV0 pole placement (Kautsky, Nichols, Van Dooren 1985), with conjugate pairs.
//
// With B = [U0 U1] [Z; 0] (QR), A + B F = X Lambda X^-1 holds for some F exactly when
// every column x_j of X lies in S_j = ker U1'(A - lambda_j I) (KNV eq. 2.3); then
// F = Z^-1 U0' (X Lambda X^-1 - A) and K = -F. The m-dimensional freedom in each S_j is
// spent on making X well conditioned: KNV0 maximises |det X| over unit columns, one
// column (or conjugate pair of columns) at a time, each step being the exact maximiser
// given the other columns, so |det X| never decreases.
//
// A conjugate pair lambda, conj(lambda) has eigenvectors x, conj(x); X is kept in real
// form (columns Re x, Im x), so that X Lambda X^-1 is the real X_r D X_r^-1 with the 2x2
// block [[a, b], [-b, a]] for lambda = a + ib, and K is real by construction. The pair
// step is the one of Tits and Yang (1996, section 6.2): with q1, q2 an orthonormal basis of
// the complement of the other columns and u = q1 + i q2, |det X| is proportional to
// |Im(q1'x conj(q2'x))| = | |u^H x|^2 - |u^T x|^2 | / 4, a Hermitian quadratic form in the
// coordinates of x in S_j, maximised by the eigenvector of its largest |eigenvalue|.
#include "minimax_track/riccati/place.hpp"

#include <algorithm>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/validate.hpp"
#include "minimax_track/riccati/place_detail.hpp"

namespace mt {

using namespace place_detail;

namespace {

void check_options(const PlaceOptions& opt) {
  if (opt.max_sweeps < 0)
    throw Error(ErrorCode::kInvalidOption,
                "max_sweeps must be >= 0, got " + std::to_string(opt.max_sweeps));
  if (!(opt.tol >= 0.0) || !std::isfinite(opt.tol))
    throw Error(ErrorCode::kInvalidOption, "tol must be finite and >= 0, got " + fmt(opt.tol));
  if (!(opt.rank_tol > 0.0 && opt.rank_tol < 1.0))
    throw Error(ErrorCode::kInvalidOption,
                "rank_tol must be in (0, 1), got " + fmt(opt.rank_tol));
  if (!(opt.verify_factor >= 1.0) || !std::isfinite(opt.verify_factor))
    throw Error(ErrorCode::kInvalidOption,
                "verify_factor must be finite and >= 1, got " + fmt(opt.verify_factor));
  if (!(opt.verify_cap > 0.0))
    throw Error(ErrorCode::kInvalidOption,
                "verify_cap must be > 0, got " + fmt(opt.verify_cap));
}

}  // namespace

namespace {

// Shapes, finiteness and rank B = m (with the options).
void check_inputs(const Mat& A, const Mat& B, const CVec& poles_in, const PlaceOptions& opt) {
  check_options(opt);
  check_square(A, "A");
  const long n = A.rows();
  if (n == 0) throw Error(ErrorCode::kShape, "A must be nonempty, got 0 x 0");
  check_shape(B, "B", n, -1);
  const long m = B.cols();
  if (m == 0) throw Error(ErrorCode::kShape, "B must have at least one column, got n x 0");
  if (poles_in.size() != n)
    throw Error(ErrorCode::kShape, "poles must have n = " + std::to_string(n) +
                                       " entries (one per state), got " +
                                       std::to_string(poles_in.size()));
  check_finite(A, "A");
  check_finite(B, "B");
  {
    Vec s = singular_values(B);
    long r = numerical_rank(B, opt.rank_tol);
    if (r < m)
      throw Error(ErrorCode::kAssumption,
                  "B must have full column rank m = " + std::to_string(m) +
                      ", got numerical rank " + std::to_string(r) + " (sigma_min/sigma_max = " +
                      fmt(s.size() ? s(s.size() - 1) / s(0) : 0.0) + ")");
  }
}

// The real block-diagonal Lambda: a pole on the diagonal, a pair a + ib as [[a, b], [-b, a]].
Mat real_block_diagonal(const CVec& p) {
  const long n = p.size();
  Mat D = Mat::Zero(n, n);
  for (long j = 0; j < n; ++j) {
    D(j, j) = p(j).real();
    if (p(j).imag() != 0.0) {
      D(j, j + 1) = p(j).imag();
      D(j + 1, j) = -p(j).imag();
      D(j + 1, j + 1) = p(j).real();
      ++j;
    }
  }
  return D;
}

// Conditioning of the complex eigenvector matrix with unit columns; throws kBreakdown when
// it is singular to working precision.
double eigenvector_condition(const std::vector<Column>& cols, const Mat& Xr) {
  const long n = Xr.rows();
  double condition = 0.0;
  CMat X(n, n);
  for (const Column& c : cols) {
    if (!c.pair) {
      X.col(c.j) = Xr.col(c.j).cast<cd>().normalized();
    } else {
      CVec x = Xr.col(c.j).cast<cd>() + cd(0, 1) * Xr.col(c.j + 1).cast<cd>();
      x.normalize();
      X.col(c.j) = x;
      X.col(c.j + 1) = x.conjugate();
    }
  }
  {
    Vec s = singular_values(X);
    condition = s(n - 1) > 0 ? s(0) / s(n - 1) : std::numeric_limits<double>::infinity();
  }
  if (!(condition * kEps < 1e-2))
    throw Error(ErrorCode::kBreakdown,
                "the eigenvector matrix X is singular to working precision (cond(X) = " +
                    fmt(condition) +
                    "): the closed-loop eigenvectors are numerically dependent, so the poles cannot "
                    "be placed reliably (too ill-conditioned a problem, e.g. many poles per "
                    "input, or (A, B) nearly uncontrollable)");

  return condition;
}

// Verification: eig(A - B K) against the poles, greedy nearest matching, within the
// Bauer-Fike bound (see place.hpp). Fills res.eigenvalues, max_error, tolerance.
void verify_placement(const Mat& A, const Mat& B, const Mat& Xr, const Mat& D,
                      const Eigen::ColPivHouseholderQR<Mat>& qrXt, const PlaceOptions& opt,
                      PlaceResult& res) {
  const long n = A.rows();
  const CVec& p = res.poles;
  const Mat Acl = A - B * res.K;
  const CVec mu = eigenvalues(Acl, "A - B K");
  std::vector<bool> used_p(n, false), used_mu(n, false);
  res.eigenvalues = CVec::Zero(n);
  for (long step = 0; step < n; ++step) {
    long bi = -1, bj = -1;
    double best = std::numeric_limits<double>::infinity();
    for (long i = 0; i < n; ++i) {
      if (used_p[i]) continue;
      for (long k = 0; k < n; ++k)
        if (!used_mu[k] && std::abs(mu(k) - p(i)) < best) {
          best = std::abs(mu(k) - p(i));
          bi = i;
          bj = k;
        }
    }
    used_p[bi] = used_mu[bj] = true;
    res.eigenvalues(bi) = mu(bj);
  }
  long worst = 0;
  for (long i = 0; i < n; ++i) {
    double e = std::abs(res.eigenvalues(i) - p(i));
    if (e > res.max_error) {
      res.max_error = e;
      worst = i;
    }
  }
  // Bauer-Fike: eig(X Lambda X^-1 + E) lie within cond(X) ||E|| of Lambda; E is the
  // residual of the computed K, plus the backward error of the eigensolver.
  const Mat R = Acl * Xr - Xr * D;
  const Mat E = qrXt.solve(R.transpose()).transpose();
  const double bound = opt.verify_factor * res.condition *
                       (norm2(E) + static_cast<double>(n) * kEps * norm2(Acl));
  const double rho = std::max(p.cwiseAbs().maxCoeff(), norm2(A));
  const double cap = opt.verify_cap * rho;
  res.tolerance = std::min(bound, cap);
  if (!(res.max_error <= res.tolerance))
    throw Error(ErrorCode::kNotVerified,
                "eig(A - B K) does not match the poles: the pole " + fmtc(p(worst)) +
                    " was placed at " + fmtc(res.eigenvalues(worst)) + ", mismatch " +
                    fmt(res.max_error) + " > tolerance " + fmt(res.tolerance) +
                    " (cond(X) = " + fmt(res.condition) + ", Bauer-Fike bound " + fmt(bound) +
                    ", cap verify_cap * rho = " + fmt(cap) + ")");
}

}  // namespace

PlaceResult solve_place(const Mat& A, const Mat& B, const Eigen::VectorXcd& poles_in,
                        const PlaceOptions& opt) {
  check_inputs(A, B, poles_in, opt);
  const long n = A.rows(), m = B.cols();
  PlaceResult res;
  res.poles = order_poles(poles_in, m);
  const CVec& p = res.poles;
  check_controllable(A, B, p, opt.rank_tol);

  // B = [U0 U1] [Z; 0].
  Eigen::HouseholderQR<Mat> qrB(B);
  Mat U = qrB.householderQ();
  Mat U0 = U.leftCols(m), U1 = U.rightCols(n - m);
  Mat Z = qrB.matrixQR().topLeftCorner(m, m).triangularView<Eigen::Upper>();

  // Columns of X and their spaces S_j; KNV0 spends the freedom left in them.
  Mat Xr;
  std::vector<Column> cols = initial_columns(A, U1, p, m, opt.rank_tol, Xr);
  bool freedom = false;
  for (const Column& c : cols) freedom = freedom || c.dim() > 1;
  if (m < n && freedom) res.sweeps = knv0_sweeps(cols, Xr, opt, &res.det_change);
  res.condition = eigenvector_condition(cols, Xr);

  // K = Z^-1 U0' (A - X_r D X_r^-1).
  const Mat D = real_block_diagonal(p);
  Eigen::ColPivHouseholderQR<Mat> qrXt(Xr.transpose());
  Mat XD = Xr * D;
  Mat M = qrXt.solve(XD.transpose()).transpose();
  res.K = Z.triangularView<Eigen::Upper>().solve(U0.transpose() * (A - M));
  verify_placement(A, B, Xr, D, qrXt, opt, res);
  return res;
}

Mat place(const Mat& A, const Mat& B, const Eigen::VectorXcd& poles, const PlaceOptions& opt) {
  return solve_place(A, B, poles, opt).K;
}

}  // namespace mt
