#include "minimax_track/sim/controller.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

void ControllerGains::validate() const {
  if (n < 1) throw Error(ErrorCode::kShape, "controller needs n >= 1 states, got " + std::to_string(n));
  if (nd < 0) throw Error(ErrorCode::kShape, "controller needs nd >= 0, got " + std::to_string(nd));
  const long a = na();
  check_shape(Aa, "Aa", a, a);
  check_shape(Ba, "Ba", a, -1);
  check_shape(Ca, "Ca", -1, a);
  const long mm = Ba.cols(), pp = Ca.rows();
  if (mm < 1) throw Error(ErrorCode::kShape, "Ba must have at least one column (inputs)");
  if (pp < 1) throw Error(ErrorCode::kShape, "Ca must have at least one row (measurements)");
  check_shape(L, "L", a, pp);
  check_shape(Kx, "Kx", mm, n);
  check_shape(Kr, "Kr", mm, -1);
  if (Kr.cols() < 1) throw Error(ErrorCode::kShape, "Kr must have at least one column (tracking outputs)");
  check_shape(KS2, "KS2", mm, Kr.cols());
  check_shape(Kd, "Kd", mm, nd);
  const long rr = Kr.cols();
  if (Kp.cols() == 0) {
    if (Ka.size() || Kb.size())
      throw Error(ErrorCode::kShape, "Ka and Kb are the tail gains of a preview window: "
                                     "give them with Kp (m x (Np r), Np >= 1), or neither");
  } else {
    check_shape(Kp, "Kp", mm, -1);
    if (Kp.cols() % rr)
      throw Error(ErrorCode::kShape, "Kp must be m x (Np r) with r = " + std::to_string(rr) +
                                         ", got " + std::to_string(Kp.rows()) + " x " +
                                         std::to_string(Kp.cols()));
    check_shape(Ka, "Ka", mm, rr);
    check_shape(Kb, "Kb", mm, rr);
  }
  const char* names[] = {"Aa", "Ba", "Ca", "L", "Kx", "KS2", "Kr", "Kd", "Kp", "Ka", "Kb"};
  const Mat* mats[] = {&Aa, &Ba, &Ca, &L, &Kx, &KS2, &Kr, &Kd, &Kp, &Ka, &Kb};
  for (int i = 0; i < 11; ++i) check_finite(*mats[i], names[i]);
}

ControllerGains make_controller_gains(const Plant& plant, const Mat& Kx, const Mat& KS2,
                                      const Mat& Kr, const Mat& Kd, const Mat& L,
                                      const Mat& Kp, const Mat& Ka, const Mat& Kb) {
  plant.validate();
  const long n = plant.n(), nd = plant.nd(), m = plant.m(), p = plant.p(), r = plant.r();
  // Check against the plant first so that the message names the design matrix.
  check_shape(Kx, "Kx", m, n);
  check_shape(KS2, "KS2", m, r);
  check_shape(Kr, "Kr", m, r);
  check_shape(Kd, "Kd", m, nd);
  check_shape(L, "L", n + nd, p);
  if (Kp.cols() > 0) {
    check_shape(Kp, "Kp", m, -1);
    check_shape(Ka, "Ka", m, r);
    check_shape(Kb, "Kb", m, r);
  }
  ControllerGains g;
  g.n = n;
  g.nd = nd;
  g.Aa = Mat::Zero(n + nd, n + nd);
  g.Aa.topLeftCorner(n, n) = plant.A;
  g.Aa.topRightCorner(n, nd) = plant.G;
  g.Aa.bottomRightCorner(nd, nd).setIdentity();
  g.Ba = Mat::Zero(n + nd, m);
  g.Ba.topRows(n) = plant.B;
  g.Ca.resize(p, n + nd);
  g.Ca << plant.C, plant.H;
  g.L = L;
  g.Kx = Kx;
  g.KS2 = KS2;
  g.Kr = Kr;
  g.Kd = Kd;
  g.Kp = Kp;
  g.Ka = Ka;
  g.Kb = Kb;
  g.validate();
  return g;
}

Mat preview_window_gains(const ControllerGains& g) {
  const long Np = g.preview(), r = g.r(), m = g.m();
  if (Np < 1) throw Error(ErrorCode::kInvalidOption, "preview_window_gains needs Np >= 1");
  // sum_j Kp_j (w_j - w_0) + Ka (w_Np - w_0) + Kb (w_Np - w_{Np-1}) + Kr w_0, w_i = r_{k+1+i}
  Mat Kw = Mat::Zero(m, (Np + 1) * r);
  auto block = [&](long i) { return Kw.middleCols(i * r, r); };
  block(0) = g.Kr - g.Ka;
  for (long j = 1; j <= Np; ++j) {
    block(j) += g.Kp.middleCols((j - 1) * r, r);
    block(0) -= g.Kp.middleCols((j - 1) * r, r);
  }
  block(Np) += g.Ka + g.Kb;
  block(Np - 1) -= g.Kb;
  return Kw;
}

Controller::Controller(ControllerGains gains) : g_(std::move(gains)) {
  g_.validate();
  const long a = g_.na(), m = g_.m(), p = g_.p(), r = g_.r(), n = g_.n, nd = g_.nd;
  Mat Mz(a, a + p);
  Mz.leftCols(a) = Mat::Identity(a, a) - g_.L * g_.Ca;
  Mz.rightCols(p) = g_.L;
  Mat Ku(m, 2 * r + a);
  Ku.leftCols(r) = g_.Kr - g_.KS2;
  Ku.middleCols(r, r) = g_.KS2;
  Ku.middleCols(2 * r, n) = -g_.Kx;
  Ku.rightCols(nd) = g_.Kd;
  Mat Mp(a, a + m);
  Mp << g_.Aa, g_.Ba;
  Mz_ = PackedMatrix(Mz);
  Ku_ = PackedMatrix(Ku);
  Mp_ = PackedMatrix(Mp);
  s1_ = Vec::Zero(a + p);
  s2_ = Vec::Zero(2 * r + a + m);
  np_ = g_.preview();
  if (np_) {
    Mat Kz(m, a);
    Kz << -g_.Kx, g_.Kd;
    Kz_ = PackedMatrix(Kz);
    Kw_ = WideMatrix(preview_window_gains(g_));
    ring_ = Vec::Zero(2 * (np_ + 1) * r + 8);
    ring0_ = aligned_offset(ring_.data());
    ff_ = Vec::Zero(m);
  }
}

void Controller::reset() {
  s1_.setZero();
  s2_.setZero();
  ring_.setZero();
  head_ = 0;
}

void Controller::reset(const Vec& zp) {
  if (zp.size() != g_.na())
    throw Error(ErrorCode::kShape, "controller state must have n + nd = " + std::to_string(g_.na()) +
                                       " entries, got " + std::to_string(zp.size()));
  if (!zp.allFinite()) throw Error(ErrorCode::kNotFinite, "controller state has NaN or Inf entries");
  s1_.head(g_.na()) = zp;
  s2_.setZero();
  ring_.setZero();
  head_ = 0;
}

void Controller::need_preview(const char* what) const {
  if (!np_)
    throw Error(ErrorCode::kInvalidOption, std::string(what) + " needs a controller with preview "
                "(Np >= 1); without preview use step(y, r_k, r_{k+1})");
}

void Controller::prime(const double* refs, long rows, long cols) {
  need_preview("prime");
  const long r = g_.r(), W = np_ + 1;
  if (rows != np_ || cols != r)
    throw Error(ErrorCode::kShape, "prime takes the Np = " + std::to_string(np_) +
                                       " references r_{k+1}..r_{k+Np} as " + std::to_string(np_) +
                                       " x " + std::to_string(r) + ", got " + std::to_string(rows) +
                                       " x " + std::to_string(cols));
  // Head 0, rows 1..Np: the step's push writes r_{k+1+Np} into slot 0 and moves the head
  // to 1, so the window becomes [refs; r_{k+1+Np}].
  ring_.setZero();
  head_ = 0;
  double* ring = ring_.data() + ring0_;
  for (long i = 0; i < np_; ++i)
    for (long c = 0; c < r; ++c) ring[(i + 1) * r + c] = ring[(i + 1 + W) * r + c] = refs[i * r + c];
}

void Controller::step_window(const Vec& y, const double* window, long rows, long cols, Vec& ut) {
  need_preview("step_window");
  const long r = g_.r(), W = np_ + 1;
  if (rows != W || cols != r)
    throw Error(ErrorCode::kShape, "the window r_{k+1}..r_{k+1+Np} must be " + std::to_string(W) +
                                       " x " + std::to_string(r) + " (Np = " + std::to_string(np_) +
                                       "), got " + std::to_string(rows) + " x " + std::to_string(cols));
  if (y.size() != g_.p())
    throw Error(ErrorCode::kShape, "y must have " + std::to_string(g_.p()) + " entries, got " +
                                       std::to_string(y.size()));
  if (ut.size() != g_.m())
    throw Error(ErrorCode::kShape, "ut must have " + std::to_string(g_.m()) + " entries, got " +
                                       std::to_string(ut.size()));
  head_ = 0;
  double* ring = ring_.data() + ring0_;
  for (long i = 0; i < W * r; ++i) ring[i] = ring[i + W * r] = window[i];
  Eigen::Map<Vec>(measurement(), g_.p()) = y;
  step_preview(false);
  ut = Eigen::Map<const Vec>(input(), g_.m());
}

void Controller::step_ahead(const Vec& y, const Vec& r_newest, Vec& ut) {
  need_preview("step_ahead");
  auto need = [](const Vec& v, long size, const char* name) {
    if (v.size() != size)
      throw Error(ErrorCode::kShape, std::string(name) + " must have " + std::to_string(size) +
                                         " entries, got " + std::to_string(v.size()));
  };
  need(y, g_.p(), "y");
  need(r_newest, g_.r(), "r_newest");
  need(ut, g_.m(), "ut");
  Eigen::Map<Vec>(measurement(), g_.p()) = y;
  Eigen::Map<Vec>(references(), g_.r()) = r_newest;
  step_preview(true);
  ut = Eigen::Map<const Vec>(input(), g_.m());
}

void Controller::step(const Vec& y, const Vec& r_k, const Vec& r_next, Vec& ut) {
  if (np_)
    throw Error(ErrorCode::kInvalidOption,
                "this controller previews Np = " + std::to_string(np_) +
                    " steps: use step_ahead(y, r_{k+1+Np}) or step_window(y, r_{k+1..k+1+Np})");
  auto need = [](const Vec& v, long size, const char* name) {
    if (v.size() != size)
      throw Error(ErrorCode::kShape, std::string(name) + " must have " + std::to_string(size) +
                                         " entries, got " + std::to_string(v.size()));
  };
  need(y, g_.p(), "y");
  need(r_k, g_.r(), "r_k");
  need(r_next, g_.r(), "r_next");
  need(ut, g_.m(), "ut");
  step_unchecked(y, r_k, r_next, ut);
}

void Controller::step_unchecked(const Vec& y, const Vec& r_k, const Vec& r_next, Vec& ut) {
  const long r = g_.r();
  Eigen::Map<Vec>(measurement(), g_.p()) = y;
  s2_.head(r) = r_next;
  s2_.segment(r, r) = r_k;
  step_in_place();
  ut = Eigen::Map<const Vec>(input(), g_.m());
}

namespace {

// Lanes are stepped in groups of this many (pointer arrays on the stack).
constexpr int kLaneGroup = 8;

// out_of(l) = M in_of(l) for the controllers c[0 .. lanes), in groups.
template <class In, class Out>
void lanes_product(const PackedMatrix& M, int lanes, In in_of, Out out_of) {
  if (lanes == 1) return M.apply(in_of(0), out_of(0));  // a single run: no pointer arrays
  for (int l0 = 0; l0 < lanes; l0 += kLaneGroup) {
    const int count = std::min(kLaneGroup, lanes - l0);
    const double* in[kLaneGroup];
    double* out[kLaneGroup];
    for (int l = 0; l < count; ++l) in[l] = in_of(l0 + l), out[l] = out_of(l0 + l);
    M.apply_lanes(in, out, count);
  }
}

}  // namespace

void Controller::step_in_place_lanes(Controller* const* c, int lanes) {
  if (lanes < 1) return;
  if (!c[0]->np_) return plain_lanes(c, lanes);
  const double* ff[kLaneGroup];
  for (int l0 = 0; l0 < lanes; l0 += kLaneGroup) {
    const int count = std::min(kLaneGroup, lanes - l0);
    for (int l = 0; l < count; ++l) {
      c[l0 + l]->preview_feedforward(true);
      ff[l] = c[l0 + l]->ff_.data();
    }
    finish_lanes(c + l0, count, ff);
  }
}

void Controller::plain_lanes(Controller* const* c, int lanes) {
  const Controller& g = *c[0];
  const long a = g.g_.na(), r = g.g_.r();
  // s1 = [zp; y], s2 = [r_{k+1}; r_k; z; ut] (see the header)
  auto s1 = [&](int l) { return c[l]->s1_.data(); };
  auto s2 = [&](int l) { return c[l]->s2_.data(); };
  auto z = [&](int l) { return c[l]->s2_.data() + 2 * r; };
  auto ut = [&](int l) { return c[l]->s2_.data() + 2 * r + a; };
  lanes_product(g.Mz_, lanes, s1, z);   // measurement update
  lanes_product(g.Ku_, lanes, s2, ut);  // law (17)
  lanes_product(g.Mp_, lanes, z, s1);   // time update with the real model (ERRATA E8)
}

void Controller::preview_feedforward(bool push) {
  const long r = g_.r(), W = np_ + 1;
  if (push) {  // r_{k+1+Np} replaces the oldest row r_k, in both copies
    const long slot = head_;
    head_ = head_ + 1 == W ? 0 : head_ + 1;
    const double* in = s2_.data();
    double* lo = ring_.data() + ring0_ + slot * r;
    double* hi = lo + W * r;
    for (long c = 0; c < r; ++c) lo[c] = hi[c] = in[c];
  }
  Kw_.apply(window(), ff_.data());         // Kr r_{k+1} + the previewed feedforward
}

void Controller::step_preview(bool push) {
  preview_feedforward(push);
  const double* ff = ff_.data();
  Controller* self = this;
  finish_lanes(&self, 1, &ff);
}

void Controller::finish_lanes(Controller* const* c, int lanes, const double* const* ff) {
  const Controller& g = *c[0];
  const long a = g.g_.na(), r = g.g_.r(), m = g.g_.m();
  auto s1 = [&](int l) { return c[l]->s1_.data(); };
  auto z = [&](int l) { return c[l]->s2_.data() + 2 * r; };
  auto ut = [&](int l) { return c[l]->s2_.data() + 2 * r + a; };
  lanes_product(g.Mz_, lanes, s1, z);   // measurement update
  lanes_product(g.Kz_, lanes, z, ut);   // -Kx xhat + Kd dhat
  for (int l = 0; l < lanes; ++l) {
    double* u = ut(l);
    for (long i = 0; i < m; ++i) u[i] += ff[l][i];
  }
  lanes_product(g.Mp_, lanes, z, s1);   // time update with the real model (ERRATA E8)
}

void Controller::window_feedforward(const double* refs, long count, double* ff) const {
  const long r = g_.r(), m = g_.m();
  for (long j = 0; j < count; ++j) Kw_.apply(refs + j * r, ff + j * m);
}

}  // namespace mt
