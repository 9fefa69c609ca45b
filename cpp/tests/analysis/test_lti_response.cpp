// The N-step convolution against the explicit block Toeplitz matrix of Markov parameters,
// its adjoint by <L u, y> = <u, L' y>, and the refusal of bad shapes and NaN.
#include <cmath>
#include <random>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/analysis/lti_response.hpp"
#include "minimax_track/linalg/error.hpp"

using mt::Mat;
using mt_test::gaussian;

namespace {

// L (N p x N m): block (k, j) = D for k == j, C A^(k-j-1) B for k > j.
Mat toeplitz(const Mat& A, const Mat& B, const Mat& C, const Mat& D, long N) {
  const long m = B.cols(), p = C.rows();
  Mat L = Mat::Zero(N * p, N * m);
  Mat AkB = B;
  for (long lag = 0; lag < N; ++lag) {
    const Mat h = lag == 0 ? D : Mat(C * AkB);
    if (lag > 0) AkB = A * AkB;
    for (long j = 0; j + lag < N; ++j) L.block((j + lag) * p, j * m, p, m) = h;
  }
  return L;
}

// Rows of an N x k signal stacked into one vector (step by step).
mt::Vec stack(const Mat& s) {
  const Mat t = s.transpose();
  return Eigen::Map<const mt::Vec>(t.data(), t.size());
}

bool throws(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const Mat& u) {
  try {
    mt::lti_response(A, B, C, D, u);
  } catch (const mt::Error&) {
    return true;
  }
  return false;
}

}  // namespace

MT_TEST_MAIN {
  std::mt19937 gen(3);
  const long n = 5, m = 2, p = 3, N = 40;
  Mat A = gaussian(n, n, gen);
  A *= 0.95 / mt::spectral_radius(A);
  const Mat B = gaussian(n, m, gen), C = gaussian(p, n, gen), D = gaussian(p, m, gen);
  const Mat u = gaussian(N, m, gen), y = gaussian(N, p, gen);
  const Mat L = toeplitz(A, B, C, D, N);

  // Same sums in another order: rounding only (~1e-15 relative; 1e-12 leaves 1000x).
  const Mat Lu = mt::lti_response(A, B, C, D, u);
  CHECK(Lu.rows() == N && Lu.cols() == p);
  const mt::Vec ref = L * stack(u);
  CHECK((stack(Lu) - ref).norm() <= 1e-12 * ref.norm());
  const Mat Lty = mt::lti_adjoint_response(A, B, C, D, y);
  CHECK(Lty.rows() == N && Lty.cols() == m);
  const mt::Vec ref_t = L.transpose() * stack(y);
  CHECK((stack(Lty) - ref_t).norm() <= 1e-12 * ref_t.norm());
  const double lhs = stack(Lu).dot(stack(y)), rhs = stack(u).dot(stack(Lty));
  CHECK(std::abs(lhs - rhs) <= 1e-12 * stack(Lu).norm() * stack(y).norm());

  // N = 0 and n = 0 (a static gain D).
  CHECK(mt::lti_response(A, B, C, D, Mat(0, m)).rows() == 0);
  const Mat D_only = mt::lti_response(Mat(0, 0), Mat(0, m), Mat(p, 0), D, u);
  CHECK((D_only - u * D.transpose()).norm() <= 1e-14 * D_only.norm());

  // Refused: wrong columns, mismatched B, NaN.
  CHECK(throws(A, B, C, D, Mat::Zero(N, m + 1)));
  CHECK(throws(A, Mat::Zero(n + 1, m), C, D, u));
  Mat bad = u;
  bad(3, 1) = std::nan("");
  CHECK(throws(A, B, C, D, bad));
  return mt_test::report();
}
