// Seeded noise for simulations: a small portable generator (xoshiro256**, seeded by
// splitmix64) and noise sources drawn from it. The same seed gives the same samples on
// every run and in every thread, because nothing depends on a global state.
#pragma once

#include <cstdint>
#include <vector>

#include "minimax_track/linalg/linalg.hpp"

namespace mt {

/// xoshiro256** pseudo-random generator. Rng(seed, stream) gives independent streams for
/// the same seed (the simulator uses stream 0 for w and stream 1 for v).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0);
  std::uint64_t next();
  /// Uniform on [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal (ziggurat method).
  double normal();

 private:
  std::uint64_t s_[4];
};

/// The seed of realisation i of a Monte Carlo run with base seed `seed`: a hash, so that
/// realisations are independent of each other and of the order in which threads run them.
std::uint64_t realisation_seed(std::uint64_t seed, std::uint64_t i);

/// A noise source of dimension dim: none (zero), Gaussian with a given covariance, or
/// independent uniform components on [-bound_i, bound_i].
struct Noise {
  enum class Kind { kNone, kGaussian, kUniform };
  Kind kind = Kind::kNone;
  long dim = 0;
  Mat factor;  ///< Gaussian: dim x dim with factor factor' = covariance
  /// Gaussian, when each row of the factor has at most one nonzero (a diagonal covariance
  /// gives a diagonal factor, or a permuted one when its entries are not in ascending
  /// order): that entry's column for each row (-1: a zero row); empty otherwise. add_sample
  /// then scales one normal per entry instead of multiplying by the factor: the same numbers
  /// (the product's other terms are exact zeros) without its O(dim^2) work.
  std::vector<long> column;
  Vec bound;   ///< uniform: dim half-widths >= 0

  /// Gaussian from a symmetric positive semidefinite covariance (checked). The factor is
  /// U sqrt(Lambda) of the eigendecomposition, so singular covariances are allowed.
  static Noise gaussian(const Mat& covariance);
  /// Uniform with half-widths bound (finite, >= 0; checked).
  static Noise uniform(const Vec& bound);

  bool active() const { return kind != Kind::kNone; }
  /// Adds one sample to out (size dim, not checked). Allocates nothing: the standard
  /// normals are drawn into `scratch` (size dim, presized by the caller).
  void add_sample(Rng& rng, double* out, Vec& scratch) const;

  /// rows x dim samples of stream `stream` of `seed`, row k = sample k (the same values a
  /// simulation with that seed and stream adds). Throws kInvalidOption for rows < 0.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> samples(
      long rows, std::uint64_t seed, std::uint64_t stream) const;
};

}  // namespace mt
