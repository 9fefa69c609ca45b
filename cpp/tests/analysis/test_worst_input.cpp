// The worst finite input by Lanczos against the largest singular value of the explicit
// N-step convolution (dense SVD), its growth with N towards the H-infinity norm, and its
// refusals (bad options, zero start, the iteration cap).
#include <cmath>
#include <random>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/analysis/hinf_norm.hpp"
#include "minimax_track/analysis/lti_response.hpp"
#include "minimax_track/analysis/worst_input.hpp"
#include "minimax_track/linalg/error.hpp"

using mt::Mat;
using mt_test::gaussian;

namespace {

// ||L||_2 of the N-step convolution, column by column through lti_response (tested against
// the Toeplitz matrix in test_lti_response), by a dense SVD.
double dense_gain(const Mat& A, const Mat& B, const Mat& C, const Mat& D, long N) {
  const long m = B.cols(), p = C.rows();
  Mat L(N * p, N * m);
  for (long j = 0; j < N * m; ++j) {
    Mat u = Mat::Zero(N, m);
    u(j / m, j % m) = 1.0;
    const Mat y = mt::lti_response(A, B, C, D, u).transpose();
    L.col(j) = Eigen::Map<const mt::Vec>(y.data(), y.size());
  }
  return mt::singular_values(L)(0);
}

mt::ErrorCode code_of(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& s,
                      const mt::WorstInputOptions& o) {
  try {
    mt::worst_finite_input(A, B, C, D, s, o);
  } catch (const mt::Error& e) {
    return e.code();
  }
  return mt::ErrorCode::kCancelled;  // "no error" for these checks
}

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(5);
  const long n = 6, m = 2, p = 3;
  Mat A = gaussian(n, n, gen);
  A *= 0.9 / mt::spectral_radius(A);
  const Mat B = gaussian(n, m, gen), C = gaussian(p, n, gen), D = Mat::Zero(p, m);
  const double hinf = mt::hinf_norm(A, B, C, D).norm;

  double previous = 0.0;
  for (long N : {5L, 20L, 80L, 160L}) {
    const Mat start = Mat::Ones(N, m);
    mt::WorstInputOptions opt;
    opt.tol = 1e-12;
    const mt::WorstInput w = mt::worst_finite_input(A, B, C, D, start, opt);
    const double ref = dense_gain(A, B, C, D, N);
    // Settled to 1e-12 in gain^2 on a small problem: the dense SVD to ~1e-10 relative.
    CHECK(std::abs(w.gain - ref) <= 1e-8 * ref);
    CHECK(std::abs(w.input.norm() - 1.0) <= 1e-12);
    CHECK(std::abs(mt::lti_response(A, B, C, D, w.input).norm() - w.gain) <= 1e-12 * w.gain);
    CHECK(w.gain >= previous);              // ||L_N|| is non-decreasing in N
    CHECK(w.gain <= hinf * (1.0 + 1e-8));   // and below the H-infinity norm
    previous = w.gain;
  }
  CHECK(previous >= 0.95 * hinf);  // 160 steps of a loop with poles <= 0.9: close to it

  // Refusals.
  mt::WorstInputOptions bad;
  bad.tol = 0.0;
  CHECK(code_of(A, B, C, D, Mat::Ones(10, m), bad) == mt::ErrorCode::kInvalidOption);
  bad = {};
  bad.max_iter = 0;
  CHECK(code_of(A, B, C, D, Mat::Ones(10, m), bad) == mt::ErrorCode::kInvalidOption);
  CHECK(code_of(A, B, C, D, Mat::Zero(10, m), {}) == mt::ErrorCode::kAssumption);
  CHECK(code_of(A, B, C, D, Mat::Ones(10, m + 1), {}) == mt::ErrorCode::kShape);
  CHECK(code_of(A, B, C, D, Mat(0, m), {}) == mt::ErrorCode::kShape);
  bad = {};
  bad.max_iter = 2;  // 2 steps cannot settle over kStallSteps = 3 steps on 400 unknowns
  CHECK(code_of(A, B, C, D, Mat::Ones(200, m), bad) == mt::ErrorCode::kNoConvergence);
  bad = {};
  bad.max_basis_bytes = 1000.0;
  CHECK(code_of(A, B, C, D, Mat::Ones(200, m), bad) == mt::ErrorCode::kInvalidOption);
  return mt_test::report();
}
