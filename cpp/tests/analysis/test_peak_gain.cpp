// Decay bounds ||A^k|| <= K R^k checked on the powers themselves, and l1 gains of impulse
// responses against closed forms and brute-force sums; unit-circle modes a channel sees
// (infinite gain) and does not see (removed); bad input.
#include <cmath>
#include <random>
#include <string>

#include "check.hpp"
#include "support.hpp"
#include "minimax_track/analysis/peak_gain.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"

using mt::Mat;
using mt_test::error_of;
using mt_test::random_stable;
using mt_test::scalar;

namespace {

// sum_{k<terms} |C A^k B| + |D| by direct propagation: the reference for systems whose
// terms after `terms` are below 1e-30 of the first.
Mat brute_l1(const Mat& A, const Mat& B, const Mat& C, const Mat& D, int terms) {
  Mat G = D.cwiseAbs(), X = B;
  for (int k = 0; k < terms; ++k) {
    G += (C * X).cwiseAbs();
    X = A * X;
  }
  return G;
}

// lower <= ref <= upper (to rounding of the reference, 1e-12 relative) and the bracket is
// as narrow as asked (rtol relative to the entry).
bool brackets(const mt::PeakGain& g, const Mat& ref, double rtol) {
  const Mat slack = 1e-12 * ref.cwiseAbs() + Mat::Constant(ref.rows(), ref.cols(), 1e-300);
  return ((g.lower - slack).array() <= ref.array()).all() &&
         (ref.array() <= (g.upper + slack).array()).all() &&
         ((g.upper - g.lower).array() <= rtol * g.lower.array() + 1e-13 * ref.maxCoeff()).all();
}

// max_k ||A^k||_2 / (K R^k) over k <= kmax: at most 1 when the bound holds.
double worst_ratio(const Mat& A, const mt::DecayBound& b, int kmax) {
  Mat P = Mat::Identity(A.rows(), A.rows());
  double worst = 0.0;
  for (int k = 0; k <= kmax; ++k) {
    worst = std::max(worst, mt::singular_values(P)(0) / (b.K * std::pow(b.R, k)));
    P = A * P;
  }
  return worst;
}

}  // namespace

MT_TEST_MAIN {
  // Decay bounds on the powers: a Jordan block (transient growth), a non-normal random
  // matrix, a normal one (K = 1), at the default and at given R_sigma.
  {
    std::mt19937 gen(3);
    Mat J(2, 2);
    J << 0.9, 5.0, 0.0, 0.9;
    const Mat Q = mt::svd(mt_test::gaussian(4, 4, gen), Eigen::ComputeFullU).U;  // orthogonal
    const Mat normal = Q * Eigen::Vector4d(0.9, -0.5, 0.3, 0.0).asDiagonal() * Q.transpose();
    for (const Mat& A : {J, random_stable(6, gen, 0.9), normal}) {
      const double rho = mt::spectral_radius(A);
      const mt::DecayBound b = mt::decay_bound(A);
      CHECK(b.R > rho && b.R < 1.0 && b.K >= 1.0 && std::abs(b.radius - rho) < 1e-12);
      // ||A^k|| <= K R^k up to rounding of the powers (1e-12 relative).
      CHECK(worst_ratio(A, b, 200) <= 1.0 + 1e-12);
      for (double t : {0.1, 0.5, 0.9}) {
        const mt::DecayBound bt = mt::decay_bound(A, rho + (1.0 - rho) * t);
        CHECK(worst_ratio(A, bt, 200) <= 1.0 + 1e-12);
        // The default minimises K / (1 - R) over its grid, which contains these points.
        CHECK(b.K / (1.0 - b.R) <= bt.K / (1.0 - bt.R) * (1 + 1e-12));
      }
    }
    // Normal: W = sum_k (S')^k S^k has the eigenvalues 1 / (1 - |lambda_i / R|^2) (here
    // 1 for lambda = 0), so K = (1 - rho^2 / R^2)^(-1/2): the Stein K is not the best
    // constant (1 for a normal matrix) but it is what the certificate proves.
    CHECK(std::abs(mt::decay_bound(normal, 0.95).K - 1.0 / std::sqrt(1.0 - 0.81 / 0.9025)) < 1e-10);
    // The Jordan block's transient: ||J^k|| peaks near 19 (k ~ 9), so K must exceed it.
    CHECK(mt::decay_bound(J).K > 19.0);
  }
  // First-order system 1 / (1 - a z^-1) (D = 1, C A^k B = a^(k+1)): l1 = 1 / (1 - |a|).
  for (double a : {0.8, -0.8, 0.99, 0.0}) {
    const mt::PeakGain g = mt::peak_gain(scalar(a), scalar(1.0), scalar(a), scalar(1.0));
    const double exact = 1.0 / (1.0 - std::abs(a));
    CHECK(g.lower(0, 0) <= exact * (1 + 1e-14) && g.upper(0, 0) >= exact * (1 - 1e-14));
    CHECK(g.upper(0, 0) - g.lower(0, 0) <= 1e-9 * exact);
    CHECK(g.unbounded.empty() && g.row_upper(0) == g.upper(0, 0));
  }
  // Sign changes: a damped rotation, h(k) = 0.9^k cos(k theta); against the direct sum.
  {
    const double th = 1.0;
    Mat A(2, 2), B(2, 1), C(1, 2);
    A << 0.9 * std::cos(th), -0.9 * std::sin(th), 0.9 * std::sin(th), 0.9 * std::cos(th);
    B << 1, 0;
    C << 1, 0;
    const Mat ref = brute_l1(A, B, C, scalar(0.0), 800);  // 0.9^800 ~ 1e-37
    const mt::PeakGain g = mt::peak_gain(A, B, C, scalar(0.0));
    CHECK(brackets(g, ref, 1e-9));
    CHECK(ref(0, 0) < 1.0 / (1.0 - 0.9) - 1.0);  // the sign changes matter: below sum 0.9^k
  }
  // MIMO random systems: every entry bracketed, rows are the sums of their entries, a
  // looser tol gives a wider (still valid) bracket and fewer terms.
  {
    std::mt19937 gen(7);
    for (int trial = 0; trial < 5; ++trial) {
      const Mat A = random_stable(5, gen, 0.95), B = mt_test::gaussian(5, 3, gen), C = mt_test::gaussian(4, 5, gen),
                D = mt_test::gaussian(4, 3, gen);
      const Mat ref = brute_l1(A, B, C, D, 3000);  // 0.95^3000 ~ 1e-67
      const mt::PeakGain g = mt::peak_gain(A, B, C, D);
      CHECK(brackets(g, ref, 1e-9));
      CHECK((g.row_upper - g.upper.rowwise().sum()).norm() < 1e-12 * g.row_upper.norm());
      mt::PeakGainOptions loose;
      loose.rtol = 1e-3;
      const mt::PeakGain gl = mt::peak_gain(A, B, C, D, loose);
      CHECK(brackets(gl, ref, 1e-3) && gl.steps < g.steps);
    }
  }
  // A channel the output does not see stops at the floor (zero), not at the step cap.
  {
    Mat A(2, 2), B(2, 1), C(2, 2);
    A << 0.5, 0, 0, 0.7;
    B << 1, 0;
    C << 0, 1, 1, 0;
    mt::PeakGainOptions opt;
    opt.max_steps = 2000;
    const mt::PeakGain g = mt::peak_gain(A, B, C, Mat::Zero(2, 1), opt);
    CHECK(g.lower(0, 0) == 0.0 && g.upper(0, 0) < 1e-12 && g.steps < 200);
    CHECK(g.lower(1, 0) <= 2.0 && g.upper(1, 0) >= 2.0);
    CHECK(g.upper(1, 0) - g.lower(1, 0) <= 2e-9);
  }
  // Unit-circle and unstable modes: removed where the channel does not see them, infinite
  // (and named) where it does.
  {
    Mat A(3, 3);
    A << 1.0, 0, 0, 0, 0.5, 0, 0, 0, 1.2;
    const Mat B = Mat::Identity(3, 2), C = Mat::Identity(3, 3).topRows(2);
    const mt::PeakGain g = mt::peak_gain(A, B, C, Mat::Zero(2, 2));
    CHECK(std::isinf(g.upper(0, 0)) && std::isinf(g.row_upper(0)));
    CHECK(g.lower(1, 1) <= 2.0 && g.upper(1, 1) >= 2.0 && g.upper(1, 1) - g.lower(1, 1) <= 2e-9);
    CHECK(g.upper(0, 1) == 0.0 && g.upper(1, 0) == 0.0);
    CHECK(g.unbounded.size() == 1 && g.unbounded[0].output == 0 && g.unbounded[0].input == 0);
    CHECK(g.unbounded[0].modes.find("lambda = 1 along x0") != std::string::npos);
  }
  // A badly scaled system (states of sizes 1e-4 .. 1e4, as rotor speeds next to angles)
  // with a mode at 1 that no channel sees: the reduction balances first, so the gains are
  // those of the well-scaled system (a similarity does not change them).
  {
    std::mt19937 gen(11);
    Mat A = Mat::Zero(6, 6);
    A.topLeftCorner(5, 5) = random_stable(5, gen, 0.9);
    A(5, 5) = 1.0;  // unreached: B and the coupling leave it alone
    A.block(5, 0, 1, 5) = mt_test::gaussian(1, 5, gen);  // it sees the rest, nobody sees it
    Mat B = Mat::Zero(6, 2), C = Mat::Zero(3, 6);
    B.topRows(5) = mt_test::gaussian(5, 2, gen);
    C.leftCols(5) = mt_test::gaussian(3, 5, gen);
    const mt::PeakGain ref = mt::peak_gain(A.topLeftCorner(5, 5), B.topRows(5), C.leftCols(5),
                                           Mat::Zero(3, 2));
    mt::Vec s(6);
    s << 1e-4, 1e4, 1.0, 1e3, 1e-3, 1.0;
    const Mat As = s.cwiseInverse().asDiagonal() * A * s.asDiagonal();
    const mt::PeakGain g = mt::peak_gain(As, s.cwiseInverse().asDiagonal() * B,
                                         C * s.asDiagonal(), Mat::Zero(3, 2));
    CHECK(g.unbounded.empty());
    CHECK(((g.upper - ref.upper).array().abs() <= 1e-8 * ref.upper.array()).all());
  }
  // Unreached modes on the circle (a mode at 1 and a rotation e^{+-0.5i}) that feed the
  // stable part, so the output sees them, in dense coordinates (a random similarity): the
  // channel is the stable part's. Then the same modes reached: infinite.
  {
    std::mt19937 gen(5);
    Mat A = Mat::Zero(7, 7);
    A.topLeftCorner(4, 4) = random_stable(4, gen, 0.8);
    A.block(0, 4, 4, 3) = mt_test::gaussian(4, 3, gen);  // the outer modes drive the stable ones
    A(4, 4) = 1.0;
    A.block(5, 5, 2, 2) << std::cos(0.5), -std::sin(0.5), std::sin(0.5), std::cos(0.5);
    Mat B = Mat::Zero(7, 2), C = mt_test::gaussian(2, 7, gen);
    B.topRows(4) = mt_test::gaussian(4, 2, gen);
    const Mat T = mt_test::gaussian(7, 7, gen) + 3.0 * Mat::Identity(7, 7), Ti = T.inverse();
    const mt::PeakGain ref = mt::peak_gain(A.topLeftCorner(4, 4), B.topRows(4),
                                           C.leftCols(4), Mat::Zero(2, 2));
    const mt::PeakGain g = mt::peak_gain(Ti * A * T, Ti * B, C * T, Mat::Zero(2, 2));
    CHECK(g.unbounded.empty());
    CHECK(((g.upper - ref.upper).array().abs() <= 1e-7 * ref.upper.array()).all());
    Mat B2 = B;
    B2(4, 0) = 1.0;  // input 0 now reaches the mode at 1
    B2(6, 1) = 1.0;  // input 1 the rotation
    const mt::PeakGain g2 = mt::peak_gain(Ti * A * T, Ti * B2, C * T, Mat::Zero(2, 2));
    CHECK(g2.upper.array().isInf().all() && g2.unbounded.size() == 4);
    CHECK(g2.unbounded[0].modes.find("lambda = 1 ") != std::string::npos);
    CHECK(g2.unbounded[1].modes.find("0.877583+0.479426i") != std::string::npos);
  }
  // Bad input and options; iteration cap; decay_bound out of range.
  {
    mt::ErrorCode code{};
    error_of([&] { mt::peak_gain(scalar(NAN), scalar(1), scalar(1), scalar(0)); }, &code);
    CHECK(code == mt::ErrorCode::kNotFinite);
    error_of([&] { mt::peak_gain(scalar(0.5), Mat::Ones(2, 1), scalar(1), scalar(0)); }, &code);
    CHECK(code == mt::ErrorCode::kShape);
    mt::PeakGainOptions opt;
    opt.rtol = 0.0;
    error_of([&] { mt::peak_gain(scalar(0.5), scalar(1), scalar(1), scalar(0), opt); }, &code);
    CHECK(code == mt::ErrorCode::kInvalidOption);
    opt = {};
    opt.max_steps = 100;
    std::string msg = error_of([&] { mt::peak_gain(scalar(0.999), scalar(1), scalar(1), scalar(0), opt); }, &code);
    CHECK(code == mt::ErrorCode::kNoConvergence && msg.find("channel (0, 0)") != std::string::npos);
    msg = error_of([&] { mt::decay_bound(scalar(0.5), 0.4); }, &code);
    CHECK(code == mt::ErrorCode::kAssumption && msg.find("spectral radius of A, 0.5") != std::string::npos);
    error_of([&] { mt::decay_bound(scalar(0.5), 1.0); }, &code);
    CHECK(code == mt::ErrorCode::kInvalidOption);
    msg = error_of([&] { mt::decay_bound(scalar(1.0)); }, &code);
    CHECK(code == mt::ErrorCode::kAssumption && msg.find(">= 1") != std::string::npos);
  }
  // Degenerate sizes: no states (|D|), no inputs.
  {
    Mat D(2, 1);
    D << 3, -4;
    const mt::PeakGain g = mt::peak_gain(Mat(0, 0), Mat(0, 1), Mat(2, 0), D);
    CHECK(g.upper(0, 0) == 3.0 && g.upper(1, 0) == 4.0 && g.steps == 0);
    CHECK(mt::peak_gain(scalar(0.5), Mat(1, 0), scalar(1.0), Mat(1, 0)).row_upper(0) == 0.0);
  }
  return mt_test::report();
}
