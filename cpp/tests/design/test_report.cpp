// The report's vocabulary: every check name has its own string (what Python indexes), and
// which failures raise, warn or are only reported is decided in one place.
#include <set>
#include <string>

#include "check.hpp"
#include "minimax_track/design/minimax_tracker.hpp"
#include "minimax_track/design/report.hpp"

using mt::CheckName;
using mt::Severity;

MT_TEST_MAIN {
  std::set<std::string> names;
  int count = 0;
  for (int i = 0; i <= int(CheckName::kSteadyStateDisturbanceGain); ++i, ++count) {
    const std::string s = mt::to_string(CheckName(i));
    CHECK(s != "unknown" && !s.empty());
    names.insert(s);
  }
  CHECK(int(names.size()) == count);  // no two checks share a name
  // The strings Python code and tests index by.
  CHECK(std::string(mt::to_string(CheckName::kEstimatorRadius)) == "estimator_radius");
  CHECK(std::string(mt::to_string(CheckName::kFeedforwardAmplification)) ==
        "feedforward_amplification");
  CHECK(std::string(mt::to_string(CheckName::kPMinEig)) == "P_min_eig");
  // Warnings: the user's estimator model (E8) and gamma; notes: marginal = "allow".
  CHECK(mt::severity(CheckName::kEstimatorRadius) == Severity::kWarning);
  CHECK(mt::severity(CheckName::kFeedforwardAmplification) == Severity::kWarning);
  CHECK(mt::severity(CheckName::kFilterMarginalModes) == Severity::kNote);
  CHECK(mt::severity(CheckName::kEstimatorRadiusDesigned) == Severity::kNote);
  CHECK(mt::severity(CheckName::kMdareResidual) == Severity::kError);
  CHECK(std::string(mt::to_string(Severity::kWarning)) == "warning");
  // add_check stamps the severity of the name.
  std::vector<mt::Check> report;
  mt::add_check(report, CheckName::kEstimatorRadius, 1.2, 1.0, false, "d");
  CHECK(report.size() == 1 && report[0].severity == Severity::kWarning && report[0].advice.empty());
  // The gamma search's failures keep the strings of the gamma log.
  CHECK(std::string(mt::to_string(mt::GammaFailure::kNone)).empty());
  CHECK(std::string(mt::to_string(mt::GammaFailure::kPsd)) == "P_psd");
  CHECK(std::string(mt::to_string(mt::GammaFailure::kPhi2Stable)) == "phi2_stable");
  return mt_test::report();
}
