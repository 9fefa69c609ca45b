#include "minimax_track/analysis/level_set.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/validate.hpp"
#include "minimax_track/riccati/dare.hpp"

namespace mt {

namespace {

// A pencil eigenvalue within this of the unit circle is a crossing. A true crossing is
// computed to about eps / (distance to its partner) ~ 1e-12 at the levels used (at least
// 2 rtol below a peak); a false one only costs a midpoint evaluation that does not raise
// the bound, which ends the iteration.
constexpr double kCrossing = 1e-6;

// Doublings of the Riccati test. Near a peak the closed loop's slowest mode is within
// ~1e-7 of the circle, which takes ~25 doublings to settle (the random systems measured:
// 14-28 at 2e-8 above their norm). A level with a crossing cannot be told from that
// earlier: the iterates of both grow like 2^k until the slow mode settles (an early stop on
// changes that stopped falling refused 35 of 300 certifiable levels), so it runs to the cap.
constexpr int kCertificateDoublings = 40;

}  // namespace

LevelSet level_set(const Mat& A, const Mat& B0, const Mat& C0, const Mat& D0, double gamma) {
  const double bn = B0.stableNorm(), cn = C0.stableNorm();
  const double t = (bn > 0.0 && cn > 0.0) ? std::sqrt(cn) / std::sqrt(bn) : 1.0;
  // (the fuzz found B = 1e300, C = 1e-101 giving gamma^2 = Inf without the scaling)
  const Mat B = B0 * (t / std::sqrt(gamma)), C = C0 / (t * std::sqrt(gamma)), D = D0 / gamma;
  Mat R = -D.transpose() * D;
  R.diagonal().array() += 1.0;
  Cholesky llt(R);  // gamma > sigma_max(D), so R > 0
  if (!llt.ok())
    throw Error(ErrorCode::kBreakdown, "hinf_norm: gamma^2 I - D'D is not positive definite "
                                       "at gamma = " + fmt(gamma));
  const Mat RDC = llt.solve(D.transpose() * C);
  LevelSet s;
  s.gamma = gamma;
  s.Ab = A + B * RDC;
  s.Bn = llt.solve_lower_rhs_transposed(B).transpose();  // B L'^-1 with R = L L'
  s.G = s.Bn * s.Bn.transpose();                          // B R^-1 B'
  s.H = C.transpose() * C + (C.transpose() * D) * RDC;
  // Symmetric to rounding; exactly so for the Riccati test's input checks.
  s.G = 0.5 * (s.G + s.G.transpose()).eval();
  s.H = 0.5 * (s.H + s.H.transpose()).eval();
  return s;
}

std::vector<double> crossings(const LevelSet& level) {
  const long n = level.Ab.rows();
  // The QZ iteration on the pencil itself. Turning it into the matrix E^-1 F (with Ab'^-1)
  // was 2-3x faster but lost crossings near a sharp peak (the quadrotor's game loop at
  // 2 x gamma: the sweep then found more than the level set), even with rcond(Ab) > 1e-6.
  Mat F = Mat::Zero(2 * n, 2 * n), E = Mat::Zero(2 * n, 2 * n);
  F.topLeftCorner(n, n) = level.Ab;
  F.topRightCorner(n, n) = level.G;
  F.bottomRightCorner(n, n).setIdentity();
  E.topLeftCorner(n, n).setIdentity();
  E.bottomLeftCorner(n, n) = level.H;
  E.bottomRightCorner(n, n) = level.Ab.transpose();
  CVec alpha;
  Vec beta;
  if (!generalized_eigenvalues(F, E, alpha, beta))  // LAPACK's dggev from min_size rows
    throw Error(ErrorCode::kNoConvergence, "hinf_norm: the QZ iteration of the level-set pencil "
                                           "did not converge (or the pencil overflowed) at "
                                           "gamma = " + fmt(level.gamma));
  const double scale = std::max(F.norm(), E.norm());
  std::vector<double> w;
  for (long i = 0; i < 2 * n; ++i) {
    if (std::abs(beta(i)) <= std::numeric_limits<double>::epsilon() * scale) continue;  // infinite
    const std::complex<double> lambda = alpha(i) / beta(i);
    if (std::abs(std::abs(lambda) - 1.0) <= kCrossing) w.push_back(std::abs(std::arg(lambda)));
  }
  std::sort(w.begin(), w.end());
  return w;
}

bool no_crossing_certified(const LevelSet& level, double residual_tol) {
  DareOptions opt;
  opt.max_iter = kCertificateDoublings;
  opt.residual_tol = 1.0;  // decided below, as a backward error in H alone
  DareResult r;
  try {
    // The doubling form of the bounded-real equation: its G is the pencil's -G.
    r = solve_dare_sda(level.Ab, -level.G, level.H, opt);
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kCancelled || is_input_error(e.code())) throw;
    return false;  // no stabilising solution found: the pencil decides
  }
  // dare_residual is relative to ||H|| + ||T|| (T the equation's right-hand side term, which
  // is X - H - residual, so at most 2 ||H|| + ||X|| with it): X solves the equation with H
  // moved by at most residual_tol ||H||.
  const double hn = level.H.norm();
  if (!(r.residual * (2.0 * hn + r.X.norm()) <= residual_tol * hn)) return false;
  // The bounded-real lemma's conditions on that solution, necessary at a level above the
  // norm: X >= 0 and gamma^2 I - D'D - B'XB > 0 (here I - Bn' X Bn).
  if (!(min_eig_relative(r.X) >= -Tolerances{}.solution_psd)) return false;
  Mat S = -(level.Bn.transpose() * r.X * level.Bn);
  S.diagonal().array() += 1.0;
  return Cholesky(0.5 * (S + S.transpose())).ok();
}

}  // namespace mt
