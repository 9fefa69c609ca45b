#include "minimax_track/sim/noise.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/validate.hpp"

namespace mt {

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t mix = stream;
  std::uint64_t x = seed ^ splitmix64(mix);
  for (auto& s : s_) s = splitmix64(x);
}

namespace {
// One xoshiro256** step, inlined into the normal draws (out of line, the call was a third of
// a draw's instructions).
__attribute__((always_inline)) inline std::uint64_t xoshiro_next(std::uint64_t (&s)[4]) {
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}
}  // namespace

std::uint64_t Rng::next() { return xoshiro_next(s_); }

double Rng::uniform() { return double(next() >> 11) * 0x1.0p-53; }

namespace {
// Ziggurat tables of Doornik's ZIGNOR (128 blocks; "An improved ziggurat method to generate
// normal random samples", 2005): X[i] the block edges, ratio[i] = X[i+1] / X[i].
constexpr int kZigBlocks = 128;
constexpr double kZigR = 3.442619855899;
constexpr double kZigV = 9.91256303526217e-3;
struct ZigTables {
  double X[kZigBlocks + 1];
  double ratio[kZigBlocks];
  ZigTables() {
    double f = std::exp(-0.5 * kZigR * kZigR);
    X[0] = kZigV / f;
    X[1] = kZigR;
    X[kZigBlocks] = 0.0;
    for (int i = 2; i < kZigBlocks; ++i) {
      X[i] = std::sqrt(-2.0 * std::log(kZigV / X[i - 1] + f));
      f = std::exp(-0.5 * X[i] * X[i]);
    }
    for (int i = 0; i < kZigBlocks; ++i) ratio[i] = X[i + 1] / X[i];
  }
};
const ZigTables& zig() {
  static const ZigTables tables;  // thread-safe initialisation (C++11)
  return tables;
}
}  // namespace

double Rng::normal() {
  // Ziggurat: one 64-bit draw gives the block (low 7 bits) and an independent 53-bit
  // uniform (high bits); about 99% of samples are accepted at the first test.
  const ZigTables& z = zig();
  for (;;) {
    const std::uint64_t b = xoshiro_next(s_);
    const int i = int(b & (kZigBlocks - 1));
    const double u = 2.0 * (double(b >> 11) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < z.ratio[i]) return u * z.X[i];
    if (i == 0) {  // the base block: sample the tail beyond R (Marsaglia)
      double x, y;
      do {
        x = std::log(1.0 - uniform()) / kZigR;  // 1 - uniform() is in (0, 1]
        y = std::log(1.0 - uniform());
      } while (-2.0 * y < x * x);
      return u < 0 ? x - kZigR : kZigR - x;
    }
    const double x = u * z.X[i];
    const double f0 = std::exp(-0.5 * (z.X[i] * z.X[i] - x * x));
    const double f1 = std::exp(-0.5 * (z.X[i + 1] * z.X[i + 1] - x * x));
    if (f1 + uniform() * (f0 - f1) < 1.0) return x;
  }
}

std::uint64_t realisation_seed(std::uint64_t seed, std::uint64_t i) {
  std::uint64_t x = seed;
  const std::uint64_t a = splitmix64(x);
  std::uint64_t y = a ^ (i * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  return splitmix64(y);
}

Noise Noise::gaussian(const Mat& covariance) {
  check_psd(covariance, "noise covariance");
  Noise nz;
  nz.kind = Kind::kGaussian;
  nz.dim = covariance.rows();
  const SymmetricEigen es =
      symmetric_eigen(0.5 * (covariance + covariance.transpose()), true, "noise covariance");
  nz.factor = es.vectors * es.values.cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::vector<long> column(nz.dim, -1);
  for (long i = 0; i < nz.dim; ++i)
    for (long j = 0; j < nz.dim; ++j) {
      if (nz.factor(i, j) == 0.0) continue;  // exactly: every other term is then a zero
      if (column[i] >= 0) return nz;         // two in this row: the dense product
      column[i] = j;
    }
  nz.column = std::move(column);
  return nz;
}

Noise Noise::uniform(const Vec& bound) {
  check_finite(bound, "noise bound");
  for (long i = 0; i < bound.size(); ++i)
    if (bound(i) < 0)
      throw Error(ErrorCode::kInvalidOption,
                  "noise bound " + std::to_string(i) + " must be >= 0, got " + fmt(bound(i)));
  Noise nz;
  nz.kind = Kind::kUniform;
  nz.dim = bound.size();
  nz.bound = bound;
  return nz;
}

void Noise::add_sample(Rng& rng, double* out, Vec& scratch) const {
  switch (kind) {
    case Kind::kNone:
      return;
    case Kind::kGaussian: {
      for (long i = 0; i < dim; ++i) scratch(i) = rng.normal();
      if (!column.empty()) {
        for (long i = 0; i < dim; ++i)
          if (column[i] >= 0) out[i] += factor(i, column[i]) * scratch(column[i]);
        return;
      }
      Eigen::Map<Vec> o(out, dim);
      o.noalias() += factor * scratch;
      return;
    }
    case Kind::kUniform:
      for (long i = 0; i < dim; ++i) out[i] += bound(i) * (2.0 * rng.uniform() - 1.0);
      return;
  }
}

Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Noise::samples(
    long rows, std::uint64_t seed, std::uint64_t stream) const {
  if (rows < 0)
    throw Error(ErrorCode::kInvalidOption, "rows must be >= 0, got " + std::to_string(rows));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Zero(rows, dim);
  Rng rng(seed, stream);
  Vec scratch(dim);
  for (long k = 0; k < rows; ++k) add_sample(rng, out.row(k).data(), scratch);
  return out;
}

}  // namespace mt
