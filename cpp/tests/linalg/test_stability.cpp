// The Lyapunov stability certificate, alone (W by Smith's doubling, else the Stein solver)
// and on a caller's factorisation (the DARE solver shares one Schur form between its Newton
// step and this check).
#include <cmath>
#include <string>

#include "check.hpp"
#include "minimax_track/linalg/stability.hpp"
#include "minimax_track/riccati/stein.hpp"

using mt::Mat;

MT_TEST_MAIN {
  Mat S(3, 3);
  S << 0.5, 1.0, 0.0, 0.0, 0.9, 0.3, -0.1, 0.0, 0.2;
  const mt::StabilityCheck alone = mt::check_stable(S);
  const mt::StabilityCheck shared = mt::check_stable(S, mt::SteinSolver(S, true));
  CHECK(alone.stable && shared.stable);
  // Alone, W comes from Smith's doubling, shared from the Stein solver: both solve
  // S'WS - W = -I to rounding, so the bounds differ by about eps ||W|| (1e-12 is far above).
  // Alone, no eigenvalue is computed: the radius is the powers' bound ||S^(2^j)||^(2^-j),
  // at least rho (shared: the computed eigenvalues; 1e-12 covers the powers' rounding) and
  // within a few % of it here (S^(2^j) ~ C rho^(2^j) with 2^j ~ 2^9, C^(2^-9) ~ 1.01).
  CHECK(std::abs(alone.bound - shared.bound) <= 1e-12);
  CHECK(alone.radius >= shared.radius * (1.0 - 1e-12) && alone.radius <= 1.03 * shared.radius);
  CHECK(alone.radius < 1.0 && alone.bound >= alone.radius && alone.bound < 1.0);
  CHECK(std::isnan(alone.worst.real()) && !std::isnan(shared.worst.real()));
  // Unstable: Smith's powers grow, and the eigenvalues decide (and name the worst one).
  {
    Mat X = S;
    X(2, 2) = 1.2;
    const mt::StabilityCheck x = mt::check_stable(X);
    CHECK(!x.stable && x.radius >= 1.0 && std::abs(std::abs(x.worst) - x.radius) <= 1e-15);
    CHECK(x.describe().find(">= 1 (eigenvalue") != std::string::npos);
  }

  // A radius of 1 - 1e-7 needs more terms than Smith's 2^20: certified by the Stein solver,
  // as on the shared factorisation (bit for bit, the same call, and the same QR iteration
  // with or without the Schur vectors: the same radius).
  {
    const double r = 1.0 - 1e-7;
    Mat R(2, 2);
    R << r * std::cos(0.3), r * std::sin(0.3), -r * std::sin(0.3), r * std::cos(0.3);
    const mt::StabilityCheck a = mt::check_stable(R), b = mt::check_stable(R, mt::SteinSolver(R, true));
    CHECK(a.stable && b.stable && a.radius == b.radius && a.bound == b.bound && a.bound < 1.0);
  }

  // A unit-circle eigenvalue: no certificate, and the reason names the radius.
  Mat U = Mat::Identity(2, 2);
  U(0, 1) = 0.5;
  const mt::StabilityCheck unit = mt::check_stable(U, mt::SteinSolver(U, true));
  CHECK(!unit.stable);
  CHECK(std::abs(unit.radius - 1.0) <= 1e-15);
  CHECK(unit.describe().find("spectral radius 1") == 0);

  // A nilpotent matrix is as stable as can be (eigenvalue conditioning would say otherwise).
  Mat N = Mat::Zero(3, 3);
  N(0, 1) = N(1, 2) = 10.0;
  CHECK(mt::check_stable(N).stable);
  return mt_test::report();
}
