#include "minimax_track/design/steady_state.hpp"

#include "minimax_track/design/assumptions.hpp"
#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

void step4_steady_state(const Plant& pl, const Tolerances& tol, Design& D) {
  Mat ImP = Mat::Identity(pl.n(), pl.n()) - D.phi;
  double c_imp = balanced_condition_estimate(ImP);
  D.add(CheckName::kCondIMinusPhi, c_imp, tol.cond, c_imp < tol.cond,
        "1-norm condition estimate of I - phi, balanced (in any units of the states)");
  if (!(c_imp < tol.cond))
    throw Error(ErrorCode::kAssumption, "I - phi is singular: condition number " + fmt(c_imp));
  D.F = pl.Cr * Lu(ImP).solve(pl.B);
  check_rank(D.F, pl.r(), "rank F = r (F = Cr (I - phi)^-1 B)", tol, D, CheckName::kRankF);
  D.Fplus = pinv(D.F, tol.rank);
}

}  // namespace mt
