#include "minimax_track/sim/check_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "minimax_track/linalg/error.hpp"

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
  if (in.preview < 0)
    throw Error(ErrorCode::kInvalidOption, "preview rows of r must be >= 0, got " + str(in.preview));
  if (g.preview() > in.preview)
    throw Error(ErrorCode::kShape, "the controller previews Np = " + str(g.preview()) +
                                       " steps: r must run Np = " + str(g.preview()) +
                                       " rows past r_N, it runs " + str(in.preview));
  if (in.r.rows < 1)
    throw Error(ErrorCode::kShape, "r must have N+1 >= 1 rows (r_0..r_N), got " + str(in.r.rows) +
                                       " (N = " + str(in.r.rows - 1) + ")");
  if (in.r.rows < 1 + in.preview)
    throw Error(ErrorCode::kShape, "r must have N+1+preview >= " + str(1 + in.preview) +
                                       " rows (r_0..r_N and " + str(in.preview) +
                                       " for the preview window), got " + str(in.r.rows));
  const long N = in.N();
  check_series(in.r, "r", N + 1 + in.preview, r, false);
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

}  // namespace mt
