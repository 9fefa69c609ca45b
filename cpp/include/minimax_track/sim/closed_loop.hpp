// The simulator's inner loop: one closed loop of a plant model and the runtime controller,
// with every buffer it needs allocated once.
#pragma once

#include <cstdint>
#include <memory>

#include "minimax_track/models/plant_model.hpp"
#include "minimax_track/sim/controller.hpp"
#include "minimax_track/sim/metrics.hpp"
#include "minimax_track/sim/packed_matrix.hpp"
#include "minimax_track/sim/sim_inputs.hpp"

namespace mt {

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
  // Preview: the window feedforward of steps k .. k+count-1 into ffb_ (count <= kBlock).
  void feedforward_block(const SimInputs& in, long k, long count);

  // Preview: the references are known ahead, so the window's feedforward (the preview FIR,
  // m x (Np+1) r) is computed for kBlock steps at a time, from an aligned copy of their
  // windows, before those steps run. Its gains and windows then stay in L1 while it runs
  // instead of competing with the plant's and filter's matrices every step (measured at
  // Np = 160 on the quadrotor: 2.2x the plain loop per step before, see bench_simulate).
  static constexpr long kBlock = 64;

  std::unique_ptr<PlantModel> model_;
  Mat V_;
  Controller ctrl_;
  bool linear_ = false;
  PackedMatrix P_;   // linear: [B A G], n x (m + n + nd)
  PackedMatrix M_;   // linear: [C H V], p x (n + nd + nv)
  PackedMatrix Cr_;  // linear: Cr
  Vec q_[2];         // linear: [ut; x; dw; v] of even and odd steps
  Vec x_, xn_, dk_, wk_, dw_, vk_, sw_, sv_, y_, yr_, ut_, e_;
  Vec refs_, ffb_;     // preview: the block's windows (from refs0_, 64-byte aligned), its ff
  long refs0_ = 0;
};

}  // namespace mt
