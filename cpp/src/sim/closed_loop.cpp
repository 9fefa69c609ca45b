#include "minimax_track/sim/closed_loop.hpp"

#include <algorithm>

#include "minimax_track/models/linear_plant.hpp"
#include "minimax_track/sim/row_store.hpp"

namespace mt {

ClosedLoop::ClosedLoop(const PlantModel& model, const Mat& V, const ControllerGains& gains)
    : model_(model.clone()), V_(V), ctrl_(gains) {
  const long n = model_->n(), nd = model_->nd(), p = model_->p(), r = model_->r();
  const long m = model_->m(), nv = V_.cols();
  if (const auto* lin = dynamic_cast<const LinearPlant*>(model_.get())) {
    const Plant& pl = lin->plant();
    linear_ = true;
    Mat P(n, m + n + nd), M(p, n + nd + nv);
    P << pl.B, pl.A, pl.G;
    M << pl.C, pl.H, V_;
    P_ = PackedMatrix(P);
    M_ = PackedMatrix(M);
    Cr_ = PackedMatrix(pl.Cr);
    for (Vec& q : q_) q = Vec::Zero(m + n + nd + nv);
  }
  x_ = Vec::Zero(n);
  xn_ = Vec::Zero(n);
  dk_ = Vec::Zero(nd);
  wk_ = Vec::Zero(nd);
  dw_ = Vec::Zero(nd);
  vk_ = Vec::Zero(nv);
  sw_ = Vec::Zero(nd);
  sv_ = Vec::Zero(nv);
  y_ = Vec::Zero(p);
  yr_ = Vec::Zero(r);
  ut_ = Vec::Zero(m);
  e_ = Vec::Zero(r);
  if (const long np = ctrl_.preview()) {
    refs_ = Vec::Zero((kBlock + np) * r + 8);
    refs0_ = aligned_offset(refs_.data());
    ffb_ = Vec::Zero(kBlock * m);
  }
}

void ClosedLoop::feedforward_block(const SimInputs& in, long k, long count) {
  // Windows r_{j+1} .. r_{j+1+Np} of steps j = k .. k+count-1: count + Np rows from r_{k+1}.
  const long r = in.r.cols, rows = count + ctrl_.preview();
  double* refs = refs_.data() + refs0_;
  std::copy(in.r.row(k + 1), in.r.row(k + 1) + rows * r, refs);
  ctrl_.window_feedforward(refs, count, ffb_.data());
}

void ClosedLoop::run(const SimInputs& in, std::uint64_t seed, const SimRecord& rec,
                     MetricsAccumulator* metrics) {
  if (linear_) run_impl<true>(in, seed, rec, metrics);
  else run_impl<false>(in, seed, rec, metrics);
}

template <bool Linear>
void ClosedLoop::run_impl(const SimInputs& in, std::uint64_t seed, const SimRecord& rec,
                          MetricsAccumulator* metrics) {
  const PlantModel& pm = *model_;
  const long n = pm.n(), nd = pm.nd(), p = pm.p(), r = pm.r(), m = pm.m();
  const long nv = V_.cols(), na = ctrl_.gains().na();
  const long N = in.N();
  Rng rng_w(seed, 0), rng_v(seed, 1);

  // Linear: x_k, dw_k, v_k live in q = [ut; x; dw; v], two of them alternating so that
  // [B A G] q_k can write x_{k+1} straight into q_{k+1}. Otherwise in x_, dw_, vk_.
  double *q = nullptr, *x = x_.data(), *dw = dw_.data(), *v = vk_.data();
  auto place = [&](long k) {  // the buffers of step k (linear)
    q = q_[k & 1].data();
    x = q + m;
    dw = x + n;
    v = dw + nd;
  };
  if constexpr (Linear) place(0);
  // The tracking output of x_k, written where it is recorded when it is.
  auto track = [&](long k) -> const double* {
    double* yr = rec.yr ? rec.yr + k * r : yr_.data();
    if constexpr (Linear) {
      Cr_.apply(x, yr);
    } else {
      pm.track(x_, yr_);
      if (rec.yr) copy_row(yr_.data(), r, yr);
    }
    return yr;
  };
  auto score = [&](long k, const double* yr) {  // e_k = yr_k - r_k
    if (!metrics && !rec.e) return;
    const double* rk = in.r.row(k);
    double* e = rec.e ? rec.e + k * r : e_.data();
    for (long i = 0; i < r; ++i) e[i] = yr[i] - rk[i];
    if (metrics) metrics->add(k, e);
  };
  const long row_doubles = (rec.x ? n : 0) + (rec.z ? na : 0) + (rec.u ? m : 0);
  const bool stream = 8.0 * double(N) * double(row_doubles) > kStreamBytes;

  if (in.x0.size()) std::copy(in.x0.data(), in.x0.data() + n, x);
  else std::fill(x, x + n, 0.0);
  if (in.z0.size()) ctrl_.reset(in.z0); else ctrl_.reset();
  // Preview: the windows' feedforward a block of steps ahead (feedforward_block).
  const long np = ctrl_.preview();
  const bool rotate = in.d_frame.enabled && !in.d.empty();
  const bool w_noise = in.w_noise.active(), v_noise = in.v_noise.active();

  for (long k = 0; k < N; ++k) {
    // Disturbances of this step, in the plant's frame.
    if (in.d.empty()) dk_.setZero();
    else if (rotate) in.d_frame.rotate(x, in.d.row(k), dk_.data(), nd);
    else copy_row(in.d.row(k), nd, dk_.data());
    if (in.w.empty()) wk_.setZero(); else copy_row(in.w.row(k), nd, wk_.data());
    if (w_noise) in.w_noise.add_sample(rng_w, wk_.data(), sw_);
    for (long i = 0; i < nd; ++i) dw[i] = dk_(i) + wk_(i);
    if (in.v.empty()) std::fill(v, v + nv, 0.0); else copy_row(in.v.row(k), nv, v);
    if (v_noise) in.v_noise.add_sample(rng_v, v, sv_);

    // Measurement (into the controller) and tracking output of x_k.
    double* y = ctrl_.measurement();
    if constexpr (Linear) {
      M_.apply(x, y);
    } else {
      pm.measure(x_, dw_, y_);
      if (nv > 0) y_.noalias() += V_ * vk_;
      copy_row(y_.data(), p, y);
    }
    if (rec.x) record_row(x, n, rec.x + k * n, stream);
    score(k, track(k));

    if (np) {
      const long j = k % kBlock;
      if (j == 0) feedforward_block(in, k, std::min(kBlock, N - k));
      ctrl_.step_with_feedforward(ffb_.data() + j * m);
    } else {
      double* refs = ctrl_.references();
      copy_row(in.r.row(k + 1), r, refs);
      copy_row(in.r.row(k), r, refs + r);
      ctrl_.step_in_place();
    }
    const double* ut = ctrl_.input();

    if (rec.z) record_row(ctrl_.estimate().data(), na, rec.z + k * na, stream);
    if (rec.u) record_row(ut, m, rec.u + k * m, stream);
    if (rec.y) copy_row(y, p, rec.y + k * p);
    if (rec.d) copy_row(dk_.data(), nd, rec.d + k * nd);
    if (rec.w) copy_row(wk_.data(), nd, rec.w + k * nd);
    if (rec.v) copy_row(v, nv, rec.v + k * nv);

    if constexpr (Linear) {
      copy_row(ut, m, q);
      const double* qk = q;
      place(k + 1);
      P_.apply(qk, x);
    } else {
      copy_row(ut, m, ut_.data());
      pm.step(x_, ut_, dw_, xn_);
      x_.swap(xn_);
      x = x_.data();  // swap exchanged the buffers
    }
  }
  if (rec.x) copy_row(x, n, rec.x + N * n);
  score(N, track(N));
  if (stream) fence_records();
}

}  // namespace mt
