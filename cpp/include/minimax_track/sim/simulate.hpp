// Closed-loop simulation of a plant (equation (1), or any PlantModel) with the runtime
// controller. Time convention (k = 0..N-1):
//   dw_k = d_k + w_k                         (d_k rotated from the earth frame if asked)
//   y_k  = h(x_k, dw_k) + V v_k              (linear: C x_k + H dw_k + V v_k)
//   ut_k = controller(y_k, r_k, r_{k+1})     (filter update, law (17), filter time update)
//   x_{k+1} = f(x_k, ut_k, dw_k)             (linear: A x_k + B ut_k + G dw_k)
// r has N+1 rows r_0..r_N (with a controller that previews Np steps, N+1+P rows, P =
// in.preview >= Np: ut_k then reads r_{k+1..k+1+Np}); d, w, v have N rows; x, yr and e = yr - r are recorded for
// k = 0..N, the estimates z_k = [xhat_k; dhat_k], ut_k, y_k, d_k, w_k, v_k for k = 0..N-1.
#pragma once

#include <cstdint>

#include "minimax_track/linalg/error.hpp"  // what simulate() throws
#include "minimax_track/models/plant.hpp"
#include "minimax_track/models/plant_model.hpp"
#include "minimax_track/sim/check_simulation.hpp"
#include "minimax_track/sim/closed_loop.hpp"
#include "minimax_track/sim/controller.hpp"
#include "minimax_track/sim/sim_inputs.hpp"

namespace mt {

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
