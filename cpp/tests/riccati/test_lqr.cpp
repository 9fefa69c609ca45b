// The gain of a Riccati solution (lqr.hpp): riccati_gain checks what it returns, dare_and_gain
// agrees with dlqr where both apply and solves the indefinite costs that dlqr refuses.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/lqr.hpp"

using mt::Mat;
using mt_test::error_of;
using mt_test::scalar;

MT_TEST_MAIN {
  // Double integrator: dare_and_gain is dlqr, and its gain satisfies K = (R + B'XB)^-1 B'XA.
  {
    const double dt = 0.1;
    Mat A(2, 2), B(2, 1);
    A << 1, dt, 0, 1;
    B << dt * dt / 2, dt;
    const Mat Q = Mat::Identity(2, 2), R = scalar(1.0);
    const mt::LqrResult g = mt::dare_and_gain(A, B, Q, R, Mat());
    const mt::LqrResult l = mt::dlqr(A, B, Q, R);
    CHECK((g.K - l.K).norm() == 0.0 && (g.S - l.S).norm() == 0.0);
    const Mat W = R + B.transpose() * g.S * B;
    // 1e-13: one 1 x 1 solve and two products of O(1) numbers
    CHECK((W * g.K - B.transpose() * g.S * A).norm() < 1e-13);
    CHECK(g.E.size() == 2 && g.E.cwiseAbs().maxCoeff() < 1.0);
    CHECK(g.dare.residual <= mt::DareOptions().residual_tol);
    // The gain and eigenvalues come from the solver's own verified closed loop (the condition
    // estimate factored it): those of riccati_gain on the same X, to rounding (1e-13 again),
    // eigenvalues matched as complex pairs by sorting on (real, imag).
    CHECK(g.dare.closed_loop_eigenvalues.size() == 2);
    const mt::LqrResult r = mt::riccati_gain(A, B, R, Mat(), g.S);
    CHECK((g.K - r.K).norm() < 1e-13);
    auto sorted = [](Eigen::VectorXcd e) {
      std::sort(e.data(), e.data() + e.size(), [](auto a, auto b) {
        return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
      });
      return e;
    };
    CHECK((sorted(g.E) - sorted(r.E)).norm() < 1e-13);
  }
  // An indefinite cost (Q - N R^-1 N' = -0.15) with a stabilising solution: dlqr refuses it,
  // dare_and_gain solves it (X = -0.15, A - B K = 0).
  {
    const Mat A = scalar(0.5), B = scalar(1.0), Q = scalar(0.1), R = scalar(1.0), N = scalar(0.5);
    mt::ErrorCode code{};
    CHECK(error_of([&] { mt::dlqr(A, B, Q, R, N); }, &code) != "" &&
          code == mt::ErrorCode::kNotDefinite);
    const mt::LqrResult g = mt::dare_and_gain(A, B, Q, R, N);
    CHECK(std::abs(g.E(0)) < 1e-12 && std::abs(g.S(0, 0) + 0.15) < 1e-12);
  }
  // A solution that does not stabilise: X = 0 leaves the unstable A = 2 alone.
  {
    mt::ErrorCode code{};
    const std::string msg = error_of(
        [] { mt::riccati_gain(scalar(2.0), scalar(1.0), scalar(1.0), Mat(), scalar(0.0)); }, &code);
    CHECK(code == mt::ErrorCode::kNotVerified);
    CHECK(msg.find("does not stabilise") != std::string::npos && msg.find("= 2") != std::string::npos);
  }
  // Products that overflow give a clear error, not an infinite gain.
  {
    mt::ErrorCode code{};
    const double big = std::numeric_limits<double>::max();
    const std::string msg = error_of(
        [&] { mt::riccati_gain(scalar(big), scalar(big), scalar(1.0), Mat(), scalar(big)); }, &code);
    CHECK(code == mt::ErrorCode::kNotVerified && msg.find("not finite") != std::string::npos);
  }
  return mt_test::report();
}
