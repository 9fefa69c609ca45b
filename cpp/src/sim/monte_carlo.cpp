#include "minimax_track/sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/models/linear_plant.hpp"

namespace mt {

namespace {

// Lanes of a block by default (bench_simulate.py --lanes: 4 and 8 are within noise of each
// other, and 4 leaves more blocks to share among threads; 2 was slower than 1 at n = 14).
constexpr long kDefaultLanes = 4;
// ... when every thread gets at least this many blocks of them (load balance), counting at
// least 2 threads, so that 1 and 2 threads run the same lanes.
constexpr long kBlocksPerThread = 4;

}  // namespace

int monte_carlo_lanes(long realisations, long threads) {
  const long blocks = kBlocksPerThread * std::max(threads, 2L);
  return realisations / kDefaultLanes >= blocks ? int(kDefaultLanes) : 1;
}

MonteCarloResult monte_carlo(const Plant& plant, const std::vector<ControllerGains>& designs,
                             const SimInputs& in, const MonteCarloOptions& opt,
                             const PlantModel* model) {
  plant.validate();
  LinearPlant linear(plant);
  const PlantModel& pm = model ? *model : static_cast<const PlantModel&>(linear);
  if (designs.empty()) throw Error(ErrorCode::kInvalidOption, "monte_carlo needs at least one design");
  if (opt.realisations < 1)
    throw Error(ErrorCode::kInvalidOption,
                "realisations must be >= 1, got " + std::to_string(opt.realisations));
  for (const auto& g : designs) check_simulation(pm, plant.V, g, in);
  const long N = in.N(), D = long(designs.size()), R = opt.realisations, T = D * R;
  const long n = pm.n(), na = designs[0].na(), m = pm.m(), r = pm.r();
  for (const auto& g : designs)
    if (g.na() != na)
      throw Error(ErrorCode::kShape, "all designs must have the same n + nd for stacking");
  {  // validate the windows once, here, rather than in a worker thread
    MetricsAccumulator probe(r, N + 1, opt.window, opt.steady);
  }
  if (opt.lanes < 0 || opt.lanes > 8)
    throw Error(ErrorCode::kInvalidOption,
                "lanes must be in 0..8 (0: chosen), got " + std::to_string(opt.lanes));
  MonteCarloResult res;
  res.designs = D;
  res.realisations = R;
  res.N = N;
  res.rms.resize(T, r);
  res.max_abs.resize(T, r);
  res.steady_state.resize(T, r);
  if (opt.trajectories) {
    res.x.resize(T * (N + 1), n);
    res.z.resize(T * N, na);
    res.u.resize(T * N, m);
    res.yr.resize(T * (N + 1), r);
    res.e.resize(T * (N + 1), r);
  }

  long threads = opt.threads > 0 ? opt.threads : long(std::thread::hardware_concurrency());
  threads = std::max(1L, threads);
  const long lanes = std::min(R, long(opt.lanes > 0 ? opt.lanes : monte_carlo_lanes(R, threads)));
  // Task t: design t / blocks, realisations (t % blocks) lanes ... + lanes - 1 (fewer in the
  // last block).
  const long blocks = R / lanes + (R % lanes != 0), tasks = D * blocks;
  threads = std::min(threads, tasks);

  std::atomic<long> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() {
    try {
      // `lanes` closed loops per design per thread, built on first use: no loop is built per
      // task (only the lanes' small metric accumulators).
      std::vector<std::vector<std::unique_ptr<ClosedLoop>>> loops(D);
      std::vector<ClosedLoop*> lane_loops(lanes);
      std::vector<std::uint64_t> seeds(lanes);
      std::vector<SimRecord> recs(lanes);
      std::vector<MetricsAccumulator> accs;
      std::vector<MetricsAccumulator*> acc_ptrs(lanes);
      for (long task; (task = next.fetch_add(1)) < tasks;) {
        const long j = task / blocks, i0 = (task % blocks) * lanes;
        const long count = std::min(lanes, R - i0);
        auto& mine = loops[j];
        while (long(mine.size()) < count)
          mine.push_back(std::make_unique<ClosedLoop>(pm, plant.V, designs[j]));
        accs.clear();
        for (long l = 0; l < count; ++l) accs.emplace_back(r, N + 1, opt.window, opt.steady);
        for (long l = 0; l < count; ++l) {
          const long t = j * R + i0 + l;  // the result's row block
          lane_loops[l] = mine[l].get();
          seeds[l] = realisation_seed(opt.seed, std::uint64_t(i0 + l));
          recs[l] = SimRecord();
          if (opt.trajectories) {
            recs[l].x = res.x.data() + t * (N + 1) * n;
            recs[l].z = N ? res.z.data() + t * N * na : nullptr;
            recs[l].u = N ? res.u.data() + t * N * m : nullptr;
            recs[l].yr = res.yr.data() + t * (N + 1) * r;
            recs[l].e = res.e.data() + t * (N + 1) * r;
          }
          acc_ptrs[l] = &accs[l];
        }
        ClosedLoop::run_lanes(lane_loops.data(), int(count), in, seeds.data(), recs.data(),
                              acc_ptrs.data());
        for (long l = 0; l < count; ++l) {
          const long t = j * R + i0 + l;
          accs[l].finish(res.rms.data() + t * r, res.max_abs.data() + t * r,
                         res.steady_state.data() + t * r);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(tasks);  // stop the other workers early
    }
  };

  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    // A thread the system cannot create is not fatal: the workers started take its share
    // (with none started, this thread does the work).
    for (long k = 0; k < threads; ++k) {
      try {
        pool.emplace_back(worker);
      } catch (const std::system_error&) {
        break;
      }
    }
    if (pool.empty()) worker();
    for (auto& th : pool) th.join();
  }
  if (failure) std::rethrow_exception(failure);
  return res;
}

}  // namespace mt
