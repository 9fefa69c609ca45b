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
#include "minimax_track/place.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "minimax_track/error.hpp"
#include "minimax_track/validate.hpp"

namespace mt {

namespace {

using cd = std::complex<double>;
using CMat = Eigen::MatrixXcd;
using CVec = Eigen::VectorXcd;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Relative tolerance for "the same pole" and "the conjugate partner": it absorbs the
// roundoff of the caller's own arithmetic (e.g. exp(s dt) of a pair), nothing more.
constexpr double kPoleTol = 1e3 * kEps;

std::string fmtc(cd z) {
  if (z.imag() == 0.0) return fmt(z.real());
  return fmt(z.real()) + (z.imag() < 0 ? "-" : "+") + fmt(std::abs(z.imag())) + "i";
}

double norm2(const Mat& M) {
  if (M.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Mat>(M).singularValues()(0);
}

bool lex_less(cd a, cd b) {
  return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
}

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

// Real poles ascending, then conjugate pairs (negative imaginary part first, exact
// conjugates). Checks finiteness, conjugate closure and multiplicity <= m.
CVec order_poles(const CVec& poles, long m) {
  long bad = 0;
  for (long i = 0; i < poles.size(); ++i)
    if (!std::isfinite(poles(i).real()) || !std::isfinite(poles(i).imag())) ++bad;
  if (bad > 0)
    throw Error(ErrorCode::kNotFinite,
                "poles has " + std::to_string(bad) + " NaN or Inf entries");

  std::vector<double> reals;
  std::vector<cd> neg, pos;
  for (long i = 0; i < poles.size(); ++i) {
    cd z = poles(i);
    if (std::abs(z.imag()) <= kPoleTol * std::abs(z)) reals.push_back(z.real());
    else if (z.imag() < 0) neg.push_back(z);
    else pos.push_back(z);
  }
  std::sort(reals.begin(), reals.end());
  std::sort(neg.begin(), neg.end(), lex_less);

  std::vector<bool> used(pos.size(), false);
  std::vector<cd> ordered(reals.begin(), reals.end());
  for (cd q : neg) {
    long best = -1;
    double dist = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < pos.size(); ++k)
      if (!used[k] && std::abs(pos[k] - std::conj(q)) < dist) {
        dist = std::abs(pos[k] - std::conj(q));
        best = static_cast<long>(k);
      }
    if (best < 0 || dist > kPoleTol * std::abs(q))
      throw Error(ErrorCode::kAssumption,
                  "poles must be closed under complex conjugation (K is real): " + fmtc(q) +
                      " has no partner " + fmtc(std::conj(q)) +
                      (best < 0 ? std::string(" (no unpaired pole with positive imaginary part)")
                                : " (nearest unpaired candidate " + fmtc(pos[best]) +
                                      " at distance " + fmt(dist) + ")"));
    used[best] = true;
    ordered.push_back(q);
    ordered.push_back(std::conj(q));
  }
  for (size_t k = 0; k < pos.size(); ++k)
    if (!used[k])
      throw Error(ErrorCode::kAssumption,
                  "poles must be closed under complex conjugation (K is real): " +
                      fmtc(pos[k]) + " has no partner " + fmtc(std::conj(pos[k])));

  CVec out(static_cast<long>(ordered.size()));
  for (size_t i = 0; i < ordered.size(); ++i) out(static_cast<long>(i)) = ordered[i];

  // A pole of multiplicity k needs k independent eigenvectors in its m-dimensional S_j.
  for (long i = 0; i < out.size(); ++i) {
    long count = 0;
    for (long j = 0; j < out.size(); ++j)
      if (std::abs(out(j) - out(i)) <= kPoleTol * std::max(std::abs(out(i)), std::abs(out(j))))
        ++count;
    if (count > m)
      throw Error(ErrorCode::kAssumption,
                  "pole " + fmtc(out(i)) + " is requested " + std::to_string(count) +
                      " times, more than rank(B) = " + std::to_string(m) +
                      " (A - B K is made diagonalisable, and a pole has at most rank(B) "
                      "independent eigenvectors)");
  }
  return out;
}

// Eigenvalues that no feedback moves: those of the uncontrollable block of the
// controllability staircase form (orthogonal transformations only, so the rank decisions
// are well conditioned). nc receives the dimension of the controllable subspace.
CVec uncontrollable_eigenvalues(const Mat& A, const Mat& B, double rank_tol, long* nc) {
  const double tolA = rank_tol * A.norm();
  double tol = rank_tol * B.norm();  // first block is B itself, later ones parts of A
  Mat W = A, Bk = B;
  long rem = A.rows();
  *nc = 0;
  while (rem > 0) {
    Eigen::JacobiSVD<Mat> svd(Bk, Eigen::ComputeFullU);
    const Vec& s = svd.singularValues();
    long r = 0;
    for (long i = 0; i < s.size(); ++i)
      if (s(i) > tol) ++r;
    if (r == 0) break;
    const Mat& U = svd.matrixU();
    W = U.transpose() * W * U;
    rem -= r;
    *nc += r;
    if (rem == 0) break;
    Bk = W.bottomLeftCorner(rem, r);
    Mat next = W.bottomRightCorner(rem, rem);
    W = next;
    tol = tolA;
  }
  if (rem == 0) return CVec();
  Eigen::EigenSolver<Mat> es(W, false);
  if (es.info() != Eigen::Success)
    throw Error(ErrorCode::kNoConvergence,
                "eigenvalues of the uncontrollable block (size " + std::to_string(rem) +
                    ") did not converge");
  return es.eigenvalues();
}

// Throws kAssumption unless every uncontrollable eigenvalue is a requested pole.
void check_controllable(const Mat& A, const Mat& B, const CVec& poles, double rank_tol) {
  long nc = 0;
  CVec unc = uncontrollable_eigenvalues(A, B, rank_tol, &nc);
  if (unc.size() == 0) return;
  // The uncontrollable eigenvalues are computed from an orthogonally transformed block;
  // match them to the poles loosely (sqrt(eps)) as a multiple one is only that accurate.
  const double scale = std::max(norm2(A), poles.cwiseAbs().maxCoeff());
  std::vector<bool> used(poles.size(), false);
  for (long i = 0; i < unc.size(); ++i) {
    long best = -1;
    double dist = std::numeric_limits<double>::infinity();
    for (long j = 0; j < poles.size(); ++j)
      if (!used[j] && std::abs(poles(j) - unc(i)) < dist) {
        dist = std::abs(poles(j) - unc(i));
        best = j;
      }
    if (best < 0 || dist > std::sqrt(kEps) * std::max(scale, 1e-300))
      throw Error(ErrorCode::kAssumption,
                  "(A, B) is not controllable (controllable subspace of dimension " +
                      std::to_string(nc) + " < n = " + std::to_string(A.rows()) +
                      ") and its uncontrollable eigenvalue " + fmtc(unc(i)) +
                      ", which A - B K keeps, is not among the requested poles (nearest " +
                      (best < 0 ? std::string("none") : fmtc(poles(best))) + " at distance " +
                      fmt(dist) + ")");
    used[best] = true;
  }
}

// One column (real pole) or a pair of columns (conjugate pair) of X and its space S_j.
struct Column {
  long j = 0;       // first column in X_r
  bool pair = false;
  cd lambda;        // the pole of x = X_r(:, j) (+ i X_r(:, j+1) for a pair)
  Mat Nr;           // orthonormal basis of S_j (real pole)
  CMat Nc;          // orthonormal basis of S_j (complex pole)
  long dim() const { return pair ? Nc.cols() : Nr.cols(); }
};

// Null space of the (n - m) x n matrix M by SVD, at least m columns.
template <class MatT>
MatT null_space(const MatT& M, long n, double tol_abs) {
  if (M.rows() == 0) return MatT::Identity(n, n);
  Eigen::JacobiSVD<MatT> svd(M, Eigen::ComputeFullV);
  const Vec& s = svd.singularValues();
  long r = 0;
  for (long i = 0; i < s.size(); ++i)
    if (s(i) > tol_abs) ++r;
  return svd.matrixV().rightCols(n - r);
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
  Eigen::PartialPivLU<Mat> lu(X);
  double s = 0.0;
  for (long i = 0; i < X.rows(); ++i) s += std::log(std::abs(lu.matrixLU()(i, i)));
  return s;  // -inf when singular
}

// KNV0 sweeps; returns the number done and the last relative change of |det X_r|.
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
        Eigen::SelfAdjointEigenSolver<CMat> es(H);
        if (es.info() != Eigen::Success) continue;
        const Vec& ev = es.eigenvalues();
        long k = std::abs(ev(0)) >= std::abs(ev(ev.size() - 1)) ? 0 : ev.size() - 1;
        if (std::abs(ev(k)) <= tiny) continue;
        CVec x = c.Nc * es.eigenvectors().col(k);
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

}  // namespace

PlaceResult solve_place(const Mat& A, const Mat& B, const Eigen::VectorXcd& poles_in,
                        const PlaceOptions& opt) {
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
  PlaceResult res;
  res.poles = order_poles(poles_in, m);
  const CVec& p = res.poles;
  check_controllable(A, B, p, opt.rank_tol);

  // B = [U0 U1] [Z; 0].
  Eigen::HouseholderQR<Mat> qrB(B);
  Mat U = qrB.householderQ();
  Mat U0 = U.leftCols(m), U1 = U.rightCols(n - m);
  Mat Z = qrB.matrixQR().topLeftCorner(m, m).triangularView<Eigen::Upper>();

  // Columns of X and their spaces; D is the real block-diagonal Lambda.
  std::vector<Column> cols;
  Mat D = Mat::Zero(n, n);
  for (long j = 0; j < n; ++j) {
    Column c;
    c.j = j;
    c.lambda = p(j);
    c.pair = p(j).imag() != 0.0;
    D(j, j) = p(j).real();
    if (c.pair) {
      D(j, j + 1) = p(j).imag();
      D(j + 1, j) = -p(j).imag();
      D(j + 1, j + 1) = p(j).real();
    }
    cols.push_back(c);
    if (c.pair) ++j;
  }

  Mat Xr = Mat::Identity(n, n);
  const double normA = A.norm();
  if (m < n) {
    const Mat U1tA = U1.transpose() * A;
    for (Column& c : cols) {
      const double tol_abs = opt.rank_tol * (normA + std::abs(c.lambda));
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
    bool freedom = false;
    for (const Column& c : cols) freedom = freedom || c.dim() > 1;
    if (freedom) res.sweeps = knv0_sweeps(cols, Xr, opt, &res.det_change);
  }

  // Conditioning of the complex eigenvector matrix with unit columns.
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
    Vec s = Eigen::JacobiSVD<CMat>(X).singularValues();
    res.condition = s(n - 1) > 0 ? s(0) / s(n - 1) : std::numeric_limits<double>::infinity();
  }
  if (!(res.condition * kEps < 1e-2))
    throw Error(ErrorCode::kBreakdown,
                "the eigenvector matrix X is singular to working precision (cond(X) = " +
                    fmt(res.condition) +
                    "): the closed-loop eigenvectors are numerically dependent, so the poles cannot "
                    "be placed reliably (too ill-conditioned a problem, e.g. many poles per "
                    "input, or (A, B) nearly uncontrollable)");

  // K = Z^-1 U0' (A - X_r D X_r^-1).
  Eigen::ColPivHouseholderQR<Mat> qrXt(Xr.transpose());
  Mat XD = Xr * D;
  Mat M = qrXt.solve(XD.transpose()).transpose();
  res.K = Z.triangularView<Eigen::Upper>().solve(U0.transpose() * (A - M));

  // Verification: eig(A - B K) against the poles, greedy nearest matching.
  const Mat Acl = A - B * res.K;
  Eigen::EigenSolver<Mat> es(Acl, false);
  if (es.info() != Eigen::Success)
    throw Error(ErrorCode::kNoConvergence, "eigenvalues of A - B K did not converge");
  const CVec mu = es.eigenvalues();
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
  return res;
}

Mat place(const Mat& A, const Mat& B, const Eigen::VectorXcd& poles, const PlaceOptions& opt) {
  return solve_place(A, B, poles, opt).K;
}

}  // namespace mt
