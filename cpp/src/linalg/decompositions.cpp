#include "minimax_track/linalg/decompositions.hpp"

#include <complex>
#include <string>

#include "minimax_track/linalg/error.hpp"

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

CVec eigenvalues(const Mat& A, const char* what) {
  Eigen::EigenSolver<Mat> es(A, /*computeEigenvectors=*/false);
  check(es, what, A.rows());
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

bool eigen_complex_schur(const Mat& S, CMat& T, CMat& U) {
  return schur_factors(Eigen::ComplexSchur<CMat>(S.cast<std::complex<double>>()), T, U);
}

bool eigen_generalized_eigenvalues(const Mat& F, const Mat& E, CVec& alpha, Vec& beta) {
  Eigen::GeneralizedEigenSolver<Mat> ges(F, E, false);
  if (ges.info() != Eigen::Success) return false;
  alpha = ges.alphas();
  beta = ges.betas();
  return true;
}

}  // namespace mt
