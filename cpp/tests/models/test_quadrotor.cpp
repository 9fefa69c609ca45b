// C++ unit test of the quadrotor model (quadrotor.hpp): parameters, hover equilibrium,
// linearisation (analytic vs finite differences), ZOH sampling, saturation, RK4 substeps,
// and that step/measure/track do not touch the heap.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "asan.hpp"
#include "check.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/models/quadrotor.hpp"

// Allocation counter: on glibc the executable's malloc interposes the library's, so every
// heap allocation (Eigen's aligned_malloc and operator new both end in malloc) is counted.
// Not under AddressSanitizer, whose allocator must be left alone (asan.hpp).
#if defined(__GLIBC__) && !MT_TEST_ASAN
extern "C" void* __libc_malloc(std::size_t size);
static std::atomic<long> g_mallocs{0};
extern "C" void* malloc(std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#define MT_COUNT_MALLOC 1
#endif

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s  %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

using mt::Mat;
using mt::Vec;

Vec hover_abs(const mt::QuadrotorParams& p) {
  Vec x = Vec::Zero(14);
  x.head(4).setConstant(p.n0());
  return x;
}

}  // namespace

MT_TEST_MAIN {
  const mt::QuadrotorParams p;

  // Parameters of quadrotor.md (table values are rounded to 4 digits).
  check(std::abs(p.n0() - 492.2) < 0.05, "n0 = " + mt::fmt(p.n0()) + " ~ 492.2 rad/s");
  check(std::abs(p.b / 5.061e-6 - 1) < 1e-3, "b = " + mt::fmt(p.b) + " ~ 5.061e-6");
  check(std::abs(p.k / 7.015e-8 - 1) < 1e-3, "k = " + mt::fmt(p.k) + " ~ 7.015e-8");
  check(std::abs(p.n_min - 157.08) < 0.01 && std::abs(p.n_max - 785.40) < 0.01,
        "rotor range 1500..7500 rpm in rad/s");

  // Hover is an equilibrium: every derivative vanishes to rounding (g ~ 10, so 1e-12).
  const Vec f0 = mt::quadrotor_derivative(p, hover_abs(p), Vec::Zero(4), Vec::Zero(3));
  check(f0.cwiseAbs().maxCoeff() < 1e-12, "hover equilibrium |f| = " + mt::fmt(f0.cwiseAbs().maxCoeff()));

  // Continuous eigenvalues: 4 motor poles at -1/tau = -20, 10 at 0. The zeros sit in
  // Jordan blocks of size up to 3 (u <- theta <- Q), whose computed eigenvalues may move by
  // ~(eps ||A||)^(1/3) ~ 1e-5; 1e-4 allows that and nothing else.
  const mt::QuadrotorJacobian J = mt::quadrotor_linearize_hover(p);
  const Eigen::VectorXcd ev = mt::eigenvalues(J.Ac, "Ac");
  int at20 = 0, at0 = 0;
  for (int i = 0; i < 14; ++i) {
    if (std::abs(ev(i) + 20.0) < 1e-4) ++at20;
    if (std::abs(ev(i)) < 1e-4) ++at0;
  }
  check(at20 == 4 && at0 == 10, "eigenvalues: " + std::to_string(at20) + " at -20, " +
                                    std::to_string(at0) + " at 0");

  // Analytic Jacobian vs central differences (truncation h^2 f''' / 6 with h = 1e-6 *
  // 492 ~ 5e-4 on the rotor speeds, rounding eps |f| / h ~ 1e-12; 1e-7 relative is ample).
  const mt::QuadrotorJacobian F =
      mt::quadrotor_jacobian_fd(p, hover_abs(p), Vec::Zero(4), Vec::Zero(3));
  auto rel = [](const Mat& a, const Mat& b) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  };
  check(rel(F.Ac, J.Ac) < 1e-7, "Ac vs FD, rel " + mt::fmt(rel(F.Ac, J.Ac)));
  check(rel(F.Bc, J.Bc) < 1e-7, "Bc vs FD, rel " + mt::fmt(rel(F.Bc, J.Bc)));
  check(rel(F.Gc, J.Gc) < 1e-7, "Gc vs FD, rel " + mt::fmt(rel(F.Gc, J.Gc)));

  // ZOH vs a 40-term Taylor series of the augmented exponential (||M Ts|| < 1: the series
  // converges to rounding; both must agree to ~1e-14 relative).
  const double Ts = 0.0125;
  Mat BG(14, 7);
  BG << J.Bc, J.Gc;
  const Mat D = mt::zoh_discretize(J.Ac, BG, Ts);
  Mat Maug = Mat::Zero(21, 21);
  Maug.topRows(14) << J.Ac * Ts, BG * Ts;
  Mat term = Mat::Identity(21, 21), series = Mat::Identity(21, 21);
  for (int j = 1; j <= 40; ++j) {
    term = term * Maug / double(j);
    series += term;
  }
  check(rel(D, series.topRows(14)) < 1e-12, "ZOH vs Taylor, rel " + mt::fmt(rel(D, series.topRows(14))));

  // The sampled linear plant assembles and validates.
  const mt::Plant lin = mt::quadrotor_linear_plant(p, Ts);
  check(lin.n() == 14 && lin.m() == 4 && lin.nd() == 3 && lin.p() == 14 && lin.r() == 4,
        "linear plant sizes");

  // Saturation: a huge pitch command drives motor 1 to n_max, motor 3 to n_min.
  {
    Vec delta = Vec::Zero(4);
    delta(0) = 1e4;
    const Vec x = hover_abs(p);
    const Vec f = mt::quadrotor_derivative(p, x, delta, Vec::Zero(3));
    check(std::abs(f(0) - (p.n_max - p.n0()) / p.tau) < 1e-9 &&
              std::abs(f(2) - (p.n_min - p.n0()) / p.tau) < 1e-9,
          "saturated command: n1' = " + mt::fmt(f(0)) + ", n3' = " + mt::fmt(f(2)));
  }

  // Nonlinear plant: RK4 with 4 substeps agrees with 64 substeps on a manoeuvre (error
  // ~ (20 h)^4 relative per sample, so ~1e-6 of the state change at most).
  mt::QuadrotorPlant plant(p, Ts, 4), fine(p, Ts, 64);
  Vec x = Vec::Zero(14), xa(14), xb(14);
  x << 20, -10, 5, 0, 0.3, -0.2, 0.1, 0.2, -0.1, 0.3, 0.1, -0.05, 0.7, -2.0;
  Vec ut(4), dw(3);
  ut << 30, -20, 10, 15;
  dw << 0.15, 0.05, -0.05;
  plant.step(x, ut, dw, xa);
  fine.step(x, ut, dw, xb);
  const double step_err = (xa - xb).cwiseAbs().maxCoeff() / (xb - x).cwiseAbs().maxCoeff();
  check(step_err < 1e-6, "RK4 4 vs 64 substeps, rel " + mt::fmt(step_err));

  // clone() is an independent copy giving the same result.
  std::unique_ptr<mt::PlantModel> copy = plant.clone();
  Vec xc(14);
  copy->step(x, ut, dw, xc);
  check(copy.get() != &plant && (xc - xa).cwiseAbs().maxCoeff() == 0.0, "clone steps identically");

  // Wrong sizes throw kShape.
  bool threw = false;
  try {
    plant.step(Vec::Zero(13), ut, dw, xa);
  } catch (const mt::Error& e) {
    threw = e.code() == mt::ErrorCode::kShape;
  }
  check(threw, "step with 13 states throws kShape");

  // Invalid parameters throw kInvalidOption.
  threw = false;
  try {
    mt::QuadrotorParams bad;
    bad.n_max = 400;  // below hover speed
    mt::QuadrotorPlant q(bad);
  } catch (const mt::Error& e) {
    threw = e.code() == mt::ErrorCode::kInvalidOption;
  }
  check(threw, "n_max below n0 throws kInvalidOption");

#ifdef MT_COUNT_MALLOC
  {
    Vec y(14), yr(4);
    const long before0 = g_mallocs.load();
    Vec probe(14);  // the counter must see an allocation (instrument self-check)
    probe.setZero();
    const bool counting = g_mallocs.load() > before0;
    const long before = g_mallocs.load();
    for (int k = 0; k < 100; ++k) {
      plant.step(x, ut, dw, xa);
      plant.measure(xa, dw, y);
      plant.track(xa, yr);
    }
    const long allocs = g_mallocs.load() - before;
    check(counting && allocs == 0,
          "no heap allocation in step/measure/track (" + std::to_string(allocs) +
              " mallocs, counter works: " + (counting ? "yes" : "no") + ")");
  }
#elif MT_TEST_ASAN
  std::printf("skip  allocation count (AddressSanitizer owns malloc)\n");
#else
  std::printf("skip  allocation count (not glibc)\n");
#endif

  std::printf("%d failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
