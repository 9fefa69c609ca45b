// Runtime controller and closed loop in C++ alone: the step equals the written-out law,
// reset/state behave, bad sizes throw, and neither Controller::step nor ClosedLoop::run
// allocates (counted by interposing malloc, which Eigen uses, and operator new).
#include "asan.hpp"
#include "check.hpp"
#include "support.hpp"
#include <atomic>
#include <cmath>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <algorithm>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/models/linear_plant.hpp"
#include "minimax_track/sim/controller.hpp"
#include "minimax_track/sim/monte_carlo.hpp"
#include "minimax_track/sim/simulate.hpp"

// What is counted: every malloc (glibc, which lets the executable interpose it; Eigen
// allocates with malloc), operator new only (elsewhere), or nothing under AddressSanitizer,
// whose allocator must be left alone (asan.hpp).
enum class Counting { kMalloc, kOperatorNew, kNone };
static std::atomic<long> g_allocs{0};
#if MT_TEST_ASAN
static const Counting kCounting = Counting::kNone;
#else
#if defined(__GLIBC__)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  g_allocs.fetch_add(1);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t k, std::size_t n) {
  g_allocs.fetch_add(1);
  return __libc_calloc(k, n);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocs.fetch_add(1);
  return __libc_realloc(p, n);
}
static const Counting kCounting = Counting::kMalloc;
#else
static const Counting kCounting = Counting::kOperatorNew;
#endif
void* operator new(std::size_t n) {
  // With glibc, malloc below already counts it.
  if (kCounting == Counting::kOperatorNew) g_allocs.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif  // MT_TEST_ASAN

// Checks that nothing was allocated since `before` (skipped, and said, when not counting).
static void check_no_allocation(long before, const char* what) {
  if (kCounting == Counting::kNone) {
    std::printf("skip: no-allocation check of %s (AddressSanitizer owns malloc)\n", what);
    return;
  }
  const long allocs = g_allocs.load() - before;
  if (allocs != 0) std::printf("%s allocated %ld time(s)\n", what, allocs);
  CHECK(allocs == 0);
}

using mt::Mat;
using mt::Vec;

static mt::Plant make_plant() {
  std::srand(7);
  const Mat A = 0.3 * Mat::Random(4, 4);  // any A: the checks are algebraic, not about stability
  return mt_test::plant_with_random_maps(A, 2, 2, 2, 3, 3);
}

MT_TEST_MAIN {
  const mt::Plant plant = make_plant();
  const long n = plant.n(), nd = plant.nd(), m = plant.m(), r = plant.r(), p = plant.p();
  const Mat Kx = 0.1 * Mat::Random(m, n), KS2 = Mat::Random(m, r), Kr = Mat::Random(m, r);
  const Mat Kd = Mat::Random(m, nd), L = 0.2 * Mat::Random(n + nd, p);
  const mt::ControllerGains g = mt::make_controller_gains(plant, Kx, KS2, Kr, Kd, L);

  // Aa, Ba, Ca built from the plant (E8: A, not phi).
  CHECK((g.Aa.topLeftCorner(n, n) - plant.A).norm() == 0);
  CHECK((g.Aa.topRightCorner(n, nd) - plant.G).norm() == 0);
  CHECK((g.Aa.bottomRightCorner(nd, nd) - Mat::Identity(nd, nd)).norm() == 0);
  CHECK(g.Aa.bottomLeftCorner(nd, n).norm() == 0);
  CHECK((g.Ca - (Mat(p, n + nd) << plant.C, plant.H).finished()).norm() == 0);

  // One step against the law written out.
  mt::Controller c(g);
  const Vec zp0 = Vec::Random(n + nd), y = Vec::Random(p), r0 = Vec::Random(r), r1 = Vec::Random(r);
  c.set_state(zp0);
  Vec ut(m);
  c.step(y, r0, r1, ut);
  const Vec z = zp0 + L * (y - g.Ca * zp0);
  const Vec ut_ref = -Kx * z.head(n) - KS2 * (r1 - r0) + Kr * r1 + Kd * z.tail(nd);
  const Vec zp_ref = g.Aa * z + g.Ba * ut_ref;
  CHECK((ut - ut_ref).norm() < 1e-13 * (1 + ut_ref.norm()));
  CHECK((c.estimate() - z).norm() < 1e-13 * (1 + z.norm()));
  CHECK((c.state() - zp_ref).norm() < 1e-13 * (1 + zp_ref.norm()));
  c.reset();
  CHECK(c.state().norm() == 0);

  // Bad sizes throw instead of corrupting memory.
  auto throws_shape = [](auto fn) {
    try { fn(); } catch (const mt::Error& e) { return e.code() == mt::ErrorCode::kShape; }
    return false;
  };
  CHECK(throws_shape([&] { Vec bad(p + 1), u(m); c.step(bad, r0, r1, u); }));
  CHECK(throws_shape([&] { Vec u(m + 1); c.step(y, r0, r1, u); }));
  CHECK(throws_shape([&] { c.set_state(Vec::Zero(n)); }));
  CHECK(throws_shape([&] { mt::make_controller_gains(plant, Kx.transpose(), KS2, Kr, Kd, L); }));
  CHECK(throws_shape([&] { mt::make_controller_gains(plant, Kx, KS2, Kr, Kd, L.leftCols(p - 1)); }));

  // The counter works (else the allocation checks below would prove nothing).
  {
    const long before = g_allocs.load();
    Vec probe = Vec::Random(100);
    if (kCounting == Counting::kMalloc) CHECK(g_allocs.load() > before && probe.size() == 100);
    else if (kCounting == Counting::kOperatorNew)
      std::printf("note: malloc not interposed on this platform; Eigen allocations not counted\n");
  }

  // No allocation per controller step.
  {
    Vec u(m);
    const long before = g_allocs.load();
    for (int k = 0; k < 1000; ++k) c.step(y, r0, r1, u);
    check_no_allocation(before, "Controller::step");
  }

  // A closed-loop run allocates nothing after construction, whatever N.
  {
    mt::LinearPlant lp(plant);
    mt::ClosedLoop loop(lp, plant.V, g);
    const long N = 500;
    mt::RowMat R = mt::RowMat::Random(N + 1, r), D = mt::RowMat::Random(N, nd);
    mt::SimInputs in;
    in.r = mt::Series(R);
    in.d = mt::Series(D);
    in.w_noise = mt::Noise::gaussian(Mat::Identity(nd, nd));
    in.v_noise = mt::Noise::uniform(Vec::Ones(p));
    in.d_frame.enabled = false;
    mt::check_simulation(lp, plant.V, g, in);
    mt::RowMat X(N + 1, n), Z(N, n + nd), U(N, m), YR(N + 1, r);
    mt::SimRecord rec;
    rec.x = X.data();
    rec.z = Z.data();
    rec.u = U.data();
    rec.yr = YR.data();
    mt::MetricsAccumulator acc(r, N + 1, mt::Window{}, mt::Window{-10, -1});
    const long before = g_allocs.load();
    loop.run(in, 42, rec, &acc);
    check_no_allocation(before, "ClosedLoop::run");

    // The same seed reproduces the run; simulate() agrees with ClosedLoop.
    mt::SimResult res = mt::simulate(plant, g, in, 42);
    CHECK((res.x - X).norm() == 0);
    CHECK((res.u - U).norm() == 0);
    mt::SimResult other = mt::simulate(plant, g, in, 43);
    CHECK((other.x - X).norm() > 0);

    // Monte Carlo: same results on 1 and 3 threads.
    mt::MonteCarloOptions opt;
    opt.realisations = 7;
    opt.seed = 3;
    opt.trajectories = true;
    opt.threads = 1;
    mt::MonteCarloResult a = mt::monte_carlo(plant, {g, g}, in, opt);
    opt.threads = 3;
    mt::MonteCarloResult b = mt::monte_carlo(plant, {g, g}, in, opt);
    CHECK((a.x - b.x).norm() == 0);
    CHECK((a.rms - b.rms).norm() == 0);
    CHECK(a.x.rows() == 2 * 7 * (N + 1));
  }

  // Preview (Np = 3): the step equals the law written out, the ring buffer (prime, then
  // one reference per step) gives the same bits as whole windows, nothing is allocated,
  // and the closed loop equals the controller stepped by hand.
  {
    const long Np = 3, W = Np + 1;
    const Mat Kp = Mat::Random(m, Np * r), Ka = Mat::Random(m, r), Kb = Mat::Random(m, r);
    const mt::ControllerGains gp = mt::make_controller_gains(plant, Kx, KS2, Kr, Kd, L, Kp, Ka, Kb);
    CHECK(gp.preview() == Np && g.preview() == 0);
    // Lanes: 5 controllers stepped together (in_place_lanes; with preview also the
    // simulator's step_with_feedforward_lanes) give each one's own single steps, bit for bit.
    for (const mt::ControllerGains* gains : {&g, &gp}) {
      const int lanes = 5;
      std::vector<mt::Controller> one(lanes, mt::Controller(*gains)), many = one;
      std::vector<mt::Controller*> ptrs;
      for (auto& c : many) ptrs.push_back(&c);
      const long refs = gains->preview() ? r : 2 * r;
      for (long k = 0; k < 12; ++k) {
        for (int l = 0; l < lanes; ++l) {
          const Vec y = Vec::Random(p), ref = Vec::Random(refs);
          for (mt::Controller* c : {&one[l], &many[l]}) {
            std::copy(y.data(), y.data() + p, c->measurement());
            std::copy(ref.data(), ref.data() + refs, c->references());
          }
          one[l].step_in_place();
        }
        mt::Controller::step_in_place_lanes(ptrs.data(), lanes);
        for (int l = 0; l < lanes; ++l)
          for (long i = 0; i < m; ++i) CHECK(many[l].input()[i] == one[l].input()[i]);
      }
      if (gains->preview()) {
        const Vec ff = Vec::Random(m);
        std::vector<const double*> ffs(lanes, ff.data());
        for (int l = 0; l < lanes; ++l) one[l].step_with_feedforward(ff.data());
        mt::Controller::step_with_feedforward_lanes(ptrs.data(), lanes, ffs.data());
        for (int l = 0; l < lanes; ++l)
          for (long i = 0; i < m; ++i) CHECK(many[l].input()[i] == one[l].input()[i]);
      }
    }
    mt::Controller cp(gp);
    const long N = 150;  // the simulator's feedforward blocks (64 steps): two and a part
    mt::RowMat R = mt::RowMat::Random(N + 1 + Np, r);
    cp.set_state(zp0);
    Vec u(m);
    cp.step_window(y, R.row(1).data(), W, r, u);
    {
      const Vec zz = zp0 + L * (y - gp.Ca * zp0);
      auto w = [&](long i) { return Vec(R.row(1 + i).transpose()); };
      Vec ff = Kr * w(0) + Ka * (w(Np) - w(0)) + Kb * (w(Np) - w(Np - 1));
      for (long j = 1; j <= Np; ++j) ff += Kp.middleCols((j - 1) * r, r) * (w(j) - w(0));
      const Vec ref = -Kx * zz.head(n) + Kd * zz.tail(nd) + ff;
      CHECK((u - ref).norm() < 1e-13 * (1 + ref.norm()));
    }
    // Whole windows and the ring: the same bits.
    // And the simulator's way: every window's feedforward first, then the steps.
    mt::Controller ca(gp), cw(gp), cf(gp);
    ca.reset(zp0);
    cw.reset(zp0);
    cf.reset(zp0);
    ca.prime(R.row(1).data(), Np, r);
    Vec ff_all(N * m);
    cf.window_feedforward(R.row(1).data(), N, ff_all.data());
    Vec ua(m), uw(m);
    double diff = 0;
    for (long k = 0; k < N; ++k) {
      const Vec yk = Vec::Random(p);
      ca.step_ahead(yk, Vec(R.row(k + 1 + Np).transpose()), ua);
      cw.step_window(yk, R.row(k + 1).data(), W, r, uw);
      Eigen::Map<Vec>(cf.measurement(), p) = yk;
      cf.step_with_feedforward(ff_all.data() + k * m);
      diff += (ua - uw).norm() + (ca.state() - cw.state()).norm() +
              (ua - Eigen::Map<const Vec>(cf.input(), m)).norm() + (ca.state() - cf.state()).norm();
    }
    CHECK(diff == 0);
    CHECK(Eigen::Map<const mt::RowMat>(ca.window(), W, r) == R.middleRows(N, W));
    {
      const long before = g_allocs.load();
      for (int k = 0; k < 1000; ++k) ca.step_ahead(y, r1, ua);
      for (int k = 0; k < 1000; ++k) ca.step_window(y, R.data(), W, r, ua);
      check_no_allocation(before, "Controller::step_ahead / step_window");
    }
    auto throws = [](mt::ErrorCode code, auto fn) {
      try { fn(); } catch (const mt::Error& e) { return e.code() == code; }
      return false;
    };
    CHECK(throws(mt::ErrorCode::kInvalidOption, [&] { cp.step(y, r0, r1, u); }));
    CHECK(throws(mt::ErrorCode::kInvalidOption, [&] { c.step_ahead(y, r1, u); }));
    CHECK(throws(mt::ErrorCode::kShape, [&] { cp.step_window(y, R.data(), W - 1, r, u); }));
    CHECK(throws(mt::ErrorCode::kShape, [&] { cp.prime(R.data(), W, r); }));
    CHECK(throws(mt::ErrorCode::kShape, [&] {  // Kp must be m x (Np r)
      mt::make_controller_gains(plant, Kx, KS2, Kr, Kd, L, Kp.leftCols(Np * r - 1), Ka, Kb);
    }));
    CHECK(throws(mt::ErrorCode::kShape, [&] {  // a tail without a window
      mt::make_controller_gains(plant, Kx, KS2, Kr, Kd, L, Mat(), Ka, Kb);
    }));

    // The closed loop (linear plant, no noise) against the controller stepped by hand.
    mt::SimInputs in;
    in.r = mt::Series(R);
    in.preview = Np;
    mt::RowMat Dd = mt::RowMat::Random(N, nd);
    in.d = mt::Series(Dd);
    in.z0 = zp0;
    CHECK(in.N() == N);
    mt::SimResult res = mt::simulate(plant, gp, in, 0);
    CHECK(res.x.rows() == N + 1 && res.u.rows() == N);
    mt::Controller ch(gp);
    ch.reset(zp0);
    ch.prime(R.row(1).data(), Np, r);
    Vec x = Vec::Zero(n), uk(m);
    double loop_diff = 0;
    for (long k = 0; k < N; ++k) {
      const Vec dk = Dd.row(k).transpose();
      const Vec yk = plant.C * x + plant.H * dk;
      ch.step_ahead(yk, Vec(R.row(k + 1 + Np).transpose()), uk);
      loop_diff = std::max(loop_diff, (uk - res.u.row(k).transpose()).norm() / (1 + uk.norm()));
      x = plant.A * x + plant.B * uk + plant.G * dk;
    }
    // Stacked products in the loop ([C H V], [B A G]): rounding only.
    CHECK(loop_diff < 1e-12);
    // A reference too short for the window: kShape naming both.
    mt::SimInputs shorter = in;
    shorter.preview = Np - 1;
    bool named = false;
    try {
      mt::simulate(plant, gp, shorter, 0);
    } catch (const mt::Error& e) {
      const std::string msg = e.what();
      named = e.code() == mt::ErrorCode::kShape && msg.find("Np = 3") != std::string::npos &&
              msg.find("runs 2") != std::string::npos;
    }
    CHECK(named);
    // Monte Carlo: a plain and a preview design on one reference, any number of threads.
    mt::MonteCarloOptions opt;
    opt.realisations = 3;
    opt.trajectories = true;
    in.w_noise = mt::Noise::gaussian(Mat::Identity(nd, nd));
    opt.threads = 1;
    mt::MonteCarloResult a = mt::monte_carlo(plant, {g, gp}, in, opt);
    opt.threads = 2;
    mt::MonteCarloResult b = mt::monte_carlo(plant, {g, gp}, in, opt);
    CHECK((a.u - b.u).norm() == 0 && a.N == N);
    CHECK((a.u.topRows(3 * N) - a.u.bottomRows(3 * N)).norm() > 0);  // the designs differ
  }

  return mt_test::report();
}
