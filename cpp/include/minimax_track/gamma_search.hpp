// Bisection on gamma (Section V): the smallest gamma at which all four feasibility
// conditions of evaluate_gamma hold, to a relative tolerance.
#pragma once

#include "minimax_track/design.hpp"

namespace mt {

struct GammaSearchResult {
  double gamma = 0.0;  ///< smallest feasible gamma found
  Mat P, Kx2, M;       ///< the solution at that gamma
  std::vector<GammaTrial> log;
};

/// Preconditions: phi stable, weights valid (checked by design()). Throws kInfeasible when
/// no gamma up to opt.gamma_max is feasible (the message gives the last failed condition).
GammaSearchResult search_gamma(const Mat& phi, const Mat& B, const Mat& Bd, const Mat& Q,
                               const Mat& Ru, const Mat& Rd, const DesignOptions& opt);

}  // namespace mt
