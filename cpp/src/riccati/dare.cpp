#include "minimax_track/riccati/dare.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/stability.hpp"
#include "minimax_track/linalg/validate.hpp"
#include "minimax_track/riccati/dare_balance.hpp"
#include "minimax_track/riccati/dare_condition.hpp"
#include "minimax_track/riccati/dare_control.hpp"
#include "minimax_track/riccati/dare_diagnose.hpp"
#include "minimax_track/riccati/dare_schur.hpp"
#include "minimax_track/riccati/stein.hpp"

namespace mt {

namespace {

// X <- (X + X') / 2 in place, each pair once: the same numbers as the expression with a
// temporary (addition commutes; 0.5 (x + x) = x), without its allocation and copy.
void symmetrize(Mat& X) {
  const long n = X.rows();
  for (long j = 0; j < n; ++j)
    for (long i = j + 1; i < n; ++i) X(i, j) = X(j, i) = 0.5 * (X(i, j) + X(j, i));
}

// Doubling forms G = B R^-1 B', which loses about log10 cond(R) digits: above this the
// Schur method on the extended pencil (which never inverts R) is used instead.
constexpr double kDoublingMaxCondR = 1e8;
// A residual above this (relative), or above n eps (the rounding of the residual's own n-term
// products), is worth a Newton step; below it rounding dominates and a step (one Schur form
// and a Stein solve, O(n^3)) buys nothing.
constexpr double kRefineResidual = 1e-14;
// Closed loops with a radius above 1 - this get the condition-aware stability test even
// when no condition estimate was asked for.
constexpr double kConditionRadius = 1e-4;
// An eigenvalue closer to the circle than this many first-order errors is checked against
// the data's unit-circle modes.
constexpr double kAmbiguity = 100.0;
// A verified solution whose equation has a condition estimate above this (fewer than ~4
// digits) is solved again in balanced coordinates when its states are badly scaled, and the
// better conditioned of the two is returned.
constexpr double kBalanceCondition = 1e12;
// ... provided some of its balancing scales lie beyond this factor either way (of 200
// well-scaled Gaussian systems, 31 had scales of 1/2 or 2, for which the second solve would
// be the first again). Scales all alike count too: with n = 1, B = 7e97, R = 1e-145 and
// Q = 1e-71, G = B R^-1 B' overflows, and x = 2^k x_b brings G and Q together. (Scaling the
// inputs as well, by the balancing's input scales, solved no more of the fuzz's cases.)
constexpr double kBalanceSpread = 16.0;
// Newton steps at most (each at least halves the residual when accepted).
constexpr int kMaxRefinements = 3;

// (I + G X)^-1 A: the closed loop of the doubling form (A_k with X = H_k), through the
// small kernels or the BLAS (linalg/blas.hpp) like the doubling's own products.
Mat closed_loop_from(const Mat& A, const Mat& G, const Mat& X) {
  Mat W, S;
  gemm(G, false, X, false, W);
  W.diagonal().array() += 1.0;
  LuFactor lu;
  lu.compute(W);
  lu.solve(A, S);
  return S;
}

void check_nonempty(const Mat& A) {
  if (A.rows() == 0)
    throw Error(ErrorCode::kShape, "A is 0 x 0: a Riccati equation needs at least one state");
}

}  // namespace

void validate(const DareOptions& opt) {
  if (!(opt.max_iter >= 1 && opt.max_iter <= kMaxDoublings))
    throw Error(ErrorCode::kInvalidOption, "max_iter must be in [1, " + std::to_string(kMaxDoublings) +
                                               "], got " + std::to_string(opt.max_iter));
  if (!(opt.tol > 0.0 && opt.tol < 1.0))
    throw Error(ErrorCode::kInvalidOption, "tol must be in (0, 1), got " + fmt(opt.tol));
  if (!(opt.residual_tol > 0.0 && opt.residual_tol <= 1.0))
    throw Error(ErrorCode::kInvalidOption, "residual_tol must be in (0, 1], got " + fmt(opt.residual_tol));
  if (!(opt.stall_doublings >= 0 && opt.stall_doublings <= kMaxDoublings))
    throw Error(ErrorCode::kInvalidOption, "stall_doublings must be in [0, " +
                                               std::to_string(kMaxDoublings) + "], got " +
                                               std::to_string(opt.stall_doublings));
  if (!(opt.breakdown_cond > 1.0) || !std::isfinite(opt.breakdown_cond))
    throw Error(ErrorCode::kInvalidOption,
                "breakdown_cond must be finite and > 1, got " + fmt(opt.breakdown_cond));
}

SdaIteration::SdaIteration(const Mat& A, const Mat& G, const Mat& H) : A_(A), G_(G), H_(H) {
  check_nonempty(A);
  symmetrize(G_);
  symmetrize(H_);
  const long n = A_.rows();
  W_.resize(n, n);
  rhs_.resize(n, 2 * n);
  sol_.resize(n, 2 * n);
  t1_.resize(n, n);
  t2_.resize(n, n);
}

double SdaIteration::step(double breakdown_cond) {
  const long n = A_.rows();
  // The products and the LU go to the BLAS when one is loaded (linalg/blas.hpp): they are
  // all of the O(n^3) work here.
  gemm(G_, false, H_, false, W_);
  W_.diagonal().array() += 1.0;
  lu_.compute(W_);
  // The pivot ratio is free; the 1-norm condition estimate (as costly as the LU at small
  // n) is only needed when the pivots hint at near-singularity.
  double cond = lu_.pivot_ratio();
  if (!(cond < 1e8)) cond = lu_.condition_estimate();
  if (!(cond < breakdown_cond))
    throw Error(ErrorCode::kBreakdown,
                "doubling broke down: I + G_k H_k is singular to working precision "
                "(condition estimate " + fmt(cond) + " > " + fmt(breakdown_cond) + ")");
  rhs_.leftCols(n) = A_;
  rhs_.rightCols(n) = G_;
  lu_.solve(rhs_, sol_);  // [(I + G H)^-1 A, (I + G H)^-1 G]
  // H+ = H + A' H (I + G H)^-1 A
  gemm(H_, false, sol_.leftCols(n), false, t1_);
  gemm_add(A_, true, t1_, false, H_);
  // G+ = G + A (I + G H)^-1 G A'
  gemm(A_, false, sol_.rightCols(n), false, t1_);
  gemm_add(t1_, false, A_, true, G_);
  // A+ = A (I + G H)^-1 A
  gemm(A_, false, sol_.leftCols(n), false, t2_);
  A_.swap(t2_);
  symmetrize(G_);
  symmetrize(H_);
  if (!all_finite(A_) || !all_finite(G_) || !all_finite(H_))
    throw Error(ErrorCode::kBreakdown, "doubling produced NaN or Inf (the iterates overflowed)");
  return cond;
}

double SdaIteration::stability_bound(int doublings) const {
  // A_k = (I + G_k X) S^(2^k) with S the closed loop, so ||(I + G_k X)^-1 A_k||_F bounds
  // rho(S)^(2^k) from above. A unit-modulus mode keeps that norm >= 1 however it is rounded,
  // so a value <= 1/2 proves stability with a margin, provided the identity holds to
  // rounding: the error of X is amplified by ||G_k||, which grows without bound when a
  // unit-circle mode is not excited. Beyond kMaxGainGrowth the bound proves nothing.
  constexpr double kMaxGainGrowth = 1e4;
  if (!(G_.norm() * H_.norm() <= kMaxGainGrowth)) return INFINITY;
  const double f = closed_loop_from(A_, G_, H_).norm();
  if (!(f <= 0.5)) return INFINITY;
  // Repeated squaring perturbs log |lambda| by a few eps, so a bound this close to 1 could
  // be a unit-modulus mode rounded inwards: it proves nothing.
  constexpr double kBoundMargin = 1e-8;
  const double bound = std::pow(f, std::ldexp(1.0, -doublings));
  return bound <= 1.0 - kBoundMargin ? bound : INFINITY;
}

double dare_residual(const Mat& A, const Mat& G, const Mat& H, const Mat& X) {
  const Mat S = closed_loop_from(A, G, X);
  Mat AX, T;
  gemm(A, true, X, false, AX);
  gemm(AX, false, S, false, T);
  double denom = H.norm() + T.norm();
  if (denom == 0.0) denom = 1.0;
  double r = (X - T - H).norm() / denom;
  return std::isfinite(r) ? r : INFINITY;
}

namespace {

// Doubling to convergence; fills X, iterations, breakdown_condition and the stability bound.
void run_doubling(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt, DareResult& res) {
  SdaIteration it(A, G, H);
  double change = INFINITY;
  Mat Hold;
  const double a0 = A.norm();
  int high = 0;  // consecutive doublings with ||A_k|| >= ||A_0|| / 2 (DareOptions::stall_doublings)
  bool converged = false;
  double previous = INFINITY;  // the last doubling's relative change
  for (int k = 0; k < opt.max_iter; ++k) {
    check_cancelled();
    Hold = it.H();
    res.breakdown_condition = std::max(res.breakdown_condition, it.step(opt.breakdown_cond));
    res.iterations = k + 1;
    change = (it.H() - Hold).norm();
    const double rel = change / std::max(it.H().norm(), 1e-300), an = it.A().norm();
    converged = rel <= opt.tol || an == 0.0;
    // In the quadratic phase the changes follow c_{k+1} ~ (c_k / c_{k-1}^2) c_k^2 (MDARE of
    // the quadrotor: 1e-5, 2e-9, then 3e-17). When that prediction is below tol, the next
    // doubling would only confirm (one of ~12; the residual check verifies X either way).
    converged = converged || (std::isfinite(previous) && rel < 1e-6 && rel <= std::pow(previous, 1.5) &&
                              rel * rel * (rel / (previous * previous)) <= opt.tol);
    previous = rel;
    if (converged) break;
    high = an >= 0.5 * a0 ? high + 1 : 0;
    if (opt.stall_doublings > 0 && k + 1 >= opt.stall_doublings && high >= kStallWindow)
      throw DoublingStalled(ErrorCode::kNoConvergence,
                  "Riccati doubling stopped early after " + std::to_string(k + 1) +
                      " doublings: ||A_k|| = " + fmt(an) + " has stayed at or above ||A_0|| / 2 = " +
                      fmt(0.5 * a0) + " for " + std::to_string(high) +
                      " doublings (the iterates do not settle); a stabilising solution is unlikely");
  }
  if (!converged)
    throw Error(ErrorCode::kNoConvergence,
                "Riccati doubling did not converge in " + std::to_string(opt.max_iter) +
                    " doublings (last relative change " + fmt(change / it.H().norm()) +
                    "); a stabilising solution may not exist");
  res.X = it.H();
  res.closed_loop_radius = it.stability_bound(res.iterations);
  res.method = "doubling";
}


// Stability of the closed loop with a rounding margin: the doubling bound when it proves
// it, else the Lyapunov certificate (on the caller's factorisation of Ac when given).
StabilityCheck closed_loop_stability(const Mat& Ac, double bound,
                                     const SteinSolver* stein = nullptr,
                                     Mat* identity_solution = nullptr) {
  if (bound < 1.0) {
    StabilityCheck c;
    c.radius = c.bound = bound;
    return c;
  }
  return stein ? check_stable(Ac, *stein, identity_solution) : check_stable(Ac);
}

}  // namespace

DareResult solve_dare_sda(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt) {
  validate(opt);
  check_square(A, "A");
  check_finite(A, "A");
  check_nonempty(A);
  const long n = A.rows();
  check_shape(G, "G", n, n);
  check_shape(H, "H", n, n);
  check_symmetric(G, "G");
  check_symmetric(H, "H");
  DareResult res;
  run_doubling(A, G, H, opt, res);
  res.residual = dare_residual(A, G, H, res.X);
  if (!(res.residual <= opt.residual_tol))
    throw Error(ErrorCode::kNotVerified, "Riccati solution failed verification: relative residual " +
                                             fmt(res.residual) + " > " + fmt(opt.residual_tol));
  const Mat Ac = closed_loop_from(A, G, res.X);
  StabilityCheck st = closed_loop_stability(Ac, res.closed_loop_radius);
  res.closed_loop_radius = st.radius;
  res.stabilizing = st.stable;
  if (opt.require_stabilizing && !st.stable)
    throw Error(ErrorCode::kNotVerified, "Riccati solution is not stabilising: " + st.describe());
  return res;
}

namespace {

// One method's candidate, refined by Newton steps and verified; fills res or says why not.
bool finish(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S,
            const DareOptions& opt, DareResult& res, std::string& why) {
  DareEvaluation ev = evaluate_dare(A, B, Q, R, S, res.X);
  // One Schur factorisation of the closed loop ev.Ac serves the Newton step, the stability
  // certificate and the condition estimate; it is redone only when X (and so Ac) changes.
  std::unique_ptr<SteinSolver> stein;
  auto factor = [&](SteinBasis basis) {
    check_cancelled();  // the verification of a large solve takes as long as its doublings
    try {
      stein = std::make_unique<SteinSolver>(ev.Ac, /*allow_singular=*/true, basis);
    } catch (const Error&) {
      stein.reset();
    }
  };
  auto solvable = [&] { return stein && stein->solvable(); };
  const double rounding = double(A.rows()) * std::numeric_limits<double>::epsilon();
  const bool refine = res.method != "doubling" || ev.residual > std::max(kRefineResidual, rounding) ||
                      res.breakdown_condition > 1e6;
  for (int k = 0; refine && k < kMaxRefinements && std::isfinite(ev.residual); ++k) {
    factor(SteinBasis::kOriginal);  // polls for Ctrl-C first; the step solves in A's basis
    if (!solvable()) break;
    Mat Xn = newton_step(ev, res.X, *stein);
    DareEvaluation en = evaluate_dare(A, B, Q, R, S, Xn);
    if (!(en.residual < 0.5 * ev.residual)) break;
    res.X = std::move(Xn);
    ev = std::move(en);
    stein.reset();
    ++res.refinement_steps;
    res.closed_loop_radius = INFINITY;  // the doubling bound was for the old X
  }
  res.residual = ev.residual;
  if (!(res.residual <= opt.residual_tol)) {
    why = res.method + ": relative residual " + fmt(res.residual) + " > " + fmt(opt.residual_tol);
    return false;
  }
  // Without the doubling bound the certificate needs the factorisation (when the Schur
  // form failed, check_stable(Ac) raises that failure as before).
  if (!(res.closed_loop_radius < 1.0) && !stein) factor(SteinBasis::kOriginal);
  Mat y_identity;  // the certificate's Stein solve, reused by the condition estimate
  StabilityCheck st = closed_loop_stability(ev.Ac, res.closed_loop_radius, stein.get(), &y_identity);
  // The certificate proves the computed closed loop stable. Whether X is the stabilising
  // solution of the given data is another matter near the circle: X (and so Ac) carries the
  // equation's error cond * eps, which can exceed the distance to the circle (a unit-circle
  // pair of the pencil split by rounding). Then the condition and the data's modes decide.
  if (st.stable && (opt.estimate_condition || st.radius > 1.0 - kConditionRadius)) {
    // The doubling bound proved stability: the estimate (norms, in the Schur basis) and the
    // returned eigenvalues need T alone.
    if (!stein) factor(SteinBasis::kSchurOnly);
    res.condition = solvable() ? dare_condition(A, B, Q, R, res.X, ev, *stein,
                                                y_identity.size() ? &y_identity : nullptr)
                               : INFINITY;
    const double eps = std::numeric_limits<double>::epsilon();
    const double acn = std::max(ev.Ac.norm(), 1e-300);
    const double feedback = ev.K.size() ? B.norm() * ev.K.norm() / acn : 0.0;
    // Within kAmbiguity first-order errors of the circle, an eigenvalue of the closed loop
    // cannot be told from a unit-circle pair of the pencil split by rounding (which moves it
    // by about sqrt(eps)). The data decide: a mode of A exactly on the circle that B does not
    // reach or Q does not see leaves no stabilising solution.
    const double first_order = res.condition * eps * std::max(1.0, feedback);
    if (st.stable && st.radius + kAmbiguity * first_order >= 1.0) {
      const std::string cause = diagnose_problem(A, B, Q, R, S, Tolerances{}.on_circle);
      if (!cause.empty()) {
        why = res.method + ": the closed loop has spectral radius " + fmt(st.radius) +
              ", within the equation's error (condition " + fmt(res.condition) +
              ") of the unit circle, and " + cause;
        res.stabilizing = false;
        return false;
      }
    }
  }
  res.closed_loop_radius = st.radius;
  res.stabilizing = st.stable;
  if (opt.require_stabilizing && !st.stable) {
    why = res.method + ": the solution is not stabilising (" + st.describe() +
          (res.condition > 0 ? ", equation condition " + fmt(res.condition) : std::string()) + ")";
    return false;
  }
  res.gain = ev.K;
  if (stein) res.closed_loop_eigenvalues = stein->eigenvalues();  // stein is of this ev.Ac
  return true;
}

}  // namespace

DareResult solve_dare_sda_rescaled(const Mat& A, const Mat& G, const Mat& H, const DareOptions& opt,
                                   Vec& scales) {
  scales.resize(0);
  try {
    return solve_dare_sda(A, G, H, opt);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kBreakdown) throw;
    const Vec d = sda_balancing_scales(A, G, H);
    if (d.isOnes()) throw;
    const auto D = d.asDiagonal();
    const auto Di = d.cwiseInverse().asDiagonal();
    try {
      DareResult r = solve_dare_sda(Di * A * D, Di * G * Di, D * H * D, opt);
      scales = d;
      return r;
    } catch (const DoublingStalled& e2) {
      throw DoublingStalled(e2.code(), std::string(e.what()) + "; balanced: " + e2.what());
    } catch (const Error& e2) {
      if (e2.code() == ErrorCode::kCancelled) throw;
      throw Error(e2.code(), std::string(e.what()) + "; balanced: " + e2.what());
    }
  }
}

namespace {

// One method's candidate X for the data (A, B, Q, R, S) (S empty or n x m), not yet refined
// or verified; throws why it has none. cond_r: R's condition number.
void candidate(DareMethod method, const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
               const Mat& S, double cond_r, const DareOptions& opt, DareResult& res) {
  if (method == DareMethod::kSchur) {
    res.X = dare_pencil(A, B, Q, R, S).X;
    res.method = "schur";
    res.closed_loop_radius = INFINITY;
    return;
  }
  if (!(cond_r < kDoublingMaxCondR * 1e4))
    throw Error(ErrorCode::kBreakdown, "R is singular to working precision (condition " + fmt(cond_r) + ")");
  // Remove the cross term: A - B R^-1 S', Q - S R^-1 S'; G = B R^-1 B'.
  Lu Rlu(R);
  Mat Ad = A, Qd = Q;
  if (S.size()) {
    Ad -= B * Rlu.solve_rhs_transposed(S);
    Qd -= S * Rlu.solve_rhs_transposed(S);
    symmetrize(Qd);
  }
  Mat G = B.cols() ? Mat(B * Rlu.solve_rhs_transposed(B)) : Mat::Zero(A.rows(), A.rows());
  symmetrize(G);
  run_doubling(Ad, G, Qd, opt, res);
}

}  // namespace

DareResult solve_dare(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S,
                      const DareOptions& opt) {
  validate(opt);
  check_square(A, "A");
  check_finite(A, "A");
  check_nonempty(A);
  const long n = A.rows();
  check_shape(B, "B", n, -1);
  check_finite(B, "B");
  const long m = B.cols();
  check_shape(Q, "Q", n, n);
  check_symmetric(Q, "Q");
  check_shape(R, "R", m, m);
  if (m > 0) check_symmetric(R, "R");
  if (S.size() != 0) {
    check_shape(S, "S", n, m);
    check_finite(S, "S");
  }
  const Mat Sx = S.size() ? S : Mat();
  const double cond_r = m ? condition_number(R) : 1.0;
  std::vector<DareMethod> plan;
  if (opt.method == DareMethod::kDoubling || (opt.method == DareMethod::kAuto && cond_r < kDoublingMaxCondR))
    plan.push_back(DareMethod::kDoubling);
  if (opt.method != DareMethod::kDoubling) plan.push_back(DareMethod::kSchur);

  std::string reasons;
  auto note = [&](const std::string& why) { reasons += (reasons.empty() ? "" : "; ") + why; };
  if (plan.front() == DareMethod::kSchur && opt.method == DareMethod::kAuto)
    note("R has condition number " + fmt(cond_r) + " (singular or too badly conditioned to invert)");
  // Each method on the data as given, then, if none succeeded (or the solution's equation is
  // too ill-conditioned to trust, kBalanceCondition) and the states are badly scaled, on the
  // balanced data (riccati/dare_balance.hpp, exact: X = D^-1 X_b D^-1). A candidate is
  // refined and verified (finish) where it was found: in A's own states the closed loop of a
  // graded A has a Schur form rounding defeats (eigenvalues of 48 for a radius of 0.97) and
  // no Lyapunov certificate; stability is a similarity invariant, and the balanced loop is
  // exactly similar. The balanced X is then also checked on the equation as given.
  std::unique_ptr<DareResult> as_given;  // verified, but with condition > kBalanceCondition
  for (int pass = 0; pass < 2; ++pass) {
    Vec scales;
    Mat Ab = A, Bb = B, Qb = Q, Sb = Sx;
    if (pass == 1) {
      scales = dare_balancing_scales(A, B, Q, R, Sx);
      if (scales.maxCoeff() <= kBalanceSpread && scales.minCoeff() >= 1.0 / kBalanceSpread)
        break;  // scaled well enough
      const auto D = scales.asDiagonal();
      const auto Di = scales.cwiseInverse().asDiagonal();
      Ab = Di * A * D;
      Bb = Di * B;
      Qb = D * Q * D;
      if (Sx.size()) Sb = D * Sx;
      if (!all_finite(Ab) || !all_finite(Bb) || !all_finite(Qb) || !all_finite(Sb)) break;
    }
    const std::string where = pass == 1 ? "balanced " : "";
    for (DareMethod method : plan) {
      DareResult res;
      try {
        candidate(method, Ab, Bb, Qb, R, Sb, cond_r, opt, res);
      } catch (const Error& e) {
        if (e.code() == ErrorCode::kCancelled || is_input_error(e.code())) throw;
        note(where + (method == DareMethod::kDoubling ? "doubling" : "schur") + ": " + e.what());
        continue;
      }
      std::string why;
      if (!finish(Ab, Bb, Qb, R, Sb, opt, res, why)) {
        note(where + why);
        continue;
      }
      if (pass == 0 && res.condition > kBalanceCondition) {
        res.fallback_reason = reasons;
        as_given = std::make_unique<DareResult>(std::move(res));
        break;  // try the balanced equation too
      }
      if (pass == 1) {
        const auto Di = scales.cwiseInverse().asDiagonal();
        res.X = Di * res.X * Di;
        const DareEvaluation ev = evaluate_dare(A, B, Q, R, Sx, res.X);
        if (!(ev.residual <= opt.residual_tol)) {
          note(where + res.method + ": relative residual on the equation as given " + fmt(ev.residual) +
               " > " + fmt(opt.residual_tol));
          continue;
        }
        if (as_given && !(res.stabilizing >= as_given->stabilizing && res.condition > 0.0 &&
                          res.condition < as_given->condition))
          break;
        res.residual = ev.residual;
        res.gain = ev.K;
        note("solved with the states rescaled by 2^" + std::to_string(std::ilogb(scales.minCoeff())) +
             " .. 2^" + std::to_string(std::ilogb(scales.maxCoeff())) + " (the condition is that equation's" +
             (as_given ? "; as given it was " + fmt(as_given->condition) : std::string()) + ")");
      }
      res.fallback_reason = reasons;
      return res;
    }
  }
  if (as_given) return std::move(*as_given);
  // No method found a verified stabilising solution: name the modes responsible if we can.
  const Tolerances tol;
  const std::string cause = diagnose_problem(A, B, Q, R, Sx, tol.on_circle);
  if (!cause.empty()) throw Error(ErrorCode::kAssumption, "no stabilising solution: " + cause);
  const std::string near = diagnose_problem(A, B, Q, R, Sx, tol.circle);
  if (!near.empty()) reasons += "; near the unit circle: " + near;
  throw Error(ErrorCode::kNoSolution, "no stabilising solution found (" + reasons + ")");
}

}  // namespace mt
