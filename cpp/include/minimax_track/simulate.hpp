// Closed-loop simulation of a plant (equation (1), or any PlantModel) with the runtime
// controller. Time convention (k = 0..N-1):
//   dw_k = d_k + w_k                         (d_k rotated from the earth frame if asked)
//   y_k  = h(x_k, dw_k) + V v_k              (linear: C x_k + H dw_k + V v_k)
//   ut_k = controller(y_k, r_k, r_{k+1})     (filter update, law (17), filter time update)
//   x_{k+1} = f(x_k, ut_k, dw_k)             (linear: A x_k + B ut_k + G dw_k)
// r has N+1 rows r_0..r_N; d, w, v have N rows; x, yr and e = yr - r are recorded for
// k = 0..N, the estimates z_k = [xhat_k; dhat_k], ut_k, y_k, d_k, w_k, v_k for k = 0..N-1.
#pragma once

#include <cstdint>
#include <memory>

#include "minimax_track/controller.hpp"
#include "minimax_track/earth_frame.hpp"
#include "minimax_track/error.hpp"  // what simulate() throws
#include "minimax_track/linalg.hpp"
#include "minimax_track/metrics.hpp"
#include "minimax_track/noise.hpp"
#include "minimax_track/packed_matrix.hpp"
#include "minimax_track/plant.hpp"
#include "minimax_track/plant_model.hpp"

namespace mt {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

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
  Series r;          ///< (N+1) x r references, required (N >= 0)
  Series d;          ///< N x nd deterministic disturbance, or empty (zero)
  Series w;          ///< N x nd stochastic disturbance samples, or empty
  Series v;          ///< N x nv measurement noise samples, or empty
  Noise w_noise;     ///< added to w each step (seed stream 0), dim nd
  Noise v_noise;     ///< added to v each step (seed stream 1), dim nv
  EarthFrame d_frame;  ///< when enabled, d is in the earth frame and rotated by x_k
  Vec x0;            ///< initial plant state (model's n), empty: zero
  Vec z0;            ///< prior estimate of [x_0; d_0] (n + nd of the design), empty: zero
  long N() const { return r.rows - 1; }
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

/// Checks every size, index, window-independent option and finiteness before a run, so
/// that the loop cannot index out of bounds. model's m, nd, p, r must match the gains and
/// V (p x nv, the plant's noise input).
void check_simulation(const PlantModel& model, const Mat& V, const ControllerGains& gains,
                      const SimInputs& in);

/// One closed loop with its workspace: a clone of the plant model, the controller and every
/// buffer. run() allocates nothing (after construction), so it can be repeated cheaply.
/// When the model is a LinearPlant the loop uses stacked products ([B A G] on [ut; x; dw],
/// [C H V] on [x; dw; v]), which agree with the PlantModel calls to rounding.
class ClosedLoop {
 public:
  ClosedLoop(const PlantModel& model, const Mat& V, const ControllerGains& gains);
  /// One realisation with noise seed `seed`. Preconditions: check_simulation(in) passed and
  /// the record buffers (when given) have the documented sizes. metrics may be null.
  void run(const SimInputs& in, std::uint64_t seed, const SimRecord& rec,
           MetricsAccumulator* metrics);
  const PlantModel& model() const { return *model_; }
  const Controller& controller() const { return ctrl_; }

 private:
  template <bool Linear>
  void run_impl(const SimInputs& in, std::uint64_t seed, const SimRecord& rec,
                MetricsAccumulator* metrics);

  std::unique_ptr<PlantModel> model_;
  Mat V_;
  Controller ctrl_;
  bool linear_ = false;
  PackedMatrix P_;   // linear: [B A G], n x (m + n + nd)
  PackedMatrix M_;   // linear: [C H V], p x (n + nd + nv)
  PackedMatrix Cr_;  // linear: Cr
  Vec q_[2];         // linear: [ut; x; dw; v] of even and odd steps
  Vec x_, xn_, dk_, wk_, dw_, vk_, sw_, sv_, y_, yr_, ut_, e_;
};

/// The trajectories of one run (see SimRecord for the shapes).
struct SimResult {
  RowMat x, z, u, yr, e, y, d, w, v;
};

/// One closed-loop run of `plant` (equation (1)) or, when model is given, of that model
/// (with the plant's V for the measurement noise). Checks all inputs first. x, z, u, yr, e
/// are always recorded; y, d, w, v only when record_signals (they double the memory).
SimResult simulate(const Plant& plant, const ControllerGains& gains, const SimInputs& in,
                   std::uint64_t seed = 0, const PlantModel* model = nullptr,
                   bool record_signals = true);

/// The same run written into caller-owned row-major buffers x (N+1) x n_model,
/// z N x (n + nd), u N x m, yr and e (N+1) x r (shapes checked: kShape), so that repeated
/// runs of one length reuse their memory instead of paying for fresh pages each time.
void simulate_into(const Plant& plant, const ControllerGains& gains, const SimInputs& in,
                   std::uint64_t seed, const PlantModel* model, Eigen::Ref<RowMat> x,
                   Eigen::Ref<RowMat> z, Eigen::Ref<RowMat> u, Eigen::Ref<RowMat> yr,
                   Eigen::Ref<RowMat> e);

}  // namespace mt
