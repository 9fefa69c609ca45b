#include "minimax_track/design/assumptions.hpp"

#include <algorithm>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/modes.hpp"

namespace mt {

void validate_weights(const Plant& pl, const Weights& w, const Tolerances& tol) {
  check_shape(w.Ru, "Ru", pl.m(), pl.m());
  check_pd(w.Ru, "Ru", tol);
  check_shape(w.Rd, "Rd", 2 * pl.nd(), 2 * pl.nd());
  check_pd(w.Rd, "Rd", tol);
  check_shape(w.Q2, "Q2", pl.r(), pl.r());
  check_psd(w.Q2, "Q2", tol);
  check_shape(w.Qw, "Qw", pl.nd(), pl.nd());
  check_psd(w.Qw, "Qw", tol);
  check_shape(w.Qv, "Qv", pl.nv(), pl.nv());
  check_psd(w.Qv, "Qv", tol);
  if (w.Qx.size() != 0) {
    check_shape(w.Qx, "Qx", pl.n(), pl.n());
    check_psd(w.Qx, "Qx", tol);
  }
  Mat Rv = pl.V * w.Qv * pl.V.transpose();
  double e = min_eig_relative(Rv);
  if (!(e > tol.definite))
    throw Error(ErrorCode::kNotDefinite,
                "V Qv V' (measurement noise covariance) must be positive definite so that every "
                "output is noisy: lambda_min/|lambda|_max = " + fmt(e));
}

void check_rank(const Mat& X, long want, const std::string& what, const Tolerances& tol,
                Design& D, CheckName name) {
  Vec s = singular_values(X);
  double ratio = s.size() ? s(s.size() - 1) / std::max(s(0), 1e-300) : 0.0;
  long rank = numerical_rank(X, tol.rank);
  D.add(name, double(rank), double(want), rank == want,
        what + " (smallest/largest singular value " + fmt(ratio) + ")");
  if (rank != want)
    throw Error(ErrorCode::kAssumption, what + " is violated: rank " + std::to_string(rank) +
                                            " < " + std::to_string(want) +
                                            " (smallest/largest singular value " + fmt(ratio) +
                                            ", tolerance " + fmt(tol.rank) + ")");
}

void check_assumptions(const Plant& pl, const Tolerances& tol, Design& D) {
  check_rank(pl.G, pl.nd(), "G of full column rank", tol, D, CheckName::kRankG);
  check_rank(pl.Cr, pl.r(), "rank Cr = r", tol, D, CheckName::kRankCr);
  auto unstab = ModeTests(pl.A).unreachable(pl.B, 1.0 - tol.circle, tol.mode_rank);  // any units
  D.add(CheckName::kUncontrollableUnstableModes, double(unstab.size()), 0.0, unstab.empty(),
        "modes of A with |lambda| >= 1 that B does not reach");
  if (!unstab.empty())
    throw Error(ErrorCode::kAssumption, "(A, B) is not stabilisable: " + std::to_string(unstab.size()) +
                                            " unreachable mode(s) with |lambda| >= 1 (" +
                                            describe_modes(unstab, D.augmented_names) + ")");
}

}  // namespace mt
