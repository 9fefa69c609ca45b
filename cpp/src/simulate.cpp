#include "minimax_track/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#if defined(__x86_64__)
#include <emmintrin.h>
#endif

#include "minimax_track/error.hpp"
#include "minimax_track/linear_plant.hpp"

namespace mt {

namespace {

std::string str(long v) { return std::to_string(v); }

// Index of the first NaN or Inf of p[0 .. n), or -1. The inputs are checked before every
// run, so this is written to vectorise: per block of 256 an integer test of the exponent
// bits (all ones for NaN and Inf), and only a block with a hit is searched.
long first_non_finite(const double* p, long n) {
  constexpr std::uint64_t kExp = 0x7ff0000000000000ULL;
  for (long b = 0; b < n; b += 256) {
    const long e = std::min(n, b + 256);
    std::uint64_t hit = 0;
    for (long i = b; i < e; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, p + i, sizeof bits);
      hit |= std::uint64_t((bits & kExp) == kExp);
    }
    if (hit)
      for (long i = b; i < e; ++i)
        if (!std::isfinite(p[i])) return i;
  }
  return -1;
}

void check_series(const Series& s, const char* name, long rows, long cols, bool optional) {
  if (optional && s.rows == 0) return;
  if (s.rows != rows || s.cols != cols)
    throw Error(ErrorCode::kShape, std::string(name) + " must have shape (" + str(rows) + ", " +
                                       str(cols) + "), got (" + str(s.rows) + ", " + str(s.cols) +
                                       ")");
  if (rows > 0 && s.data == nullptr)
    throw Error(ErrorCode::kShape, std::string(name) + " has no data");
  const long i = first_non_finite(s.data, rows * cols);
  if (i >= 0)
    throw Error(ErrorCode::kNotFinite, std::string(name) + " has a NaN or Inf entry at row " +
                                           str(i / cols) + ", column " + str(i % cols));
}

void check_vec(const Vec& v, const char* name, long size) {
  if (v.size() == 0) return;
  if (v.size() != size)
    throw Error(ErrorCode::kShape, std::string(name) + " must have " + str(size) +
                                       " entries, got " + str(v.size()));
  if (!v.allFinite()) throw Error(ErrorCode::kNotFinite, std::string(name) + " has NaN or Inf entries");
}

// Rows are a few doubles: an inline vector copy, not a call to memmove (which was a
// quarter of the loop's time).
void copy_row(const double* src, long n, double* dst) {
  Eigen::Map<Vec>(dst, n) = Eigen::Map<const Vec>(src, n);
}

// A row of a recorded trajectory. Long runs (stream = true) write it with non-temporal
// stores on x86-64: their trajectories are far larger than the caches and the loop does
// not read them again, and an ordinary store first reads the line it writes (measured: 10 %
// of a 200 000-step run). Short runs keep ordinary stores, so that their results stay in
// the cache for whoever reads them next.
void record_row(const double* src, long n, double* dst, bool stream) {
#if defined(__x86_64__)  // GCC/Clang name; other compilers take the ordinary stores
  if (stream) {
    for (long i = 0; i < n; ++i) {
      long long bits;
      std::memcpy(&bits, src + i, sizeof bits);
      _mm_stream_si64(reinterpret_cast<long long*>(dst + i), bits);
    }
    return;
  }
#endif
  (void)stream;
  copy_row(src, n, dst);
}

// Non-temporal stores are weakly ordered: fence them before the results are handed on.
void fence_records() {
#if defined(__x86_64__)
  _mm_sfence();
#endif
}

constexpr double kStreamBytes = 8.0 * 1024 * 1024;  // "far larger than the caches" above

}  // namespace

void check_simulation(const PlantModel& model, const Mat& V, const ControllerGains& g,
                      const SimInputs& in) {
  g.validate();
  const long n = model.n(), m = model.m(), nd = model.nd(), p = model.p(), r = model.r();
  auto same = [](long a, long b, const std::string& what) {
    if (a != b)
      throw Error(ErrorCode::kShape, what + ": the plant model has " + str(a) +
                                         ", the controller " + str(b));
  };
  if (n < 1) throw Error(ErrorCode::kShape, "the plant model must have at least one state");
  same(m, g.m(), "inputs m");
  same(p, g.p(), "measurements p");
  same(r, g.r(), "tracking outputs r");
  same(nd, g.nd, "disturbances nd");
  if (V.rows() != p)
    throw Error(ErrorCode::kShape, "V must have p = " + str(p) + " rows, got " + str(V.rows()));
  if (!all_finite(V)) throw Error(ErrorCode::kNotFinite, "V has NaN or Inf entries");
  const long nv = V.cols();
  if (in.r.rows < 1)
    throw Error(ErrorCode::kShape, "r must have N+1 >= 1 rows (r_0..r_N), got " + str(in.r.rows) +
                                       " (N = " + str(in.r.rows - 1) + ")");
  const long N = in.N();
  check_series(in.r, "r", N + 1, r, false);
  check_series(in.d, "d", N, nd, true);
  check_series(in.w, "w", N, nd, true);
  check_series(in.v, "v", N, nv, true);
  if (in.w_noise.active() && in.w_noise.dim != nd)
    throw Error(ErrorCode::kShape, "w noise must have dimension nd = " + str(nd) + ", got " +
                                       str(in.w_noise.dim));
  if (in.v_noise.active() && in.v_noise.dim != nv)
    throw Error(ErrorCode::kShape, "v noise must have dimension nv = " + str(nv) + ", got " +
                                       str(in.v_noise.dim));
  if (in.w_noise.kind == Noise::Kind::kGaussian &&
      (in.w_noise.factor.rows() != nd || in.w_noise.factor.cols() != nd))
    throw Error(ErrorCode::kShape, "w noise factor must be nd x nd");
  if (in.v_noise.kind == Noise::Kind::kGaussian &&
      (in.v_noise.factor.rows() != nv || in.v_noise.factor.cols() != nv))
    throw Error(ErrorCode::kShape, "v noise factor must be nv x nv");
  if (in.w_noise.kind == Noise::Kind::kUniform && in.w_noise.bound.size() != nd)
    throw Error(ErrorCode::kShape, "w noise bound must have nd entries");
  if (in.v_noise.kind == Noise::Kind::kUniform && in.v_noise.bound.size() != nv)
    throw Error(ErrorCode::kShape, "v noise bound must have nv entries");
  in.d_frame.validate(n, nd);
  check_vec(in.x0, "x0", n);
  check_vec(in.z0, "xhat0", g.na());
}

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

    double* refs = ctrl_.references();
    copy_row(in.r.row(k + 1), r, refs);
    copy_row(in.r.row(k), r, refs + r);
    ctrl_.step_in_place();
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

SimResult simulate(const Plant& plant, const ControllerGains& gains, const SimInputs& in,
                   std::uint64_t seed, const PlantModel* model, bool record_signals) {
  plant.validate();
  LinearPlant linear(plant);
  const PlantModel& pm = model ? *model : static_cast<const PlantModel&>(linear);
  check_simulation(pm, plant.V, gains, in);
  const long N = in.N();
  SimResult res;
  res.x.resize(N + 1, pm.n());
  res.yr.resize(N + 1, pm.r());
  res.e.resize(N + 1, pm.r());
  res.z.resize(N, gains.na());
  res.u.resize(N, pm.m());
  SimRecord rec{res.x.data(), res.z.data(), res.u.data(), res.yr.data(), res.e.data()};
  if (record_signals) {
    res.y.resize(N, pm.p());
    res.d.resize(N, pm.nd());
    res.w.resize(N, pm.nd());
    res.v.resize(N, plant.nv());
    rec.y = res.y.data();
    rec.d = res.d.data();
    rec.w = res.w.data();
    rec.v = res.v.data();
  }
  ClosedLoop loop(pm, plant.V, gains);
  loop.run(in, seed, rec, nullptr);
  return res;
}

void simulate_into(const Plant& plant, const ControllerGains& gains, const SimInputs& in,
                   std::uint64_t seed, const PlantModel* model, Eigen::Ref<RowMat> x,
                   Eigen::Ref<RowMat> z, Eigen::Ref<RowMat> u, Eigen::Ref<RowMat> yr,
                   Eigen::Ref<RowMat> e) {
  plant.validate();
  LinearPlant linear(plant);
  const PlantModel& pm = model ? *model : static_cast<const PlantModel&>(linear);
  check_simulation(pm, plant.V, gains, in);
  const long N = in.N();
  auto need = [](const Eigen::Ref<RowMat>& b, const char* name, long rows, long cols) {
    if (b.rows() != rows || b.cols() != cols)
      throw Error(ErrorCode::kShape, std::string(name) + " must be " + std::to_string(rows) +
                                         " x " + std::to_string(cols) + ", got " +
                                         std::to_string(b.rows()) + " x " + std::to_string(b.cols()));
  };
  need(x, "out.x", N + 1, pm.n());
  need(z, "out.z", N, gains.na());
  need(u, "out.u", N, pm.m());
  need(yr, "out.yr", N + 1, pm.r());
  need(e, "out.e", N + 1, pm.r());
  SimRecord rec{x.data(), z.data(), u.data(), yr.data(), e.data()};
  ClosedLoop loop(pm, plant.V, gains);
  loop.run(in, seed, rec, nullptr);
}

}  // namespace mt
