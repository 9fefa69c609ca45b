#include "minimax_track/sim/closed_loop.hpp"

#include <algorithm>

#include "minimax_track/models/linear_plant.hpp"
#include "minimax_track/sim/row_store.hpp"

namespace mt {

ClosedLoop::ClosedLoop(const PlantModel& model, const Mat& V, const ControllerGains& gains)
    : model_(model.clone()), V_(V), ctrl_(gains) {
  const long n = model_->n(), nd = model_->nd(), p = model_->p(), r = model_->r();
  const long m = model_->m(), nv = V_.cols();
  n_ = n, m_ = m, nd_ = nd, p_ = p, r_ = r, nv_ = nv, na_ = gains.na();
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
  ClosedLoop* self = this;
  run_lanes(&self, 1, in, &seed, &rec, &metrics);
}

void ClosedLoop::run_lanes(ClosedLoop* const* loops, int lanes, const SimInputs& in,
                           const std::uint64_t* seeds, const SimRecord* recs,
                           MetricsAccumulator* const* metrics) {
  for (int l0 = 0; l0 < lanes; l0 += kMaxLanes) {
    const int count = std::min(kMaxLanes, lanes - l0);
    for (int l = 0; l < count; ++l)
      loops[l0 + l]->begin(in, seeds[l0 + l], recs[l0 + l], metrics[l0 + l]);
    if (loops[l0]->linear_) run_impl<true>(loops + l0, count, in);
    else run_impl<false>(loops + l0, count, in);
  }
}

// The stages below run once per lane per step: inlined into run_impl, a single run costs
// what the loop written out in one function did (callgrind: +20 % instructions per step as
// calls, and the virtual PlantModel sizes read per step, before).
#if defined(__GNUC__)
#define MT_STAGE __attribute__((always_inline)) inline
#else
#define MT_STAGE inline
#endif

MT_STAGE void ClosedLoop::place(long k) {  // the buffers of step k (linear)
  cur_q_ = q_[k & 1].data();
  cur_x_ = cur_q_ + m_;
  cur_dw_ = cur_x_ + n_;
  cur_v_ = cur_dw_ + nd_;
}

void ClosedLoop::begin(const SimInputs& in, std::uint64_t seed, const SimRecord& rec,
                       MetricsAccumulator* metrics) {
  const long n = n_, m = m_, na = na_;
  rng_w_ = Rng(seed, 0);
  rng_v_ = Rng(seed, 1);
  rec_ = rec;
  metrics_ = metrics;
  if (linear_) {
    place(0);
  } else {
    cur_x_ = x_.data(), cur_dw_ = dw_.data(), cur_v_ = vk_.data();
  }
  const long row_doubles = (rec.x ? n : 0) + (rec.z ? na : 0) + (rec.u ? m : 0);
  stream_ = 8.0 * double(in.N()) * double(row_doubles) > kStreamBytes;
  if (in.x0.size()) std::copy(in.x0.data(), in.x0.data() + n, cur_x_);
  else std::fill(cur_x_, cur_x_ + n, 0.0);
  if (in.z0.size()) ctrl_.reset(in.z0); else ctrl_.reset();
}

// Disturbances and noises of step k, in the plant's frame.
MT_STAGE void ClosedLoop::draw_inputs(const SimInputs& in, long k) {
  const long nd = nd_, nv = nv_;
  if (in.d.empty()) dk_.setZero();
  else if (in.d_frame.enabled) in.d_frame.rotate(cur_x_, in.d.row(k), dk_.data(), nd);
  else copy_row(in.d.row(k), nd, dk_.data());
  if (in.w.empty()) wk_.setZero(); else copy_row(in.w.row(k), nd, wk_.data());
  if (in.w_noise.active()) in.w_noise.add_sample(rng_w_, wk_.data(), sw_);
  for (long i = 0; i < nd; ++i) cur_dw_[i] = dk_(i) + wk_(i);
  if (in.v.empty()) std::fill(cur_v_, cur_v_ + nv, 0.0); else copy_row(in.v.row(k), nv, cur_v_);
  if (in.v_noise.active()) in.v_noise.add_sample(rng_v_, cur_v_, sv_);
}

// Nonlinear: the measurement of x_k into the controller.
MT_STAGE void ClosedLoop::measure_model() {
  model_->measure(x_, dw_, y_);
  if (nv_ > 0) y_.noalias() += V_ * vk_;
  copy_row(y_.data(), p_, ctrl_.measurement());
}

// The tracking output of x_k, written where it is recorded when it is.
MT_STAGE const double* ClosedLoop::track(long k) {
  const long r = r_;
  double* yr = rec_.yr ? rec_.yr + k * r : yr_.data();
  if (linear_) {
    Cr_.apply(cur_x_, yr);
  } else {
    model_->track(x_, yr_);
    if (rec_.yr) copy_row(yr_.data(), r, yr);
  }
  return yr;
}

MT_STAGE void ClosedLoop::score(const SimInputs& in, long k, const double* yr) {  // e_k = yr_k - r_k
  if (!metrics_ && !rec_.e) return;
  const long r = r_;
  const double* rk = in.r.row(k);
  double* e = rec_.e ? rec_.e + k * r : e_.data();
  for (long i = 0; i < r; ++i) e[i] = yr[i] - rk[i];
  if (metrics_) metrics_->add(k, e);
}

MT_STAGE void ClosedLoop::observe(const SimInputs& in, long k) {
  const long n = n_;
  if (rec_.x) record_row(cur_x_, n, rec_.x + k * n, stream_);
  score(in, k, track(k));
}

// Without preview: r_{k+1} and r_k into the controller.
MT_STAGE void ClosedLoop::load_references(const SimInputs& in, long k) {
  const long r = r_;
  double* refs = ctrl_.references();
  copy_row(in.r.row(k + 1), r, refs);
  copy_row(in.r.row(k), r, refs + r);
}

// The records of step k once ut_k is known, and ut_k into the plant's input.
MT_STAGE void ClosedLoop::keep_step(long k) {
  const long m = m_, p = p_, nd = nd_, nv = nv_;
  const long na = na_;
  const double* ut = ctrl_.input();
  if (rec_.z) record_row(ctrl_.estimate().data(), na, rec_.z + k * na, stream_);
  if (rec_.u) record_row(ut, m, rec_.u + k * m, stream_);
  if (rec_.y) copy_row(ctrl_.measurement(), p, rec_.y + k * p);
  if (rec_.d) copy_row(dk_.data(), nd, rec_.d + k * nd);
  if (rec_.w) copy_row(wk_.data(), nd, rec_.w + k * nd);
  if (rec_.v) copy_row(cur_v_, nv, rec_.v + k * nv);
  if (linear_) {
    copy_row(ut, m, cur_q_);
    prev_q_ = cur_q_;
    place(k + 1);
  } else {
    copy_row(ut, m, ut_.data());
  }
}

// Nonlinear: x_{k+1} from the model.
MT_STAGE void ClosedLoop::step_model() {
  model_->step(x_, ut_, dw_, xn_);
  x_.swap(xn_);
  cur_x_ = x_.data();  // swap exchanged the buffers
}

void ClosedLoop::finish(const SimInputs& in) {
  const long N = in.N(), n = n_;
  if (rec_.x) copy_row(cur_x_, n, rec_.x + N * n);
  score(in, N, track(N));
  if (stream_) fence_records();
}

#undef MT_STAGE

// One step of every lane, stage by stage: each lane's stages run in the order of a single
// run, and only the products in between are shared (the same matrices for every lane).
template <bool Linear>
void ClosedLoop::run_impl(ClosedLoop* const* loops, int lanes, const SimInputs& in) {
  ClosedLoop& first = *loops[0];
  const long N = in.N(), m = first.m_, np = first.ctrl_.preview();
  const double* xs[kMaxLanes];
  double* ys[kMaxLanes];
  Controller* ctrls[kMaxLanes];
  const double* ffs[kMaxLanes];
  for (int l = 0; l < lanes; ++l) ctrls[l] = &loops[l]->ctrl_;

  for (long k = 0; k < N; ++k) {
    for (int l = 0; l < lanes; ++l) loops[l]->draw_inputs(in, k);
    // Measurement (into the controller) and tracking output of x_k.
    if constexpr (Linear) {
      if (lanes == 1) {
        first.M_.apply(first.cur_x_, first.ctrl_.measurement());
      } else {
        for (int l = 0; l < lanes; ++l)
          xs[l] = loops[l]->cur_x_, ys[l] = loops[l]->ctrl_.measurement();
        first.M_.apply_lanes(xs, ys, lanes);
      }
    } else {
      for (int l = 0; l < lanes; ++l) loops[l]->measure_model();
    }
    for (int l = 0; l < lanes; ++l) loops[l]->observe(in, k);

    if (np) {
      // The references are the lanes' common input: the first lane's feedforward serves all.
      const long j = k % kBlock;
      if (j == 0) first.feedforward_block(in, k, std::min(kBlock, N - k));
      for (int l = 0; l < lanes; ++l) ffs[l] = first.ffb_.data() + j * m;
      Controller::step_with_feedforward_lanes(ctrls, lanes, ffs);
    } else {
      for (int l = 0; l < lanes; ++l) loops[l]->load_references(in, k);
      Controller::step_in_place_lanes(ctrls, lanes);
    }
    for (int l = 0; l < lanes; ++l) loops[l]->keep_step(k);

    if constexpr (Linear) {
      if (lanes == 1) {
        first.P_.apply(first.prev_q_, first.cur_x_);
      } else {
        for (int l = 0; l < lanes; ++l) xs[l] = loops[l]->prev_q_, ys[l] = loops[l]->cur_x_;
        first.P_.apply_lanes(xs, ys, lanes);
      }
    } else {
      for (int l = 0; l < lanes; ++l) loops[l]->step_model();
    }
  }
  for (int l = 0; l < lanes; ++l) loops[l]->finish(in);
}

}  // namespace mt
