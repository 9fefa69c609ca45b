// ||A^k|| <= K R^k from the Stein equation (A/R)' W (A/R) - W = -I (see peak_gain.hpp).
#include <cmath>
#include <limits>

#include "minimax_track/analysis/peak_gain.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/stein.hpp"

namespace mt {

namespace {

// Grid of the default R_sigma: R = rho + (1 - rho) t, t = kGridStep, 2 kGridStep, ..., < 1.
constexpr double kGridStep = 0.05;

// The certificate at R, or a reason why it failed (empty K): W from the Stein solver, its
// residual E = S'WS - W + I bounded with the rounding of forming it (as check_stable), and
// ||E|| < 1, which gives S'WS <= W - (1 - ||E||) I <= W; W > 0 by Cholesky and its
// extreme eigenvalues for K.
struct Attempt {
  DecayBound bound;
  std::string failure;
};

Attempt certify(const Mat& A, double R, double radius) {
  const long n = A.rows();
  Attempt a;
  a.bound.R = R;
  a.bound.radius = radius;
  if (n == 0) return a;
  const Mat S = A / R;
  const SteinSolver stein(S, /*allow_singular=*/true);
  if (!stein.solvable()) {
    a.failure = "the Stein equation (A/R)'W(A/R) - W = -I is singular to working precision";
    return a;
  }
  Mat W = stein.solve_symmetric(-Mat::Identity(n, n));
  W = 0.5 * (W + W.transpose()).eval();
  Mat E = S.transpose() * W * S - W;
  E.diagonal().array() += 1.0;
  const Mat Sa = S.cwiseAbs();
  const double eps = std::numeric_limits<double>::epsilon();
  const double err = E.norm() + 16.0 * double(n + 1) * eps *
                                    ((Sa.transpose() * W.cwiseAbs() * Sa).norm() + W.norm());
  // A finite err means a finite W, whose eigenvalues converge.
  const Vec ev = std::isfinite(err) ? symmetric_eigen(W, false, "the Stein solution W").values
                                    : Vec::Constant(n, std::numeric_limits<double>::quiet_NaN());
  const double lmin = ev(0), lmax = ev(n - 1);
  if (!(err < 1.0) || !(lmin > 0.0) || !std::isfinite(lmax)) {
    a.failure = "its solution W fails the certificate (residual " + fmt(err) +
                " must be < 1, lambda_min(W) = " + fmt(lmin) + " must be > 0)";
    return a;
  }
  a.bound.K = std::sqrt(lmax / lmin);
  a.bound.W = std::move(W);
  return a;
}

double checked_radius(const Mat& A, const char* who) {
  check_square(A, "A");
  check_finite(A, "A");
  const double rho = A.rows() ? spectral_radius(A) : 0.0;
  if (!(rho < 1.0))
    throw Error(ErrorCode::kAssumption,
                std::string(who) + " needs a stable A: its spectral radius is " + fmt(rho, 10) +
                    " >= 1, so no K, R_sigma < 1 with ||A^k|| <= K R_sigma^k exist");
  return rho;
}

}  // namespace

std::vector<DecayBound> decay_bound_grid(const Mat& A) {
  const double rho = checked_radius(A, "decay_bound_grid");
  std::vector<DecayBound> out;
  for (int i = 1; i * kGridStep < 1.0 - 1e-12; ++i) {
    Attempt a = certify(A, rho + (1.0 - rho) * i * kGridStep, rho);
    if (a.failure.empty()) out.push_back(std::move(a.bound));
  }
  return out;
}

DecayBound decay_bound(const Mat& A, std::optional<double> R_sigma) {
  const double rho = checked_radius(A, "decay_bound");
  if (R_sigma) {
    const double R = *R_sigma;
    if (!(R > 0.0 && R < 1.0))
      throw Error(ErrorCode::kInvalidOption, "R_sigma must be in (0, 1), got " + fmt(R));
    if (!(R > rho))
      throw Error(ErrorCode::kAssumption,
                  "R_sigma = " + fmt(R, 10) + " must exceed the spectral radius of A, " +
                      fmt(rho, 10) + " (||A^k|| decays no faster than rho^k)");
    Attempt a = certify(A, R, rho);
    if (!a.failure.empty())
      throw Error(ErrorCode::kNotVerified, "decay_bound at R_sigma = " + fmt(R, 10) +
                                               " (spectral radius " + fmt(rho, 10) + "): " +
                                               a.failure);
    return a.bound;
  }
  std::vector<DecayBound> grid = decay_bound_grid(A);
  if (grid.empty())
    throw Error(ErrorCode::kNotVerified,
                "decay_bound: no R_sigma in (" + fmt(rho, 10) +
                    ", 1) on the grid gives a verified Stein certificate (A too close to "
                    "instability or too non-normal for double precision)");
  size_t best = 0;
  for (size_t i = 1; i < grid.size(); ++i)
    if (grid[i].K / (1.0 - grid[i].R) < grid[best].K / (1.0 - grid[best].R)) best = i;
  return std::move(grid[best]);
}

}  // namespace mt
