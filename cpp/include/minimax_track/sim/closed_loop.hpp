// The simulator's inner loop: one closed loop of a plant model and the runtime controller,
// with every buffer it needs allocated once.
#pragma once

#include <cstdint>
#include <memory>

#include "minimax_track/models/plant_model.hpp"
#include "minimax_track/sim/controller.hpp"
#include "minimax_track/sim/metrics.hpp"
#include "minimax_track/sim/noise.hpp"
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
  /// Several realisations in lockstep: loop l runs seeds[l] into recs[l] and metrics[l]
  /// (may be null), each bit for bit what loops[l]->run() gives; the products of a step
  /// share the loads of their matrices across the lanes (PackedMatrix::apply_lanes).
  /// Preconditions: run()'s, and distinct loops, all built from the same model, V and gains.
  static void run_lanes(ClosedLoop* const* loops, int lanes, const SimInputs& in,
                        const std::uint64_t* seeds, const SimRecord* recs,
                        MetricsAccumulator* const* metrics);
  const PlantModel& model() const { return *model_; }
  const Controller& controller() const { return ctrl_; }

 private:
  template <bool Linear>
  static void run_impl(ClosedLoop* const* loops, int lanes, const SimInputs& in);
  // The stages of step k for this loop, between the products that run_impl shares across
  // the lanes (see closed_loop.cpp).
  void begin(const SimInputs& in, std::uint64_t seed, const SimRecord& rec,
             MetricsAccumulator* metrics);
  void draw_inputs(const SimInputs& in, long k);
  void measure_model();
  void observe(const SimInputs& in, long k);
  void load_references(const SimInputs& in, long k);
  void keep_step(long k);
  void step_model();
  void finish(const SimInputs& in);
  void place(long k);
  const double* track(long k);
  void score(const SimInputs& in, long k, const double* yr);
  // Preview: the window feedforward of steps k .. k+count-1 into ffb_ (count <= kBlock).
  void feedforward_block(const SimInputs& in, long k, long count);

  // Preview: the references are known ahead, so the window's feedforward (the preview FIR,
  // m x (Np+1) r) is computed for kBlock steps at a time, from an aligned copy of their
  // windows, before those steps run. Its gains and windows then stay in L1 while it runs
  // instead of competing with the plant's and filter's matrices every step (measured at
  // Np = 160 on the quadrotor: 2.2x the plain loop per step before, see bench_simulate).
  static constexpr long kBlock = 64;
  // Lanes run in lockstep at most this many at a time (pointer arrays on the stack).
  static constexpr int kMaxLanes = 8;

  std::unique_ptr<PlantModel> model_;
  Mat V_;
  Controller ctrl_;
  bool linear_ = false;
  long n_ = 0, m_ = 0, nd_ = 0, p_ = 0, r_ = 0, nv_ = 0, na_ = 0;  // the model's (not virtual)
  PackedMatrix P_;   // linear: [B A G], n x (m + n + nd)
  PackedMatrix M_;   // linear: [C H V], p x (n + nd + nv)
  PackedMatrix Cr_;  // linear: Cr
  Vec q_[2];         // linear: [ut; x; dw; v] of even and odd steps
  Vec x_, xn_, dk_, wk_, dw_, vk_, sw_, sv_, y_, yr_, ut_, e_;
  Vec refs_, ffb_;     // preview: the block's windows (from refs0_, 64-byte aligned), its ff
  long refs0_ = 0;
  // The run in progress. Linear: x_k, dw_k, v_k live in q = [ut; x; dw; v], two of them
  // alternating so that [B A G] q_k can write x_{k+1} straight into q_{k+1} (prev_q_: q_k
  // once x_{k+1}'s buffer is placed). Otherwise in x_, dw_, vk_.
  Rng rng_w_, rng_v_;
  double *cur_q_ = nullptr, *cur_x_ = nullptr, *cur_dw_ = nullptr, *cur_v_ = nullptr;
  const double* prev_q_ = nullptr;
  SimRecord rec_;
  MetricsAccumulator* metrics_ = nullptr;
  bool stream_ = false;
};

}  // namespace mt
