// What the design takes: the weights of the paper and the options of each step.
#pragma once

#include "minimax_track/linalg/validate.hpp"
#include "minimax_track/riccati/dare.hpp"

namespace mt {

/// Design weights of the paper.
struct Weights {
  Mat Ru;  ///< m x m, > 0: input weight of the minimax tracker
  Mat Rd;  ///< 2nd x 2nd, > 0: weight of the centred disturbance [dd; ddhat] (paper: 6 x 6)
  Mat Q2;  ///< r x r, >= 0: tracking error weight, Q = Cr' Q2 Cr
  Mat Qw;  ///< nd x nd, >= 0: covariance of w (drives the disturbance random walk)
  Mat Qv;  ///< nv x nv, >= 0: covariance of v; V Qv V' must be > 0
  Mat Qx;  ///< n x n, >= 0, optional (empty = 0): extra state process noise for the filter
           ///< (not in the paper; makes otherwise unexcited modes observable by the filter)
};

enum class FeedbackMethod { kLqr, kPoles, kGiven };
enum class EstimatorModel {
  kPlant,       ///< filter gain designed on [[A, G], [0, I]] (default, ERRATA E8)
  kStabilized,  ///< the paper's literal [[phi, G], [0, I]]
};
enum class MarginalPolicy { kRaise, kAllow };

/// "plant" / "stabilized": the Python spelling, for messages.
const char* to_string(EstimatorModel model);

struct DesignOptions {
  FeedbackMethod feedback = FeedbackMethod::kLqr;
  Mat Q1, R1;                 ///< LQR weights of step 1 (empty: identity)
  Eigen::VectorXcd poles;     ///< step 1 by pole placement
  Mat K1;                     ///< step 1 given
  EstimatorModel estimator = EstimatorModel::kPlant;
  MarginalPolicy marginal = MarginalPolicy::kRaise;
  double gamma = 0.0;         ///< > 0: use this gamma; 0: search
  double gamma_tol = 1e-6;    ///< relative bisection tolerance
  double gamma_max = 1e8;     ///< search range
  double gamma_min = 1e-8;
  /// >= 1: the search's smallest feasible gamma times this is used (1: the paper's choice).
  /// Just above the smallest gamma the game loop can have an eigenvalue near 1 and the
  /// ramp feedforward KS2 ~ T (I - T)^-2 blows up (report check
  /// "feedforward_amplification": KS2 against its gamma = inf value).
  double gamma_margin = 1.0;
  /// The gamma search's early stop of a trial's doubling (DareOptions::stall_doublings):
  /// 0 automatic (from 12 doublings, or 4 more than the slowest converged solve of the
  /// search), -1 never, N > 0 from N doublings. A stopped trial that would bound the result
  /// is re-checked without it, so the result does not depend on this, only the work.
  int gamma_stall_doublings = 0;
  double filter_gain_tol = 1e-10;  ///< limiting filter gain (marginal = allow)
  Tolerances tol;                  ///< every limit of the checks (tol.circle: the unit circle)
  DareOptions dare;
};

/// Throws kInvalidOption unless every option is finite and in range (gamma_min < gamma_max,
/// tolerances in (0, 1), gamma_margin >= 1, ...).
void validate(const DesignOptions& opt);

}  // namespace mt
