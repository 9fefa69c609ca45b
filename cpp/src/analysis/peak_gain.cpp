// The l1 norms of impulse responses, summed to a verified tail bound (see peak_gain.hpp).
#include "minimax_track/analysis/peak_gain.hpp"

#include <algorithm>
#include <cmath>

#include "minimax_track/analysis/circle_split.hpp"
#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

namespace {

// Terms between two evaluations of the tail bound: one evaluation costs about as much as
// the grid's size in propagation steps, so the sum overshoots by at most this many terms.
constexpr long kCheckEvery = 32;
// Below this fraction of its a-priori bound an entry's partial sum is rounding: the terms
// carry ~eps of the bound each (a channel the output does not see sums ~1e-17 terms).
constexpr double kNegligible = 1e-13;

// The tail bound of every channel for every certificate (R, W = L L'):
// sum_{k>=0} |c_i A^k x_j| <= ||L^-1 c_i|| ||L' x_j|| / (1 - R); the least over the grid.
class TailBound {
 public:
  TailBound(const std::vector<DecayBound>& grid, const Mat& C) {
    for (const DecayBound& g : grid) {
      Cholesky llt(g.W);  // W > 0 was verified
      Lt_.push_back(llt.upper());
      if (C.rows() == 0) {  // no outputs: no solve with an empty right-hand side (UBSan)
        cw_.push_back(Vec(0));
        continue;
      }
      cw_.push_back(llt.solve_lower_rhs_transposed(C).colwise().norm().transpose() / (1.0 - g.R));
    }
  }
  Mat operator()(const Mat& X) const {
    Mat T = Mat::Constant(cw_.empty() ? 0 : cw_[0].size(), X.cols(), INFINITY);
    for (size_t g = 0; g < Lt_.size(); ++g)
      T = T.cwiseMin(cw_[g] * (Lt_[g] * X).colwise().norm());
    return T;
  }

 private:
  std::vector<Mat> Lt_;
  std::vector<Vec> cw_;
};

struct Sums {
  Mat lower, tail;
  long steps = 0;
  double radius = 0.0;
};

// A stable system: X_k = A^k B once, lower += |C X_k| until the tail bound is small.
Sums sum_stable(const Mat& A, const Mat& B, const Mat& C, const Mat& D, const PeakGainOptions& opt) {
  Sums s;
  s.lower = D.cwiseAbs();
  s.tail = Mat::Zero(D.rows(), D.cols());
  if (A.rows() == 0 || B.cols() == 0 || C.rows() == 0) return s;
  s.radius = spectral_radius(A);
  const std::vector<DecayBound> grid = decay_bound_grid(A);
  if (grid.empty())
    throw Error(ErrorCode::kNotVerified,
                "peak_gain: no decay bound ||A^k|| <= K R^k could be verified for a system of "
                "spectral radius " + fmt(s.radius, 10) + " (too close to 1 or too non-normal)");
  const TailBound tail(grid, C);
  const Mat floor = kNegligible * tail(B);
  Mat X = B, next(B.rows(), B.cols());
  while (true) {
    s.lower += (C * X).cwiseAbs();
    next.noalias() = A * X;
    X.swap(next);
    ++s.steps;
    if (s.steps % kCheckEvery && s.steps < opt.max_steps) continue;
    check_cancelled();
    s.tail = tail(X);
    const Mat need = (opt.rtol * s.lower).cwiseMax(floor);
    Eigen::Index i, j;
    const double worst = (s.tail.array() / need.array().max(1e-300)).maxCoeff(&i, &j);
    if (worst <= 1.0) return s;
    if (s.steps >= opt.max_steps)
      throw Error(ErrorCode::kNoConvergence,
                  "peak_gain: the l1 sum of channel (" + std::to_string(i) + ", " +
                      std::to_string(j) + ") did not converge in " + std::to_string(s.steps) +
                      " terms: partial sum " + fmt(s.lower(i, j)) + ", tail bound " +
                      fmt(s.tail(i, j)) + " > rtol " + fmt(opt.rtol) + " times it (spectral "
                      "radius " + fmt(s.radius, 10) + ": about " +
                      fmt(std::log(opt.rtol) / std::log(s.radius)) + " terms are needed)");
  }
}


}  // namespace

void validate(const PeakGainOptions& opt) {
  auto bad = [](const std::string& what, double v) {
    throw Error(ErrorCode::kInvalidOption, what + ", got " + fmt(v));
  };
  if (!(opt.rtol >= 1e-14 && opt.rtol <= 1e-2)) bad("rtol must be in [1e-14, 1e-2]", opt.rtol);
  if (!(opt.max_steps >= 1 && opt.max_steps <= 1000000000L))
    bad("max_steps must be in [1, 1e9]", double(opt.max_steps));
  if (!(opt.rank_tol > 0.0 && opt.rank_tol <= 1e-2)) bad("rank_tol must be in (0, 1e-2]", opt.rank_tol);
  if (!(opt.tol.circle > 0.0 && opt.tol.circle < 1.0)) bad("tol.circle must be in (0, 1)", opt.tol.circle);
}

PeakGain peak_gain(const Mat& A0, const Mat& B0, const Mat& C0, const Mat& D,
                   const PeakGainOptions& opt) {
  validate(opt);
  check_square(A0, "A");
  const long n = A0.rows();
  check_shape(B0, "B", n, -1);
  check_shape(C0, "C", -1, n);
  check_shape(D, "D", C0.rows(), B0.cols());
  for (auto [M, name] : {std::pair<const Mat*, const char*>{&A0, "A"}, {&B0, "B"}, {&C0, "C"},
                         {&D, "D"}})
    check_finite(*M, name);
  const long p = C0.rows(), m = B0.cols();
  // The gains of the balanced system, which are those of (A, B, C, D): a similarity.
  const Vec dsc = balancing_scales(A0);
  const Mat A = dsc.cwiseInverse().asDiagonal() * A0 * dsc.asDiagonal();
  const Mat B = dsc.cwiseInverse().asDiagonal() * B0, C = C0 * dsc.asDiagonal();
  PeakGain out;
  auto take = [&](const Sums& s) {
    out.lower = s.lower;
    out.upper = s.lower + s.tail;
    out.steps = s.steps;
    out.radius = s.radius;
  };
  if (n == 0 || spectral_radius(A) < 1.0 - opt.tol.circle) {
    take(sum_stable(A, B, C, D, opt));
  } else {
    // Modes on or outside the circle: a channel that sees none of them is exactly the
    // stable part (split_at_circle), summed for all channels at once; the others are Inf.
    CircleSplit split = split_at_circle(A, B, C, opt.tol.circle, opt.rank_tol);
    split.Qo = dsc.asDiagonal() * split.Qo;  // directions of A0's states, for the messages
    take(sum_stable(split.Ts, split.Bs, split.Cs, D, opt));
    for (long i = 0; i < p; ++i)
      for (long j = 0; j < m; ++j)
        if (split.seen(i, j)) {
          out.lower(i, j) = out.upper(i, j) = INFINITY;
          out.unbounded.push_back(
              {i, j, describe_seen_modes(split, i, j, opt.rank_tol, opt.state_names)});
        }
  }
  out.row_lower = out.lower.rowwise().sum();
  out.row_upper = out.upper.rowwise().sum();
  return out;
}

}  // namespace mt
