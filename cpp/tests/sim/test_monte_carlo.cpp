// Monte Carlo in lockstep lanes: any number of lanes (and threads) gives every realisation
// bit for bit, and realisation i is simulate() with realisation_seed(seed, i). The plant has
// 37 states, so the packed products have two panels and a partial last block; 11
// realisations make groups of 4, 2 and 1 lanes. First: a diagonal noise covariance's
// samples skip the factor's product and give the same bits as that product.
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "check.hpp"
#include "minimax_track/sim/monte_carlo.hpp"
#include "minimax_track/sim/noise.hpp"
#include "minimax_track/sim/simulate.hpp"
#include "support.hpp"

using mt::Mat;

MT_TEST_MAIN {
  {
    // Not in ascending order (the factor is then a permuted diagonal), with a zero variance
    // (a zero row); a dense covariance keeps the product.
    mt::Vec c(6);
    c << 3.0, 0.5, 0.0, 2.0, 1e-6, 7.0;
    const mt::Noise diag = mt::Noise::gaussian(c.asDiagonal().toDenseMatrix());
    CHECK(long(diag.column.size()) == 6 && diag.column[2] == -1);
    mt::Noise dense_path = diag;
    dense_path.column.clear();
    const mt::RowMat a = diag.samples(500, 9, 1), b = dense_path.samples(500, 9, 1);
    CHECK((a.array() == b.array()).all());
    CHECK(a.col(2).isZero(0.0) && !a.col(5).isZero(0.0));
    const Mat S = Mat::Random(4, 4);
    CHECK(mt::Noise::gaussian(S * S.transpose() + Mat::Identity(4, 4)).column.empty());
  }
  const long n = 37, m = 3, nd = 2, p = 9, r = 2;
  std::srand(7);
  const Mat A = 0.9 * Mat::Identity(n, n) + 0.01 * Mat::Random(n, n);
  const mt::Plant plant = mt_test::plant_with_random_maps(A, m, nd, r, p, p);
  // Small gains keep the 30 steps bounded; bit-identity needs no more.
  const mt::ControllerGains gains = mt::make_controller_gains(
      plant, 0.01 * Mat::Random(m, n), 0.1 * Mat::Random(m, r), 0.1 * Mat::Random(m, r),
      0.1 * Mat::Random(m, nd), 0.05 * Mat::Random(n + nd, p));

  const long N = 30;
  mt::RowMat ref(N + 1, r);
  for (long k = 0; k <= N; ++k) ref(k, 0) = std::sin(0.2 * k), ref(k, 1) = std::cos(0.1 * k);
  mt::SimInputs in;
  in.r = mt::Series(ref);
  in.w_noise = mt::Noise::gaussian(0.01 * Mat::Identity(nd, nd));
  in.v_noise = mt::Noise::uniform(mt::Vec::Constant(p, 0.1));

  mt::MonteCarloOptions opt;
  opt.realisations = 11;
  opt.seed = 3;
  opt.trajectories = true;
  std::vector<mt::MonteCarloResult> runs;
  for (int lanes : {1, 2, 3, 4, 8, 0}) {
    for (int threads : {1, 2}) {
      opt.lanes = lanes;
      opt.threads = threads;
      runs.push_back(mt::monte_carlo(plant, {gains}, in, opt));
    }
  }
  const mt::MonteCarloResult& one = runs.front();
  for (const mt::MonteCarloResult& run : runs) {
    CHECK(run.x == one.x);
    CHECK(run.z == one.z);
    CHECK(run.u == one.u);
    CHECK(run.e == one.e);
    CHECK(run.rms == one.rms);
  }
  for (long i : {0L, 6L, 10L}) {
    const mt::SimResult sim = mt::simulate(plant, gains, in, mt::realisation_seed(opt.seed, i));
    CHECK(one.x.middleRows(i * (N + 1), N + 1) == sim.x);
    CHECK(one.u.middleRows(i * N, N) == sim.u);
  }
  // The realisations differ (each lane draws its own noise).
  CHECK((one.x.middleRows(0, N + 1) - one.x.middleRows(N + 1, N + 1)).cwiseAbs().maxCoeff() > 1e-6);
  // Bad lanes are refused, naming the option.
  opt.lanes = 9;
  bool refused = false;
  try {
    mt::monte_carlo(plant, {gains}, in, opt);
  } catch (const mt::Error& e) {
    refused = e.code() == mt::ErrorCode::kInvalidOption && std::string(e.what()).find("lanes") != std::string::npos;
  }
  CHECK(refused);
  CHECK(mt::monte_carlo_lanes(32, 1) == 4 && mt::monte_carlo_lanes(32, 2) == 4 &&
        mt::monte_carlo_lanes(31, 2) == 1 && mt::monte_carlo_lanes(100, 16) == 1 &&
        mt::monte_carlo_lanes(256, 16) == 4);
  return mt_test::report();
}
