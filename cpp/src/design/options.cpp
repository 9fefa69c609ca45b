#include "minimax_track/design/options.hpp"

#include <cmath>
#include <string>

#include "minimax_track/linalg/error.hpp"

namespace mt {

const char* to_string(EstimatorModel model) {
  return model == EstimatorModel::kPlant ? "plant" : "stabilized";
}

void validate(const DesignOptions& opt) {
  auto bad = [](const std::string& what, double v) {
    throw Error(ErrorCode::kInvalidOption, what + ", got " + fmt(v));
  };
  if (!(opt.gamma_tol > 0.0 && opt.gamma_tol < 1.0)) bad("gamma_tol must be in (0, 1)", opt.gamma_tol);
  if (!(opt.gamma >= 0.0) || !std::isfinite(opt.gamma)) bad("gamma must be positive and finite", opt.gamma);
  if (!(opt.gamma_min > 0.0) || !std::isfinite(opt.gamma_min))
    bad("gamma_min must be positive and finite", opt.gamma_min);
  if (!(opt.gamma_max > opt.gamma_min) || !std::isfinite(opt.gamma_max))
    bad("gamma_max must be finite and above gamma_min = " + fmt(opt.gamma_min), opt.gamma_max);
  if (!(opt.gamma_margin >= 1.0) || !std::isfinite(opt.gamma_margin))
    bad("gamma_margin must be finite and >= 1", opt.gamma_margin);
  if (opt.gamma > 0.0 && opt.gamma_margin != 1.0)
    bad("gamma_margin applies to the gamma search; with a given gamma = " + fmt(opt.gamma) +
            " it must be 1", opt.gamma_margin);
  if (!(opt.filter_gain_tol > 0.0 && opt.filter_gain_tol < 1.0))
    bad("filter_gain_tol must be in (0, 1)", opt.filter_gain_tol);
  if (!(opt.tol.circle > 0.0 && opt.tol.circle < 0.5)) bad("tol.circle must be in (0, 0.5)", opt.tol.circle);
  if (!(opt.gamma_stall_doublings >= -1 && opt.gamma_stall_doublings <= kMaxDoublings))
    bad("gamma_stall_doublings must be -1 (never), 0 (automatic) or a count up to " +
            std::to_string(kMaxDoublings), opt.gamma_stall_doublings);
  validate(opt.dare);
}

}  // namespace mt
