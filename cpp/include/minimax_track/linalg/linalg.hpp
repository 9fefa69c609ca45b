// Small dense linear-algebra helpers shared by the synthesis steps.
#pragma once

#include <cmath>

#include <Eigen/Dense>

namespace mt {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using CMat = Eigen::MatrixXcd;
using CVec = Eigen::VectorXcd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Spectral radius max |eig(A)|. A must be square.
double spectral_radius(const Mat& A);
/// max |lambda_i| of eigenvalues already computed (0 for none).
double spectral_radius_of(const CVec& eigenvalues);

/// Singular values, largest first (decompositions.hpp has the complex ones and the vectors).
Vec singular_values(const Mat& A);

/// 2-norm condition number sigma_max / sigma_min (Inf when singular or empty).
double condition_number(const Mat& A);

/// 1-norm condition estimate from an LU factorisation (cheap; Inf when singular).
double condition_estimate(const Mat& A);

/// Numerical rank: singular values above rtol * sigma_max.
int numerical_rank(const Mat& A, double rtol);

/// Moore-Penrose pseudo-inverse by SVD; singular values below rtol * sigma_max are
/// treated as zero.
Mat pinv(const Mat& A, double rtol = 1e-12);

/// Relative distance from symmetry ||A - A'||_F / max(||A||_F, tiny).
double asymmetry(const Mat& A);

/// Smallest eigenvalue of the symmetric part of A, divided by max(||A||_2, tiny).
double min_eig_relative(const Mat& A);

/// Maximum absolute entry, and whether every entry is finite.
bool all_finite(const Mat& A);

/// ||M||_F without over- or underflow: Eigen's norm() (which squares the entries: Inf
/// beyond ~1e154, digits lost below ~1e-154) where that stays in range, else stableNorm()
/// (a scaled sum, several times dearer). For any dense expression (a column segment, a row).
/// Preconditions: M finite.
template <class Derived>
double frobenius_norm(const Eigen::MatrixBase<Derived>& M) {
  const double v = M.norm();
  return std::isfinite(v) && v > 1e-140 ? v : M.stableNorm();
}

/// The exponent e with max |M_ij| in [2^(e-1), 2^e) (0 for a zero or empty M): M 2^-e has
/// entries below 1 in magnitude. Preconditions: M finite.
int magnitude_exponent(const Mat& M);

/// M <- M 2^e entry by entry: exact while the entries stay in the normal range (2^e itself
/// over- or underflows for e near the exponent range's ends, so it is not formed).
void scale_by_power_of_two(Mat& M, int e);

}  // namespace mt
