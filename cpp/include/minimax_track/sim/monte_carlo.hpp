// Monte Carlo: many seeded noise realisations, optionally for several designs, on
// std::threads, several realisations of a design in lockstep (lanes). Run (design j,
// realisation i) uses the noise seed realisation_seed(seed, i)
// (the same noise for every design: common random numbers) and writes only its own slots,
// so the results are bit-identical for any number of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "minimax_track/sim/simulate.hpp"

namespace mt {

struct MonteCarloOptions {
  long realisations = 1;        ///< R >= 1
  std::uint64_t seed = 0;       ///< base seed
  int threads = 1;              ///< worker threads; <= 0: hardware concurrency
  bool trajectories = false;    ///< also keep x, z, u, yr of every run
  Window window;                ///< RMS / max window over the N+1 samples of e
  Window steady{-1, -1};        ///< steady-state window (default: the last sample)
  /// Realisations of a design run in lockstep, sharing the loads of the loop's matrices
  /// (ClosedLoop::run_lanes; the results are the same bits for any value). 0: chosen
  /// (monte_carlo_lanes); otherwise 1..8.
  int lanes = 0;
};

/// The lanes monte_carlo runs on `threads` threads when MonteCarloOptions::lanes is 0: 4
/// (faster than 1 at every size measured, linear or not: 1.04-1.5x, benchmarks/
/// bench_simulate.py --lanes) when that leaves at least 4 blocks per thread, counting at
/// least 2 threads (so 4 from 32 realisations on 1 or 2 threads, the same lanes for both);
/// else 1.
int monte_carlo_lanes(long realisations, long threads);

/// Results for D designs and R realisations, run t = j R + i. Metrics are (D R) x r;
/// trajectories, when kept, are stacked row blocks: x ((D R (N+1)) x n), z ((D R N) x na),
/// u ((D R N) x m), yr and e = yr - r ((D R (N+1)) x r).
struct MonteCarloResult {
  long designs = 0, realisations = 0, N = 0;
  RowMat rms, max_abs, steady_state;
  RowMat x, z, u, yr, e;
};

/// Runs D x R closed loops (checks every input first; throws before starting threads).
/// Every design must fit the plant (or model). in.w / in.v arrays, when given, are shared
/// by all realisations; the noise sources are drawn per realisation.
MonteCarloResult monte_carlo(const Plant& plant, const std::vector<ControllerGains>& designs,
                             const SimInputs& in, const MonteCarloOptions& options,
                             const PlantModel* model = nullptr);

}  // namespace mt
