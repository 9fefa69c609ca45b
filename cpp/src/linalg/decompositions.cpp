#include "minimax_track/linalg/decompositions.hpp"

#include <complex>
#include <string>

#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/francis_schur.hpp"

namespace mt {

namespace {

[[noreturn]] void no_convergence(const char* what, long n) {
  throw Error(ErrorCode::kNoConvergence, std::string(what) + ": the eigenvalue iteration did "
                                             "not converge (size " + std::to_string(n) + ")");
}

template <class Solver>
void check(const Solver& es, const char* what, long n) {
  if (es.info() != Eigen::Success) no_convergence(what, n);
}

template <class Result, class Solver>
Result symmetric_result(const Solver& es, bool vectors) {
  Result r;
  r.values = es.eigenvalues();
  if (vectors) r.vectors = es.eigenvectors();
  return r;
}

template <class Result, class MatT>
Result jacobi_svd(const MatT& A, int options) {
  Result r;
  Eigen::JacobiSVD<MatT> s(A, options);
  r.values = s.singularValues();
  if (s.computeU()) r.U = s.matrixU();
  if (s.computeV()) r.V = s.matrixV();
  return r;
}

// T and U of a computed Schur form; false when its QR iteration did not converge.
template <class Schur, class MatT>
bool schur_factors(const Schur& schur, MatT& T, MatT& U) {
  if (schur.info() != Eigen::Success) return false;
  T = schur.matrixT();
  U = schur.matrixU();
  return true;
}

int eigen_options(bool vectors) {
  return vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly;
}

}  // namespace

namespace {

// Whether some state's off-diagonal column and row differ by more than kImbalance (1-norms,
// one pass): then the Schur form's eigenvalues are accurate only to ||A||, not to the
// balanced ||D^-1 A D||. A predictor loop in states 1e16 apart gave an eigenvalue of 529 for
// a spectral radius below 1.
constexpr double kImbalance = 16.0;
bool badly_scaled(const Mat& A) {
  const long n = A.rows();
  Vec col = Vec::Zero(n), row = Vec::Zero(n);
  for (long j = 0; j < n; ++j)
    for (long i = 0; i < n; ++i)
      if (i != j) {
        const double v = std::abs(A(i, j));
        col(j) += v;
        row(i) += v;
      }
  for (long i = 0; i < n; ++i)
    if (col(i) > 0.0 && row(i) > 0.0 && (col(i) > kImbalance * row(i) || row(i) > kImbalance * col(i)))
      return true;
  return false;
}

}  // namespace

CVec eigenvalues(const Mat& A, const char* what) {
  // Balanced first when badly scaled, as LAPACK's dgeev (numpy's eigvals) does: an exact
  // similarity (powers of 2, linalg/balance.hpp). Then the Schur form's diagonal:
  // francis_schur's sweeps are about twice as fast as the RealSchur inside EigenSolver at
  // these sizes; EigenSolver stays the fallback.
  Mat Ab;
  Vec d;
  if (A.rows() > 1 && all_finite(A) && badly_scaled(A)) Ab = balanced(A, d);
  const Mat& S = Ab.size() ? Ab : A;
  Mat T;
  if (S.rows() <= kFrancisMaxSize && francis_schur(S, T, nullptr)) return schur_eigenvalues(T);
  Eigen::EigenSolver<Mat> es(S, /*computeEigenvectors=*/false);
  check(es, what, S.rows());
  return es.eigenvalues();
}

EigenPairs eigen_pairs(const Mat& A, const char* what) {
  Eigen::EigenSolver<Mat> es(A, /*computeEigenvectors=*/true);
  check(es, what, A.rows());
  return {es.eigenvalues(), es.eigenvectors()};
}

SymmetricEigen symmetric_eigen(const Mat& S, bool vectors, const char* what) {
  Eigen::SelfAdjointEigenSolver<Mat> es(S, eigen_options(vectors));
  check(es, what, S.rows());
  return symmetric_result<SymmetricEigen>(es, vectors);
}

HermitianEigen hermitian_eigen(const CMat& H, bool vectors, const char* what) {
  Eigen::SelfAdjointEigenSolver<CMat> es(H, eigen_options(vectors));
  check(es, what, H.rows());
  return symmetric_result<HermitianEigen>(es, vectors);
}

SymmetricEigen tridiagonal_eigen(const Vec& diag, const Vec& sub, bool vectors,
                                 const char* what) {
  Eigen::SelfAdjointEigenSolver<Mat> es;
  es.computeFromTridiagonal(diag, sub, eigen_options(vectors));
  check(es, what, diag.size());
  return symmetric_result<SymmetricEigen>(es, vectors);
}

Svd svd(const Mat& A, int options) { return jacobi_svd<Svd>(A, options); }

ComplexSvd svd(const CMat& A, int options) { return jacobi_svd<ComplexSvd>(A, options); }

Vec singular_values(const CMat& A) { return svd(A, 0).values; }

bool eigen_real_schur(const Mat& S, Mat& T, Mat& U) {
  return schur_factors(Eigen::RealSchur<Mat>(S), T, U);
}

bool eigen_real_schur(const Mat& S, Mat& T) {
  Eigen::RealSchur<Mat> schur(S, /*computeU=*/false);
  if (schur.info() != Eigen::Success) return false;
  T = schur.matrixT();
  return true;
}

void complex_from_real_schur(const Mat& T, const Mat& U, CMat& Tc, CMat& Uc) {
  using Cplx = std::complex<double>;
  const long n = T.rows();
  Tc = T.cast<Cplx>();
  Uc = U.cast<Cplx>();
  for (long m = 1; m < n; ++m) {
    const double c = T(m, m - 1);
    if (c == 0.0) continue;
    // B = [a b; c d] has the eigenvector v = [lambda - d; c]: with G the unitary matrix whose
    // first row is v^H / |v|, G B G^H is upper triangular with lambda first.
    const double a = T(m - 1, m - 1), b = T(m - 1, m), d = T(m, m);
    const double p = 0.5 * (a - d);
    const Cplx root = std::sqrt(Cplx(p * p + b * c, 0.0));
    const Cplx mu = p >= 0.0 ? p + root : p - root;  // lambda - d, without cancellation
    const double r = std::hypot(std::abs(mu), c);
    const Cplx cs = mu / r;
    const double sn = c / r;
    // Rows m-1, m from column m-1 on: G = [conj(cs) sn; -sn cs].
    for (long j = m - 1; j < n; ++j) {
      const Cplx x = Tc(m - 1, j), y = Tc(m, j);
      Tc(m - 1, j) = std::conj(cs) * x + sn * y;
      Tc(m, j) = cs * y - sn * x;
    }
    // Columns m-1, m of rows 0..m (and all of U's): times G^H = [cs -sn; sn conj(cs)].
    auto right = [&](CMat& X, long rows) {
      for (long i = 0; i < rows; ++i) {
        const Cplx x = X(i, m - 1), y = X(i, m);
        X(i, m - 1) = cs * x + sn * y;
        X(i, m) = std::conj(cs) * y - sn * x;
      }
    };
    right(Tc, m + 1);
    right(Uc, n);
  }
  Tc.triangularView<Eigen::StrictlyLower>().setZero();  // the rotated-out entries' rounding
}

namespace {

bool eigen_qz(const Mat& F, const Mat& E, CVec& alpha, Vec& beta) {
  Eigen::GeneralizedEigenSolver<Mat> ges(F, E, false);
  if (ges.info() != Eigen::Success) return false;
  alpha = ges.alphas();
  beta = ges.betas();
  return true;
}

}  // namespace

bool eigen_generalized_eigenvalues(const Mat& F, const Mat& E, CVec& alpha, Vec& beta,
                                   bool retry) {
  if (eigen_qz(F, E, alpha, beta)) return true;
  if (!retry) return false;
  // The same eigenvalues from other starting points: the transposed pencil, then the pencil
  // reflected by a fixed Householder matrix (Q F Q, Q E Q). More iterations did not help.
  if (eigen_qz(F.transpose(), E.transpose(), alpha, beta)) return true;
  Vec v = Vec::Ones(F.rows());
  v(0) += 1.0;
  Mat Q = Mat::Identity(F.rows(), F.rows()) - (2.0 / v.squaredNorm()) * v * v.transpose();
  return eigen_qz(Q * F * Q, Q * E * Q, alpha, beta);
}

}  // namespace mt
