#include "minimax_track/analysis/worst_input.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "minimax_track/analysis/lti_response.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

namespace {

// Signals as vectors: row k of an N x m signal is entries k m .. k m + m - 1.
Vec to_vec(const Mat& s) {
  const Mat t = s.transpose();
  return Eigen::Map<const Vec>(t.data(), t.size());
}
Mat to_signal(const Vec& v, long N, long m) {
  return Eigen::Map<const Mat>(v.data(), m, N).transpose();
}

}  // namespace

WorstInput worst_finite_input(const Mat& A, const Mat& B, const Mat& C, const Mat& D,
                              const Mat& start, const WorstInputOptions& opt) {
  if (!(opt.tol > 0.0 && opt.tol <= 1e-2))
    throw Error(ErrorCode::kInvalidOption, "tol must be in (0, 1e-2], got " + fmt(opt.tol));
  if (!(opt.max_iter >= 1 && opt.max_iter <= 100000))
    throw Error(ErrorCode::kInvalidOption,
                "max_iter must be in [1, 100000], got " + std::to_string(opt.max_iter));
  lti_response(A, B, C, D, Mat(0, B.cols()));  // checks the system's shapes and finiteness
  const long N = start.rows(), m = B.cols(), size = N * m;
  check_shape(start, "start", -1, m);
  check_finite(start, "start");
  if (N < 1) throw Error(ErrorCode::kShape, "start must have at least one row (step), got 0");
  const long steps = std::min<long>(opt.max_iter, size);
  const double bytes = 8.0 * double(size) * double(steps + 1);
  if (bytes > opt.max_basis_bytes)
    throw Error(ErrorCode::kInvalidOption,
                "the Lanczos basis of " + std::to_string(N) + " steps and max_iter = " +
                    std::to_string(opt.max_iter) + " needs " + fmt(bytes / (1024.0 * 1024 * 1024)) +
                    " GiB, above the cap of " + fmt(opt.max_basis_bytes / (1024.0 * 1024 * 1024)) +
                    " GiB: lower N or max_iter");
  const Vec v0 = to_vec(start);
  const double n0 = v0.norm();
  if (!(n0 > 0.0)) throw Error(ErrorCode::kAssumption, "start must be nonzero");

  Mat Q(size, steps + 1);  // Lanczos vectors as columns
  Q.col(0) = v0 / n0;
  std::vector<double> alpha, beta, history;
  Vec w(size), h;
  for (long k = 0; k < steps; ++k) {
    check_cancelled();
    w = to_vec(lti_adjoint_response(A, B, C, D,
                                    lti_response(A, B, C, D, to_signal(Q.col(k), N, m))));
    alpha.push_back(Q.col(k).dot(w));
    for (int pass = 0; pass < 2; ++pass) {  // twice is enough (Kahan-Parlett)
      h.noalias() = Q.leftCols(k + 1).transpose() * w;
      w.noalias() -= Q.leftCols(k + 1) * h;
    }
    beta.push_back(w.norm());
    // The projected matrix is tridiagonal (alpha, beta) up to the reorthogonalisation;
    // eigenvalues only per step (O(k^2)), the Ritz vector once at the end.
    const Vec diag = Eigen::Map<const Vec>(alpha.data(), k + 1);
    const Vec sub = Eigen::Map<const Vec>(beta.data(), k);
    const double theta = tridiagonal_eigen(diag, sub, false, "the Lanczos matrix").values(k);
    history.push_back(theta);
    const double scale = std::max(theta, std::numeric_limits<double>::min());
    const bool settled =
        long(history.size()) > kStallSteps &&
        history.back() - history[history.size() - 1 - kStallSteps] <= opt.tol * scale;
    if (settled || beta.back() <= 1e-14 * scale || k + 1 == size) {
      const Vec s = tridiagonal_eigen(diag, sub, true, "the Lanczos matrix").vectors.col(k);
      Vec v = Q.leftCols(k + 1) * s;
      if (v.dot(v0) < 0.0) v = -v;  // the eigenvector's sign is arbitrary
      v /= v.norm();
      WorstInput out;
      out.input = to_signal(v, N, m);
      out.gain = lti_response(A, B, C, D, out.input).norm();
      out.steps = int(k + 1);
      out.residual = beta.back() * std::abs(s(k)) / scale;
      return out;
    }
    Q.col(k + 1) = w / beta.back();
  }
  const long last = long(history.size()) - 1;
  throw Error(ErrorCode::kNoConvergence,
              "the worst input of " + std::to_string(N) + " steps did not settle to tol = " +
                  fmt(opt.tol) + " in max_iter = " + std::to_string(opt.max_iter) +
                  " Lanczos steps (gain^2 " + fmt(history.back(), 12) + ", last change " +
                  fmt(history.back() - history[std::max<long>(0, last - kStallSteps)]) +
                  "): raise max_iter or tol");
}

}  // namespace mt
