// The closed-loop simulator against a hand-written recursion of the same loop (see
// simulate.hpp for the time convention), on a scalar plant with a disturbance.
#include <cmath>

#include "check.hpp"
#include "minimax_track/sim/simulate.hpp"

using mt::Mat;

MT_TEST_MAIN {
  const double a = 0.95, b = 0.5, g = 0.3;
  mt::Plant plant;
  plant.A = Mat::Constant(1, 1, a);
  plant.B = Mat::Constant(1, 1, b);
  plant.G = Mat::Constant(1, 1, g);
  plant.Cr = Mat::Constant(1, 1, 1.0);
  plant.C = Mat::Constant(1, 1, 1.0);
  plant.H = Mat::Constant(1, 1, 0.0);
  plant.V = Mat::Constant(1, 1, 1.0);
  // Any gains will do: the recursion below is the same loop, written out.
  const double kx = 0.8, ks2 = 0.1, kr = 1.2, kd = -0.6, l0 = 0.4, l1 = 0.2;
  Mat L(2, 1);
  L << l0, l1;
  const mt::ControllerGains gains =
      mt::make_controller_gains(plant, Mat::Constant(1, 1, kx), Mat::Constant(1, 1, ks2),
                                Mat::Constant(1, 1, kr), Mat::Constant(1, 1, kd), L);

  const long N = 40;
  mt::RowMat r(N + 1, 1), d(N, 1), v(N, 1);
  for (long k = 0; k <= N; ++k) r(k, 0) = std::sin(0.2 * k);
  for (long k = 0; k < N; ++k) d(k, 0) = k < 10 ? 0.0 : 1.0, v(k, 0) = 0.01 * std::cos(1.3 * k);
  mt::SimInputs in;
  in.r = mt::Series(r);
  in.d = mt::Series(d);
  in.v = mt::Series(v);
  in.x0 = mt::Vec::Constant(1, 0.5);
  const mt::SimResult res = mt::simulate(plant, gains, in);

  // The loop by hand: y = x + v, z = zp + L (y - xp) with Ca = [1 0], the law (17), the
  // time update on [[a, g], [0, 1]], and the plant x+ = a x + b u + g d.
  double x = 0.5, zp0 = 0.0, zp1 = 0.0, worst = 0.0;
  for (long k = 0; k < N; ++k) {
    const double y = x + v(k, 0);
    const double innov = y - zp0;
    const double z0 = zp0 + l0 * innov, z1 = zp1 + l1 * innov;
    const double u = -kx * z0 - ks2 * (r(k + 1, 0) - r(k, 0)) + kr * r(k + 1, 0) + kd * z1;
    worst = std::max({worst, std::abs(res.x(k, 0) - x), std::abs(res.u(k, 0) - u),
                      std::abs(res.z(k, 0) - z0), std::abs(res.z(k, 1) - z1),
                      std::abs(res.e(k, 0) - (x - r(k, 0))), std::abs(res.y(k, 0) - y),
                      std::abs(res.d(k, 0) - d(k, 0))});
    zp0 = a * z0 + g * z1 + b * u;
    zp1 = z1;
    x = a * x + b * u + g * d(k, 0);
  }
  worst = std::max(worst, std::abs(res.x(N, 0) - x));
  // The simulator groups the products differently (stacked [B A G] on [u; x; d]), so the
  // two agree to rounding: values are O(1) over 40 steps of a stable loop.
  CHECK(worst <= 1e-12);
  CHECK(res.x.rows() == N + 1 && res.u.rows() == N && res.z.cols() == 2);
  // And the recursion is not trivially zero (the test would then prove nothing).
  CHECK(std::abs(x) > 0.1);
  return mt_test::report();
}
