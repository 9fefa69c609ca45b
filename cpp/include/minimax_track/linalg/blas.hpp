// An optional BLAS and LAPACK for the large dense kernels, loaded at run time.
//
// The core is compiled for baseline x86-64, so Eigen's own products use SSE2 only. OpenBLAS
// built with DYNAMIC_ARCH (PyPI's scipy-openblas32) chooses its kernels (Haswell: AVX2 + FMA,
// SkylakeX: AVX-512, ...) for the CPU it runs on, so loading it gives the products of large
// problems the machine's instruction set without an illegal instruction on an older CPU, and
// without compiling the core more than once. Nothing links against it: load_blas() opens it
// (dlopen) when the host asks, and without it every kernel below is Eigen's.
//
// Its thread count is set to 1: the core parallelises over realisations (Monte Carlo), and a
// product of a few hundred rows gains little from more threads on these machines.
#pragma once

#include <string>

#include "minimax_track/linalg/francis_schur.hpp"  // schur_eigenvalues, with real_schur
#include "minimax_track/linalg/linalg.hpp"

namespace mt {

struct BlasBackend;  // the loaded library's functions (blas.cpp)

/// A column-major matrix or a block of one (e.g. leftCols): what the BLAS takes with a
/// leading dimension.
using MatView = Eigen::Ref<const Mat, 0, Eigen::OuterStride<>>;

struct BlasInfo {
  bool loaded = false;
  std::string library;  ///< the path given to load_blas ("" when none is loaded)
  std::string core;     ///< OpenBLAS's kernel family for this CPU, e.g. "Haswell" ("" if unknown)
  long min_size = 0;    ///< a kernel goes to the BLAS when its smallest dimension is >= this
};

/// Opens the BLAS/LAPACK library at `path`, whose symbols are named prefix + "dgemm_" etc.
/// (prefix "scipy_" for scipy-openblas, "" for a plain BLAS), and uses it from then on for
/// kernels of at least `min_size` rows and columns. Throws kInvalidOption naming the library
/// or the missing symbol; on failure the previous state is kept.
/// Preconditions: min_size >= 1. Not to be called while other threads run core kernels.
void load_blas(const std::string& path, const std::string& prefix, long min_size);

/// Back to Eigen's kernels for everything (the library stays mapped).
void unload_blas();

/// What load_blas installed.
BlasInfo blas_info();

/// C = op(A) op(B) (op: transpose when the flag is set), C resized; through the BLAS when
/// it is loaded and the product is large enough, else Eigen's product (noalias).
/// Preconditions: the inner dimensions agree; C is none of A, B.
void gemm(const MatView& A, bool transpose_a, const MatView& B, bool transpose_b, Mat& C);

/// C += op(A) op(B), as gemm. Preconditions: C already has the product's shape.
void gemm_add(const MatView& A, bool transpose_a, const MatView& B, bool transpose_b, Mat& C);

/// op(A) op(B) as a new matrix, by gemm: for the verification's products, which Eigen's
/// own (SSE2) kernels made a tenth of a Riccati solve at n = 100.
inline Mat matmul(const MatView& A, bool transpose_a, const MatView& B, bool transpose_b) {
  Mat C;
  gemm(A, transpose_a, B, transpose_b, C);
  return C;
}

/// The real Schur form S = U T U' (U orthogonal, T quasi-triangular with 2 x 2 diagonal
/// blocks for complex pairs): francis_schur up to kFrancisMaxSize rows; above, or when it
/// does not converge, LAPACK's dgees (multishift QR) when the BLAS is loaded and S has at
/// least min_size rows, else Eigen's RealSchur. Returns false when the QR iteration
/// did not converge or S is not finite. Preconditions: S square.
bool real_schur(const Mat& S, Mat& T, Mat& U);
/// T alone, by the same QR iteration (the same T; U is not accumulated, about a third less).
bool real_schur(const Mat& S, Mat& T);

/// The complex Schur form S = U T U^H of a real S (U unitary, T upper triangular): the
/// real one of real_schur, its 2 x 2 blocks then made triangular (complex_from_real_schur).
/// Returns false when the QR iteration did not converge or S is not finite.
/// Preconditions: S square.
bool complex_schur(const Mat& S, Eigen::MatrixXcd& T, Eigen::MatrixXcd& U);

/// The generalized eigenvalues lambda_i = alpha_i / beta_i of the pencil F - lambda E
/// (beta_i = 0: infinite), by LAPACK's dggev (QZ) when the BLAS is loaded and F has at least
/// min_size rows, else Eigen's GeneralizedEigenSolver (unblocked, ~1.5-3x slower from ~60
/// rows). Eigen's QZ gives up on some pencils that LAPACK's solves: level-set pencils
/// within ~1e-10 of a tangent level (23 of 6000 random levels near their norm, measured)
/// or with a pair of crossings close together (a 7-state system at 4 % of the levels near
/// its first). Then LAPACK's when loaded; else Eigen's again on the transposed pencil and on
/// a reflected one (which solved 17 of the 23). Returns false when the QZ iteration did not
/// converge or the pencil is not finite.
/// Preconditions: F and E square, of one size.
bool generalized_eigenvalues(const Mat& F, const Mat& E, CVec& alpha, Vec& beta);
/// An LU factorization with partial pivoting of a square matrix, by LAPACK's dgetrf when
/// the BLAS is loaded and the matrix is large enough, else Eigen's PartialPivLU; the solves
/// of either go to small_kernels.hpp's AVX2 kernel when it takes their size.
class LuFactor {
 public:
  /// Factors W (copied). Preconditions: W square.
  void compute(const Mat& W);
  /// max |u_ii| / min |u_ii| over U's diagonal (Inf when a pivot is 0): a cheap hint.
  double pivot_ratio() const;
  /// 1 / (reciprocal 1-norm condition estimate) of W.
  double condition_estimate() const;
  /// X = W^-1 B. Preconditions: compute() was called; B has W's row count; X is not B.
  void solve(const Mat& B, Mat& X) const;

 private:
  const BlasBackend* lapack_ = nullptr;  // the library that factored W (never unmapped)
  bool own_ = false;                      // the small kernels factored W (small_lu_factor)
  Mat lu_;                                // dgetrf's factors and format (lapack_ or own_)
  Eigen::VectorXi pivots_;                // dgetrf's pivots (lapack_ or own_)
  Mat w_;                                 // W, for the condition estimate (own_)
  double norm1_ = 0.0;                    // ||W||_1, for dgecon (lapack_)
  Eigen::PartialPivLU<Mat> eigen_lu_;     // otherwise
  Eigen::VectorXi source_row_;            // row i of P B is row source_row_(i) of B
};

}  // namespace mt
