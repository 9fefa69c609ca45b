// What a closed-loop run reads and writes: the signals over time (Series), the inputs of a
// run (SimInputs) and where its trajectories go (SimRecord). See simulate.hpp for the time
// convention.
#pragma once

#include "minimax_track/linalg/linalg.hpp"
#include "minimax_track/models/earth_frame.hpp"
#include "minimax_track/sim/noise.hpp"

namespace mt {

/// A non-owning row-major view of a signal over time (rows samples of cols entries). The
/// data must outlive the simulation. rows == 0 means "absent" (zero).
struct Series {
  const double* data = nullptr;
  long rows = 0;
  long cols = 0;
  Series() = default;
  Series(const double* d, long nrows, long ncols) : data(d), rows(nrows), cols(ncols) {}
  explicit Series(const RowMat& m) : data(m.data()), rows(m.rows()), cols(m.cols()) {}
  bool empty() const { return rows == 0; }
  const double* row(long k) const { return data + k * cols; }
};

/// Everything a run needs besides the plant and the gains. All views are non-owning.
struct SimInputs {
  Series r;          ///< (N+1+preview) x r references r_0..r_{N+preview}, required (N >= 0)
  /// Rows of r past r_N, for the controller's preview window (>= its Np; 0 without).
  long preview = 0;
  Series d;          ///< N x nd deterministic disturbance, or empty (zero)
  Series w;          ///< N x nd stochastic disturbance samples, or empty
  Series v;          ///< N x nv measurement noise samples, or empty
  Noise w_noise;     ///< added to w each step (seed stream 0), dim nd
  Noise v_noise;     ///< added to v each step (seed stream 1), dim nv
  EarthFrame d_frame;  ///< when enabled, d is in the earth frame and rotated by x_k
  Vec x0;            ///< initial plant state (model's n), empty: zero
  Vec z0;            ///< prior estimate of [x_0; d_0] (n + nd of the design), empty: zero
  long N() const { return r.rows - 1 - preview; }
};

/// Where a run writes its trajectories: row-major storage, nullptr = not recorded.
struct SimRecord {
  double* x = nullptr;   ///< (N+1) x n (model states)
  double* z = nullptr;   ///< N x (n + nd): [xhat; dhat] after the measurement update
  double* u = nullptr;   ///< N x m
  double* yr = nullptr;  ///< (N+1) x r
  double* e = nullptr;   ///< (N+1) x r, the tracking error yr_k - r_k
  double* y = nullptr;   ///< N x p (with V v)
  double* d = nullptr;   ///< N x nd, d_k in the plant's frame
  double* w = nullptr;   ///< N x nd, w_k applied (samples + noise)
  double* v = nullptr;   ///< N x nv, v_k applied
};

}  // namespace mt
