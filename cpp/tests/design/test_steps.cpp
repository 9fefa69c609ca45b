// The steps of the design one by one on the double integrator: each unit's output has the
// property the paper's step gives it.
#include <cmath>
#include <string>

#include "check.hpp"
#include "minimax_track/design/cancellation.hpp"
#include "minimax_track/design/design.hpp"
#include "minimax_track/design/feedback.hpp"
#include "minimax_track/design/final_law.hpp"
#include "minimax_track/design/steady_state.hpp"
#include "plants.hpp"

using mt::Mat;

MT_TEST_MAIN {
  const mt::Plant p = mt_test::double_integrator();
  const mt::Weights w = mt_test::double_integrator_weights();
  const mt::Tolerances tol;
  const long n = p.n();
  mt::Design D;

  // Step 1: phi = A - B K1 stable; a given K1 that does not stabilise is refused by name,
  // and (as always) without the step's prefix, which only the gain's own errors carry.
  mt::DesignOptions opt;
  mt::step1_feedback(p, opt, D);
  CHECK((D.phi - (p.A - p.B * D.K1)).norm() == 0.0);
  CHECK(mt::spectral_radius(D.phi) < 1.0);
  {
    mt::Design bad;
    mt::DesignOptions given;
    given.feedback = mt::FeedbackMethod::kGiven;
    given.K1 = Mat::Zero(1, 2);  // A itself has the double eigenvalue 1
    std::string what;
    try {
      mt::step1_feedback(p, given, bad);
    } catch (const mt::Error& e) {
      what = e.what();
    }
    CHECK(what.rfind("K1 does not stabilise", 0) == 0);
  }

  // Step 3: B+ B = I (B has full column rank) and M3 B = 0.
  mt::step3_cancellation(p, tol, D);
  // Products of O(1) matrices: 1e-14 is a few dozen ulps.
  CHECK((D.Bplus * p.B - Mat::Identity(1, 1)).norm() <= 1e-14);
  CHECK((D.M3 * p.B).norm() <= 1e-14);

  // Step 4: F = Cr (I - phi)^-1 B and F F+ = I (rank F = r).
  mt::step4_steady_state(p, tol, D);
  const Mat F = p.Cr * (Mat::Identity(n, n) - D.phi).inverse() * p.B;
  CHECK((D.F - F).norm() <= 1e-12 * F.norm());
  CHECK((D.F * D.Fplus - Mat::Identity(1, 1)).norm() <= 1e-12);
  CHECK(D.check(mt::CheckName::kRankF).ok);

  // Step 6 on the full design: Kx = K1 + Kx2 and Kr = (Kx2 (I - phi)^-1 B + I) F+.
  const mt::Design E = mt::design(p, w);
  mt::Design G = E;
  mt::step6_final_law(p, G);
  CHECK((G.Kx - (E.K1 + E.Kx2)).norm() == 0.0);
  const Mat Kr = (E.Kx2 * (Mat::Identity(n, n) - E.phi).inverse() * p.B + Mat::Identity(1, 1)) * E.Fplus;
  CHECK((G.Kr - Kr).norm() <= 1e-12 * Kr.norm());
  CHECK((G.Kd - E.Kd).norm() == 0.0);  // the same unit the design ran
  return mt_test::report();
}
