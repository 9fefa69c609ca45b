#include "minimax_track/linalg/blas.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/francis_schur.hpp"
#include "minimax_track/linalg/small_kernels.hpp"

namespace mt {

namespace {

// Fortran BLAS/LAPACK calling convention, 32-bit integers (scipy-openblas32, reference BLAS).
using DgemmFn = void (*)(const char*, const char*, const int*, const int*, const int*,
                         const double*, const double*, const int*, const double*, const int*,
                         const double*, double*, const int*);
using DgetrfFn = void (*)(const int*, const int*, double*, const int*, int*, int*);
using DgetrsFn = void (*)(const char*, const int*, const int*, const double*, const int*,
                          const int*, double*, const int*, int*);
using DgeconFn = void (*)(const char*, const int*, const double*, const int*, const double*,
                          double*, double*, int*, int*);
using DgeesFn = void (*)(const char*, const char*, int (*)(const double*, const double*),
                         const int*, double*, const int*, int*, double*, double*, double*,
                         const int*, double*, const int*, int*, int*);
using DggevFn = void (*)(const char*, const char*, const int*, double*, const int*, double*,
                         const int*, double*, double*, double*, double*, const int*, double*,
                         const int*, double*, const int*, int*);
using SetThreadsFn = void (*)(int);
using CorenameFn = char* (*)();

}  // namespace

struct BlasBackend {
  DgemmFn dgemm = nullptr;
  DgetrfFn dgetrf = nullptr;
  DgetrsFn dgetrs = nullptr;
  DgeconFn dgecon = nullptr;
  DgeesFn dgees = nullptr;
  DggevFn dggev = nullptr;
  BlasInfo info;
};

namespace {


// Published once per load_blas and never freed, so that a kernel running while another
// load happens never sees a dangling table.
std::atomic<const BlasBackend*> g_blas_backend{nullptr};

const BlasBackend* blas_backend_for(long smallest_dimension) {
  const BlasBackend* b = g_blas_backend.load(std::memory_order_acquire);
  return b && smallest_dimension >= b->info.min_size ? b : nullptr;
}

template <class Fn>
Fn blas_symbol(void* lib, const std::string& name, const std::string& path) {
  void* p = dlsym(lib, name.c_str());
  if (!p)
    throw Error(ErrorCode::kInvalidOption, "the BLAS library " + path + " has no symbol " + name);
  return reinterpret_cast<Fn>(p);
}

void blas_gemm_into(const MatView& A, bool ta, const MatView& B, bool tb, double beta, Mat& C) {
  const long m = ta ? A.cols() : A.rows(), k = ta ? A.rows() : A.cols();
  const long n = tb ? B.rows() : B.cols();
  // The small kernels first: up to their limit they beat the BLAS's call and packing.
  if (small_gemm(m, n, k, A.data(), std::max<long>(1, A.outerStride()), ta, B.data(),
                 std::max<long>(1, B.outerStride()), tb, C.data(), std::max<long>(1, m), beta != 0.0))
    return;
  if (const BlasBackend* b = blas_backend_for(std::min({m, n, k}))) {
    const int im = int(m), in = int(n), ik = int(k), lda = int(std::max<long>(1, A.outerStride())),
              ldb = int(std::max<long>(1, B.outerStride())), ldc = int(std::max<long>(1, m));
    const double one = 1.0;
    b->dgemm(ta ? "T" : "N", tb ? "T" : "N", &im, &in, &ik, &one, A.data(), &lda, B.data(), &ldb,
             &beta, C.data(), &ldc);
    return;
  }
  if (beta == 0.0) C.setZero();  // beta is 0 (gemm) or 1 (gemm_add)
  if (!ta && !tb) C.noalias() += A * B;
  else if (ta && !tb) C.noalias() += A.transpose() * B;
  else if (!ta && tb) C.noalias() += A * B.transpose();
  else C.noalias() += A.transpose() * B.transpose();
}

}  // namespace

void load_blas(const std::string& path, const std::string& prefix, long min_size) {
  if (min_size < 1)
    throw Error(ErrorCode::kInvalidOption, "min_size must be >= 1, got " + std::to_string(min_size));
  // OpenBLAS sizes its thread pool when it is loaded, from this variable: with one thread no
  // idle workers spin beside the core's own (measured: 3 % of a solve otherwise).
  const char* before = std::getenv("OPENBLAS_NUM_THREADS");
  const std::string saved = before ? before : "";
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (before) setenv("OPENBLAS_NUM_THREADS", saved.c_str(), 1);
  else unsetenv("OPENBLAS_NUM_THREADS");
  if (!lib) {
    const char* why = dlerror();
    throw Error(ErrorCode::kInvalidOption,
                "cannot load the BLAS library " + path + ": " + (why ? why : "unknown error"));
  }
  auto* b = new BlasBackend;
  try {
    b->dgemm = blas_symbol<DgemmFn>(lib, prefix + "dgemm_", path);
    b->dgetrf = blas_symbol<DgetrfFn>(lib, prefix + "dgetrf_", path);
    b->dgetrs = blas_symbol<DgetrsFn>(lib, prefix + "dgetrs_", path);
    b->dgecon = blas_symbol<DgeconFn>(lib, prefix + "dgecon_", path);
    b->dgees = blas_symbol<DgeesFn>(lib, prefix + "dgees_", path);
    b->dggev = blas_symbol<DggevFn>(lib, prefix + "dggev_", path);
  } catch (...) {
    delete b;
    throw;
  }
  if (void* p = dlsym(lib, (prefix + "openblas_set_num_threads").c_str()))
    reinterpret_cast<SetThreadsFn>(p)(1);
  if (void* p = dlsym(lib, (prefix + "openblas_get_corename").c_str()))
    if (const char* name = reinterpret_cast<CorenameFn>(p)()) b->info.core = name;
  b->info.loaded = true;
  b->info.library = path;
  b->info.min_size = min_size;
  g_blas_backend.store(b, std::memory_order_release);
}

void unload_blas() { g_blas_backend.store(nullptr, std::memory_order_release); }

BlasInfo blas_info() {
  const BlasBackend* b = g_blas_backend.load(std::memory_order_acquire);
  return b ? b->info : BlasInfo{};
}

void gemm(const MatView& A, bool transpose_a, const MatView& B, bool transpose_b, Mat& C) {
  C.resize(transpose_a ? A.cols() : A.rows(), transpose_b ? B.rows() : B.cols());
  blas_gemm_into(A, transpose_a, B, transpose_b, 0.0, C);
}

void gemm_add(const MatView& A, bool transpose_a, const MatView& B, bool transpose_b, Mat& C) {
  blas_gemm_into(A, transpose_a, B, transpose_b, 1.0, C);
}

namespace {

// dgees on T = S; U (when given) receives the Schur vectors.
bool lapack_real_schur(const BlasBackend* b, const Mat& S, Mat& T, Mat* U) {
  const int n = int(S.rows());
  T = S;
  double unused = 0.0;
  if (U) U->resize(n, n);
  double* vs = U ? U->data() : &unused;
  const int ldvs = U ? n : 1;
  const char* jobvs = U ? "V" : "N";
  Eigen::VectorXd wr(n), wi(n);
  int sdim = 0, info = 0, lwork = -1;
  double query = 0.0;
  b->dgees(jobvs, "N", nullptr, &n, T.data(), &n, &sdim, wr.data(), wi.data(), vs, &ldvs,
           &query, &lwork, nullptr, &info);
  lwork = std::max(3 * n, int(query));
  Eigen::VectorXd work(lwork);
  b->dgees(jobvs, "N", nullptr, &n, T.data(), &n, &sdim, wr.data(), wi.data(), vs, &ldvs,
           work.data(), &lwork, nullptr, &info);
  return info == 0;
}

}  // namespace

bool real_schur(const Mat& S, Mat& T, Mat& U) {
  // NaN or Inf: no Schur form, and LAPACK's QR sweeps would spin to their iteration cap
  // (measured: 27 s at n = 120).
  if (!all_finite(S)) return false;
  if (S.rows() <= kFrancisMaxSize && francis_schur(S, T, &U)) return true;
  const BlasBackend* b = blas_backend_for(S.rows());
  return b ? lapack_real_schur(b, S, T, &U) : eigen_real_schur(S, T, U);
}

bool real_schur(const Mat& S, Mat& T) {
  if (!all_finite(S)) return false;  // as above
  if (S.rows() <= kFrancisMaxSize && francis_schur(S, T, nullptr)) return true;
  const BlasBackend* b = blas_backend_for(S.rows());
  return b ? lapack_real_schur(b, S, T, nullptr) : eigen_real_schur(S, T);
}

bool complex_schur(const Mat& S, Eigen::MatrixXcd& T, Eigen::MatrixXcd& U) {
  // From the real Schur form (NaN or Inf refused there): a real QR iteration, LAPACK's or
  // Eigen's, costs about a quarter of zgees' complex one (issue 14: 4x at n = 60).
  Mat Tr, Ur;
  if (!real_schur(S, Tr, Ur)) return false;
  complex_from_real_schur(Tr, Ur, T, U);
  return true;
}

bool generalized_eigenvalues(const Mat& F, const Mat& E, CVec& alpha, Vec& beta) {
  if (!all_finite(F) || !all_finite(E)) return false;  // as real_schur
  const BlasBackend* b = blas_backend_for(F.rows());
  if (!b) {
    b = g_blas_backend.load(std::memory_order_acquire);  // LAPACK's at any size (header)
    if (eigen_generalized_eigenvalues(F, E, alpha, beta, /*retry=*/!b)) return true;
    if (!b) return false;
  }
  const int n = int(F.rows()), one = 1;
  Mat A = F, B = E;  // overwritten by the generalized Schur form
  Vec ar(n), ai(n);
  beta.resize(n);
  double query = 0.0, none = 0.0;
  int lwork = -1, info = 0;
  b->dggev("N", "N", &n, A.data(), &n, B.data(), &n, ar.data(), ai.data(), beta.data(), &none,
           &one, &none, &one, &query, &lwork, &info);
  lwork = std::max(8 * n, int(query));
  Vec work(lwork);
  b->dggev("N", "N", &n, A.data(), &n, B.data(), &n, ar.data(), ai.data(), beta.data(), &none,
           &one, &none, &one, work.data(), &lwork, &info);
  alpha.resize(n);
  for (int i = 0; i < n; ++i) alpha(i) = std::complex<double>(ar(i), ai(i));
  return info == 0;
}

void LuFactor::compute(const Mat& W) {
  lapack_ = blas_backend_for(W.rows());
  const int n = int(W.rows());
  source_row_.resize(n);
  own_ = false;
  lu_ = W;
  pivots_.resize(n);
  if (lapack_) {
    norm1_ = n ? W.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
    int info = 0;  // > 0: an exact zero pivot, which pivot_ratio() reports as Inf
    lapack_->dgetrf(&n, &n, lu_.data(), &n, pivots_.data(), &info);
  } else {
    // Below the BLAS's size: the small kernels' LU (dgetrf's format and pivoting, half the
    // instructions of Eigen's at n = 14), with or without a loaded BLAS (the same bits either
    // way). W is kept for the condition estimate, which is rare (pivot_ratio screens first).
    own_ = n > 0 && small_lu_factor(n, lu_.data(), n, pivots_.data());
    if (!own_) {
      eigen_lu_.compute(W);
      const auto& to = eigen_lu_.permutationP().indices();  // P B has row i of B at row to(i)
      for (int i = 0; i < n; ++i) source_row_(to(i)) = i;
      return;
    }
    w_ = W;
  }
  // dgetrs swaps rows i and pivots(i) - 1 of B in turn: the same swaps on 0 .. n-1.
  for (int i = 0; i < n; ++i) source_row_(i) = i;
  for (int i = 0; i < n; ++i) std::swap(source_row_(i), source_row_(pivots_(i) - 1));
}

double LuFactor::pivot_ratio() const {
  const auto piv = (lapack_ || own_ ? lu_ : eigen_lu_.matrixLU()).diagonal().cwiseAbs();
  if (piv.size() == 0) return 1.0;
  const double pmin = piv.minCoeff();
  return pmin > 0.0 ? piv.maxCoeff() / pmin : std::numeric_limits<double>::infinity();
}

double LuFactor::condition_estimate() const {
  double rc = 0.0;
  if (own_) {
    rc = Eigen::PartialPivLU<Mat>(w_).rcond();
  } else if (!lapack_) {
    rc = eigen_lu_.rcond();
  } else {
    const int n = int(lu_.rows());
    Eigen::VectorXd work(4 * std::max(1, n));
    Eigen::VectorXi iwork(std::max(1, n));
    int info = 0;
    lapack_->dgecon("1", &n, lu_.data(), &n, &norm1_, &rc, work.data(), iwork.data(), &info);
  }
  return rc > 0.0 ? 1.0 / rc : std::numeric_limits<double>::infinity();
}

void LuFactor::solve(const Mat& B, Mat& X) const {
  // Either factorisation (LAPACK and Eigen store L and U alike) goes to the small kernels'
  // solve when they take its size: they beat dgetrs and Eigen's triangular solves there.
  // (The small kernels' own factors, own_, imply their solve: the same instruction set and
  // size limit.)
  const Mat& factors = lapack_ || own_ ? lu_ : eigen_lu_.matrixLU();
  const long n = factors.rows();
  X.resize(n, B.cols());
  if (small_lu_solve(n, factors.data(), std::max<long>(1, n), source_row_.data(), B.cols(),
                     B.data(), std::max<long>(1, B.rows()), X.data(), std::max<long>(1, n)))
    return;
  if (!lapack_) {
    X = eigen_lu_.solve(B);
    return;
  }
  X = B;
  const int in = int(n), nrhs = int(B.cols());
  int info = 0;
  lapack_->dgetrs("N", &in, &nrhs, lu_.data(), &in, pivots_.data(), X.data(), &in, &info);
}

}  // namespace mt
