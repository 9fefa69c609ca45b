// The runtime controller: the augmented filter on z = [x; d] in current-estimate form and
// the final law (17) of the paper, run one sample at a time.
//
// Per step k, given the measurement y_k and the references r_k, r_{k+1}:
//   measurement update  z_k    = zp_k + L (y_k - Ca zp_k),  xhat_k = z_k[:n], dhat_k = z_k[n:]
//   law (17)            ut_k   = -Kx xhat_k - KS2 (r_{k+1} - r_k) + Kr r_{k+1} + Kd dhat_k
//   time update         zp_k+1 = Aa z_k + Ba ut_k
// The time update uses Aa = [[A, G], [0, I]] (built from A, not phi) whatever model the
// gain L was designed on: that is what the estimator really computes (ERRATA E8).
//
// With Np >= 1 steps of preview (design/preview.hpp) the ramp term -KS2 (r_{k+1} - r_k)
// is replaced by sum_{j=1..Np} Kp_j (r_{k+1+j} - r_{k+1}) + Ka a + Kb b, a = r_{k+1+Np} -
// r_{k+1}, b = r_{k+1+Np} - r_{k+Np}: the step reads the window r_{k+1..k+1+Np}, held in
// a ring buffer so that each step needs only the newest reference r_{k+1+Np}.
#pragma once

#include "minimax_track/linalg/linalg.hpp"
#include "minimax_track/models/plant.hpp"
#include "minimax_track/sim/packed_matrix.hpp"
#include "minimax_track/sim/wide_matrix.hpp"

namespace mt {

/// The matrices the runtime controller needs. n states, nd disturbances, m inputs,
/// p measurements, r tracking outputs; na = n + nd.
struct ControllerGains {
  long n = 0;   ///< states of the design model (xhat = z[:n])
  long nd = 0;  ///< disturbances (dhat = z[n:])
  Mat Aa;       ///< na x na, [[A, G], [0, I]]
  Mat Ba;       ///< na x m,  [B; 0]
  Mat Ca;       ///< p x na,  [C, H]
  Mat L;        ///< na x p,  filter gain, current-estimate form
  Mat Kx;       ///< m x n
  Mat KS2;      ///< m x r
  Mat Kr;       ///< m x r
  Mat Kd;       ///< m x nd
  // Preview (empty Kp: none, the paper's law (17) with KS2).
  Mat Kp;       ///< m x (Np r): [Kp_1, .., Kp_Np]
  Mat Ka;       ///< m x r (Np >= 1; empty otherwise)
  Mat Kb;       ///< m x r (Np >= 1; empty otherwise)

  long na() const { return n + nd; }
  long m() const { return Ba.cols(); }
  long p() const { return Ca.rows(); }
  long r() const { return Kr.cols(); }
  /// Np, the steps of preview (0: none).
  long preview() const { return Kr.cols() > 0 ? Kp.cols() / Kr.cols() : 0; }

  /// Checks every shape against n, nd (n >= 1, nd >= 0) and finiteness; throws kShape /
  /// kNotFinite naming the matrix and its size.
  void validate() const;
};

/// Gains for a plant of equation (1) and the five design matrices: builds Aa, Ba, Ca from
/// the plant and checks Kx (m x n), KS2 (m x r), Kr (m x r), Kd (m x nd), L ((n+nd) x p),
/// and with preview Kp (m x (Np r), Np >= 1), Ka and Kb (m x r); Kp with no columns: none.
ControllerGains make_controller_gains(const Plant& plant, const Mat& Kx, const Mat& KS2,
                                      const Mat& Kr, const Mat& Kd, const Mat& L,
                                      const Mat& Kp = Mat(), const Mat& Ka = Mat(),
                                      const Mat& Kb = Mat());

/// The gains on the window [r_{k+1}; ..; r_{k+1+Np}] of the preview law (Np >= 1), with Kr
/// folded in: m x ((Np+1) r), block i on r_{k+1+i}. The law's feedforward and reference
/// terms are this matrix times the window.
Mat preview_window_gains(const ControllerGains& g);

/// The controller state is the prior estimate zp of [x; d] (before the measurement of the
/// current step). step() allocates nothing: every buffer is sized at construction.
class Controller {
 public:
  /// Validates the gains; the prior estimate starts at zero.
  explicit Controller(ControllerGains gains);

  const ControllerGains& gains() const { return g_; }

  /// Sets the prior estimate to zero.
  void reset();
  /// Sets the prior estimate zp (size na, finite; checked).
  void reset(const Vec& zp);
  /// The prior estimate zp of [x; d] for the next measurement (size na).
  Eigen::VectorBlock<const Vec> state() const { return s1_.head(g_.na()); }
  /// Same as reset(zp).
  void set_state(const Vec& zp) { reset(zp); }
  /// The updated estimate z = [xhat; dhat] of the last step (zero before the first).
  Eigen::VectorBlock<const Vec> estimate() const { return s2_.segment(2 * g_.r(), g_.na()); }

  /// One sample: measurement y (p), references r_k (r) and r_{k+1} (r); writes the input
  /// ut (size m, must be presized) and advances the state. Sizes are checked (cheap), so a
  /// wrong size throws kShape instead of corrupting memory. Without preview only (Np >= 1
  /// throws kInvalidOption: use step_ahead or step_window).
  void step(const Vec& y, const Vec& r_k, const Vec& r_next, Vec& ut);

  /// As step(), for callers that have already checked the sizes (Np = 0: not checked).
  void step_unchecked(const Vec& y, const Vec& r_k, const Vec& r_next, Vec& ut);

  /// Np = gains().preview().
  long preview() const { return np_; }

  /// Preview (Np >= 1): one sample with the whole window, rows r_{k+1}, .., r_{k+1+Np}
  /// ((Np+1) x r, row-major data); it replaces the held window. Throws kShape on sizes,
  /// kInvalidOption without preview.
  void step_window(const Vec& y, const double* window, long rows, long cols, Vec& ut);
  /// Preview (Np >= 1): the references r_{k+1}, .., r_{k+Np} known before the next step
  /// (Np x r, row-major), so that the steps that follow need only the newest reference.
  void prime(const double* refs, long rows, long cols);
  /// Preview (Np >= 1): one sample given the newest reference r_{k+1+Np} (r); the window's
  /// others are held from the previous steps (or prime()).
  void step_ahead(const Vec& y, const Vec& r_newest, Vec& ut);
  /// The window r_{k+1..k+1+Np} of the last step (or as primed: its first row is then not
  /// yet known and zero), (Np+1) x r row-major; empty without preview.
  const double* window() const { return ring_.data() + ring0_ + head_ * g_.r(); }

  /// Preview (Np >= 1), for a caller that knows the references ahead (the simulator): the
  /// window's feedforward (m entries) of `count` consecutive windows, window j being the
  /// Np+1 rows of r entries from refs + j r (row-major), written to ff + j m. Windows that
  /// start on 64-byte boundaries run fastest (the held window does). Not checked.
  void window_feedforward(const double* refs, long count, double* ff) const;
  /// Preview (Np >= 1): one in-place sample (measurement() written) with the window's
  /// feedforward ff (m entries, from window_feedforward) instead of the held window, which
  /// is neither read nor advanced. ut equals step_in_place()'s with that window bit for bit:
  /// the same products in the same order.
  void step_with_feedforward(const double* ff) {
    Controller* self = this;
    finish_lanes(&self, 1, &ff);
  }

  // In-place stepping for the simulator's loop, without copies in and out: write y_k into
  // measurement() (p entries), r_{k+1} and r_k into references() (2r entries, r_{k+1}
  // first; with preview only r_{k+1+Np}, r entries), call step_in_place(), read ut_k from
  // input() (m entries) and the updated estimate from estimate(). step() and step_ahead()
  // are these calls with copies.
  double* measurement() { return s1_.data() + g_.na(); }
  double* references() { return s2_.data(); }
  void step_in_place() {
    Controller* self = this;
    step_in_place_lanes(&self, 1);
  }
  const double* input() const { return s2_.data() + 2 * g_.r() + g_.na(); }

  // Lanes: the same step for several distinct controllers with the same gains (the
  // realisations of a Monte Carlo run in lockstep; not checked). Each controller's result is bit for bit its own step's;
  // the products share the loads of the gains (PackedMatrix::apply_lanes).
  /// step_in_place() of c[0 .. lanes).
  static void step_in_place_lanes(Controller* const* c, int lanes);
  /// step_with_feedforward(ff[l]) of c[l], l < lanes.
  static void step_with_feedforward_lanes(Controller* const* c, int lanes,
                                          const double* const* ff) {
    if (lanes >= 1) finish_lanes(c, lanes, ff);
  }

 private:
  // The law (17) step of c[0 .. lanes).
  static void plain_lanes(Controller* const* c, int lanes);
  // The preview law; push: take references() as r_{k+1+Np} into the ring first. Then the
  // window's feedforward into ff_.
  void preview_feedforward(bool push);
  void step_preview(bool push);
  // The preview step of c[l] once its window's feedforward ff[l] (m) is known.
  static void finish_lanes(Controller* const* c, int lanes, const double* const* ff);
  void need_preview(const char* what) const;

  ControllerGains g_;
  long np_ = 0;
  // Preview: ut = [-Kx, Kd] z + preview_window_gains() window. The window lives in a ring
  // of Np+1 rows stored twice (rows i and i + Np + 1 equal), so that the Np+1 rows from
  // head_ on are always contiguous and in time order: one product, no copy of the window.
  PackedMatrix Kz_;
  WideMatrix Kw_;
  // ring_ from index ring0_ (64-byte aligned at construction: the window's vector loads
  // then never straddle cache lines when r is a multiple of 4).
  Vec ring_, ff_;
  long ring0_ = 0, head_ = 0;
  // The three stages as one product each (few, larger products are faster than many
  // small ones at these sizes; the result differs from the formulas above by rounding),
  // laid out so that every product reads and writes contiguous slices:
  //   s1 = [zp; y],  s2 = [r_{k+1}; r_k; z; ut]
  //   z  = [I - L Ca, L] s1                           -> s2.z
  //   ut = [Kr - KS2, KS2, -Kx, Kd] [r_{k+1}; r_k; z] -> s2.ut
  //   zp = [Aa, Ba] [z; ut]                           -> s1.zp
  PackedMatrix Mz_, Ku_, Mp_;
  Vec s1_, s2_;
};

}  // namespace mt
