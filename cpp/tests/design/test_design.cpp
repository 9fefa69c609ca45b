// C++-only use of the core: the DARE and the six-step design on a small plant, without
// Python. Returns nonzero on failure (run by ctest).
#include "check.hpp"
#include "plants.hpp"
#include <cmath>
#include <cstdio>
#include <string>

#include "minimax_track/design/design.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/dare.hpp"

using mt::Mat;


MT_TEST_MAIN {
  // Scalar DARE x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q has a closed form.
  {
    Mat A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
    A << 2.0;
    B << 1.0;
    Q << 1.0;
    R << 1.0;
    mt::DareResult res = mt::solve_dare(A, B, Q, R);
    // x^2 - (a^2 + q - 1) x - q = 0 for b = r = 1
    double a2 = 4.0, x = 0.5 * ((a2 - 1 + 1) + std::sqrt((a2 - 1 + 1) * (a2 - 1 + 1) + 4));
    CHECK(std::abs(res.X(0, 0) - x) < 1e-12 * x);
    CHECK(res.closed_loop_radius < 1.0);
  }
  // A non-stabilisable DARE is reported (naming the mode), not returned.
  {
    Mat A(2, 2), B(2, 1);
    A << 2.0, 0.0, 0.0, 0.5;
    B << 0.0, 1.0;
    bool threw = false;
    try {
      mt::solve_dare(A, B, Mat::Identity(2, 2), Mat::Identity(1, 1));
    } catch (const mt::Error& e) {
      threw = e.code() == mt::ErrorCode::kAssumption &&
              std::string(e.what()).find("not stabilisable") != std::string::npos;
    }
    CHECK(threw);
  }
  // A double integrator with a constant input disturbance: the design verifies itself.
  {
    const mt::Plant p = mt_test::double_integrator();
    const mt::Weights w = mt_test::double_integrator_weights();
    mt::Design D = mt::design(p, w);
    CHECK(D.gamma > 0.0);
    CHECK(D.check(mt::CheckName::kSteadyStateReferenceGain).value < 1e-9);
    CHECK(D.check(mt::CheckName::kPhi2Radius).value < 1.0);
    CHECK(D.check(mt::CheckName::kEstimatorRadius).value < 1.0);
    // The minimax certificate: the state-feedback game loop's l2 gain is at most gamma.
    CHECK(D.check(mt::CheckName::kL2Gain).value <= D.gamma * (1.0 + 1e-6));
    CHECK(D.check(mt::CheckName::kL2Gain).value > 0.0);
    // G = B: the disturbance is cancelled exactly by -B+ G dhat, so Kd = -1 up to Kx2 terms
    // that vanish because M3 G = 0.
    CHECK(std::abs(D.Kd(0, 0) + 1.0) < 1e-9);
    // Its search ends where the MDARE loses its stabilising solution: the game loop has
    // an eigenvalue near 1 there and KS2 explodes (reported), and a 5 % margin cures it.
    CHECK(D.smallest_gamma == D.gamma);
    CHECK(D.check(mt::CheckName::kFeedforwardAmplification).value > 1e4);
    mt::DesignOptions opt;
    opt.gamma_margin = 1.05;
    mt::Design E = mt::design(p, w, opt);
    CHECK(std::abs(E.smallest_gamma - D.smallest_gamma) <= 1e-12 * D.smallest_gamma);
    CHECK(E.gamma == 1.05 * E.smallest_gamma);
    CHECK(E.check(mt::CheckName::kFeedforwardAmplification).value < 20);
    CHECK(E.KS2.norm() < 1e-3 * D.KS2.norm());
    for (double bad : {0.5, -1.0, double(NAN), double(INFINITY)}) {
      opt.gamma_margin = bad;
      bool threw = false;
      try {
        mt::design(p, w, opt);
      } catch (const mt::Error& e) {
        threw = e.code() == mt::ErrorCode::kInvalidOption;
      }
      CHECK(threw);
    }
  }
  return mt_test::report();
}
