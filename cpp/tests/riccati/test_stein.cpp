// The real-Schur Stein solver: S'WS - W = C and S W S' - W = C solved to rounding on the
// quasi-triangular form's 1 x 1 and 2 x 2 blocks in every combination, and its eigenvalues.
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include "check.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/riccati/stein.hpp"

using mt::Mat;

namespace {

// Residual of each equation relative to the sizes of its terms (the solver is backward
// stable in that sense; the slack of 1e-12 covers n = 150 terms and cond(U) ~ 1 twice).
double rel_solve(const Mat& S, const Mat& W, const Mat& C) {
  return (S.transpose() * W * S - W - C).norm() / ((S.transpose() * W * S).norm() + W.norm() + C.norm());
}
double rel_adjoint(const Mat& S, const Mat& Z, const Mat& C) {
  return (S * Z * S.transpose() - Z - C).norm() / ((S * Z * S.transpose()).norm() + Z.norm() + C.norm());
}

Mat random_matrix(long n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g;
  Mat M(n, n);
  for (long j = 0; j < n; ++j)
    for (long i = 0; i < n; ++i) M(i, j) = g(gen);
  return M;
}

// Sorted by real part then imaginary part, to compare spectra.
Eigen::VectorXcd sorted(Eigen::VectorXcd v) {
  std::sort(v.data(), v.data() + v.size(), [](std::complex<double> a, std::complex<double> b) {
    return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
  });
  return v;
}

template <class F>
bool throws_code(F f, mt::ErrorCode code) {
  try {
    f();
  } catch (const mt::Error& e) {
    return e.code() == code;
  }
  return false;
}

void check_case(const Mat& S, unsigned seed) {
  const long n = S.rows();
  const mt::SteinSolver stein(S);
  CHECK(stein.solvable());
  Mat C = random_matrix(n, seed + 1);
  const Mat W = stein.solve(C), Z = stein.solve_adjoint(C);
  CHECK(rel_solve(S, W, C) < 1e-12);
  CHECK(rel_adjoint(S, Z, C) < 1e-12);
  // A symmetric right-hand side has a symmetric solution (to rounding).
  const Mat Cs = C + C.transpose();
  const Mat Ws = stein.solve(Cs);
  CHECK((Ws - Ws.transpose()).norm() <= 1e-12 * Ws.norm());
  // The symmetric solves (lower blocks solved, the rest mirrored): exactly symmetric,
  // backward stable like the general ones, and the same solution to the operator's
  // conditioning (1e-10: these operators' condition numbers are below 1e3, times rounding).
  const Mat Wy = stein.solve_symmetric(Cs), Zy = stein.to_original(stein.solve_adjoint_symmetric_schur(stein.to_schur(Cs)));
  CHECK(rel_solve(S, Wy, Cs) < 1e-12);
  CHECK(rel_adjoint(S, Zy, Cs) < 1e-12);
  CHECK((Wy - Ws).norm() <= 1e-10 * Ws.norm());
  CHECK((Zy - stein.solve_adjoint(Cs)).norm() <= 1e-10 * Zy.norm());
  // Only the lower triangle is read: garbage above it changes no bit.
  const Mat Cgs = stein.to_schur(Cs), Cgg = [&] {
    Mat M = Cgs;
    M.triangularView<Eigen::StrictlyUpper>() = random_matrix(n, seed + 3);
    return M;
  }();
  CHECK(stein.solve_symmetric_schur(Cgs) == stein.solve_symmetric_schur(Cgg));
  CHECK(stein.solve_adjoint_symmetric_schur(Cgs) == stein.solve_adjoint_symmetric_schur(Cgg));
  {
    const Mat Ys = stein.solve_symmetric_schur(Cgs), Zs = stein.solve_adjoint_symmetric_schur(Cgs);
    CHECK(Ys == Ys.transpose());
    CHECK(Zs == Zs.transpose());
  }
  // T alone (SteinBasis::kSchurOnly): the same T, so the same Schur-basis solves to the bit;
  // the solves that need U refuse.
  const mt::SteinSolver bare(S, false, mt::SteinBasis::kSchurOnly);
  CHECK(!bare.has_schur_vectors() && stein.has_schur_vectors());
  CHECK(bare.eigenvalues() == stein.eigenvalues());
  CHECK(bare.solve_symmetric_schur(Cgs) == stein.solve_symmetric_schur(Cgs));
  CHECK(bare.solve_schur(Cgs) == stein.solve_schur(Cgs));
  CHECK(throws_code([&] { bare.solve(C); }, mt::ErrorCode::kInvalidOption));
  CHECK(throws_code([&] { bare.to_original(C); }, mt::ErrorCode::kInvalidOption));
  CHECK(throws_code([&] { bare.schur_vectors(); }, mt::ErrorCode::kInvalidOption));
  // The spectrum, against Eigen's eigensolver (well-separated random eigenvalues; 1e-10
  // is far above their rounding and far below their spacing).
  const Eigen::VectorXcd a = sorted(stein.eigenvalues());
  const Eigen::VectorXcd b = sorted(mt::eigenvalues(S, "S"));
  CHECK((a - b).norm() <= 1e-10 * std::max(1.0, b.norm()));
}

}  // namespace

MT_TEST_MAIN {
  // Random non-normal matrices (complex pairs and real eigenvalues mixed), scaled stable.
  // Above 32 rows the solve splits in halves coupled by products (33: one split; 150: three
  // levels, and pairs factored per use).
  for (long n : {1L, 2L, 3L, 7L, 20L, 32L, 33L, 60L, 150L}) {
    Mat S = random_matrix(n, unsigned(n));
    const double rho = mt::eigenvalues(S, "S").cwiseAbs().maxCoeff();
    S *= 0.9 / rho;
    check_case(S, unsigned(n));
  }
  // 70 real eigenvalues: more diagonal blocks than the solver keeps factors for (its pairs are
  // then factored per use, the same arithmetic).
  {
    const long n = 70;
    Mat D = random_matrix(n, 21).triangularView<Eigen::StrictlyUpper>();
    D *= 0.3 / std::sqrt(double(n));
    for (long i = 0; i < n; ++i) D(i, i) = -0.9 + 1.8 * double(i) / double(n - 1);
    const Mat Qo = mt::svd(random_matrix(n, 22), Eigen::ComputeFullU).U;
    check_case(Qo * D * Qo.transpose(), 22);
  }
  // Only 2 x 2 blocks: rotations scaled by 0.8 and 0.95, mixed by an orthogonal similarity.
  {
    Mat D = Mat::Zero(4, 4);
    D.block(0, 0, 2, 2) << 0.0, 0.8, -0.8, 0.0;
    D.block(2, 2, 2, 2) << 0.95 * std::cos(0.3), 0.95 * std::sin(0.3), -0.95 * std::sin(0.3), 0.95 * std::cos(0.3);
    D(0, 3) = 2.0;
    const Mat Qo = mt::svd(random_matrix(4, 9), Eigen::ComputeFullU).U;  // orthogonal
    check_case(Qo * D * Qo.transpose(), 9);
  }
  // Only 2 x 2 blocks and above 32 rows: every split falls between two pairs.
  {
    const long pairs = 24, n = 2 * pairs;
    Mat D = random_matrix(n, 31).triangularView<Eigen::StrictlyUpper>();
    D *= 0.2 / std::sqrt(double(n));
    for (long k = 0; k < pairs; ++k) {
      const double r = 0.3 + 0.65 * double(k) / double(pairs - 1), a = 0.1 + 0.1 * double(k);
      D.block(2 * k, 2 * k, 2, 2) << r * std::cos(a), r * std::sin(a), -r * std::sin(a), r * std::cos(a);
    }
    const Mat Qo = mt::svd(random_matrix(n, 32), Eigen::ComputeFullU).U;
    check_case(Qo * D * Qo.transpose(), 32);
  }
  // A pair of complex eigenvalues with conj(l_i) l_j = 1 is singular: refused, or flagged.
  {
    Mat R(2, 2);
    R << std::cos(0.4), std::sin(0.4), -std::sin(0.4), std::cos(0.4);
    bool threw = false;
    try {
      mt::SteinSolver s(R);
    } catch (const std::exception&) {
      threw = true;
    }
    CHECK(threw);
    CHECK(!mt::SteinSolver(R, true).solvable());
  }
  return mt_test::report();
}
