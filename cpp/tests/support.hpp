// Helpers shared by the C++ unit tests: random matrices and plants, a 1 x 1 matrix, and the
// message of the mt::Error a call throws.
#pragma once

#include <random>
#include <string>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/linalg.hpp"
#include "minimax_track/models/plant.hpp"

namespace mt_test {

inline mt::Mat scalar(double v) { return mt::Mat::Constant(1, 1, v); }

/// r x c standard normal entries, drawn row by row.
inline mt::Mat gaussian(long r, long c, std::mt19937& gen) {
  std::normal_distribution<double> nd;
  mt::Mat M(r, c);
  for (long i = 0; i < r; ++i)
    for (long j = 0; j < c; ++j) M(i, j) = nd(gen);
  return M;
}

/// A Gaussian n x n matrix scaled to spectral radius `radius`.
inline mt::Mat random_stable(long n, std::mt19937& gen, double radius) {
  const mt::Mat A = gaussian(n, n, gen);
  return A * (radius / mt::spectral_radius(A));
}

/// A plant with the given A and uniform random (Eigen's Mat::Random, so seeded by std::srand)
/// B (n x m), G (n x nd), Cr (r x n), C (p x n), H (p x nd), drawn in that order, and
/// V = the first nv columns of the p x p identity.
inline mt::Plant plant_with_random_maps(const mt::Mat& A, long m, long nd, long r, long p,
                                        long nv) {
  const long n = A.rows();
  mt::Plant plant;
  plant.A = A;
  plant.B = mt::Mat::Random(n, m);
  plant.G = mt::Mat::Random(n, nd);
  plant.Cr = mt::Mat::Random(r, n);
  plant.C = mt::Mat::Random(p, n);
  plant.H = mt::Mat::Random(p, nd);
  plant.V = mt::Mat::Identity(p, nv);
  return plant;
}

/// The message of the mt::Error that f() throws (its code into *code), or "" if none.
template <class F>
std::string error_of(F f, mt::ErrorCode* code = nullptr) {
  try {
    f();
  } catch (const mt::Error& e) {
    if (code) *code = e.code();
    return e.what();
  }
  return "";
}

}  // namespace mt_test
