// The PBH test of the modes an input matrix does not reach (stabilisability, detectability
// and the filter's unexcited modes all use it).
#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/modes.hpp"
#include "minimax_track/linalg/schur_reorder.hpp"

using mt::Mat;

MT_TEST_MAIN {
  // diag(2, 0.5) with B reaching only the second state: the mode 2 is unreachable, along x0.
  Mat A(2, 2), B(2, 1);
  A << 2.0, 0.0, 0.0, 0.5;
  B << 0.0, 1.0;
  auto modes = mt::unreachable_modes(A, B, 0.0);
  CHECK(modes.size() == 1);
  if (!modes.empty()) {
    CHECK(std::abs(modes[0].eigenvalue - 2.0) <= 1e-12);
    CHECK(std::abs(modes[0].direction(0) - 1.0) <= 1e-12 && modes[0].direction(1) <= 1e-12);
    CHECK(mt::describe_modes(modes, {"px", "vx"}) == "lambda = 2 along px");
  }
  // min_modulus filters: only modes with |lambda| >= it are tested.
  CHECK(mt::unreachable_modes(A, B, 2.5).empty());
  // Reaching both states: nothing unreachable.
  CHECK(mt::unreachable_modes(A, Mat::Identity(2, 2), 0.0).empty());
  // A null B reaches nothing: both modes, the pair of a rotation counted once (Im >= 0).
  Mat R(2, 2);
  R << 0.0, -1.0, 1.0, 0.0;
  auto rot = mt::unreachable_modes(R, Mat::Zero(2, 1), 0.0);
  CHECK(rot.size() == 1);
  if (!rot.empty()) CHECK(std::abs(rot[0].eigenvalue - std::complex<double>(0, 1)) <= 1e-12);
  // An empty A has no modes, on a fresh or a given (empty) Schur form.
  CHECK(mt::schur_form(Mat(0, 0)).T.size() == 0);
  CHECK(mt::unreachable_modes(Mat(0, 0), Mat(0, 1), 0.0).empty());
  CHECK(mt::unreachable_modes(Mat(0, 0), mt::transposed(mt::schur_form(Mat(0, 0))), Mat(0, 1), 0.0)
            .empty());
  // An unnamed state is called x<i> in messages.
  CHECK(mt::describe_modes(modes, {}) == "lambda = 2 along x0");
  {
    // A non-normal 6 x 6 A = S J S^-1 with a mode 1.2 (a Jordan pair at 1, a rotation, and a
    // stable mode) and B orthogonal to the left eigenvector of 1.2 only: exactly that mode is
    // unreachable, along |w| for w the left eigenvector (row of S^-1), normalised.
    Mat J = Mat::Zero(6, 6);
    J(0, 0) = 1.2;
    J(1, 1) = 1.0;
    J(1, 2) = 1.0;
    J(2, 2) = 1.0;
    J(3, 3) = 0.6;
    J(3, 4) = -0.8;
    J(4, 3) = 0.8;
    J(4, 4) = 0.6;
    J(5, 5) = 0.3;
    Mat S(6, 6);
    S << 1, 2, 0, 1, 0, 3, 0, 1, 1, 0, 2, 1, 1, 0, 3, 1, 1, 0, 2, 1, 0, 4, 0, 1, 0, 0, 1, 1, 5,
        2, 1, 1, 0, 0, 1, 2;
    const Mat Si = S.inverse();
    const Mat A6 = S * J * Si;
    const mt::Vec w = Si.row(0).transpose();
    // B spans the complement of w (B' w = 0) inside a random-looking 2-column range.
    Mat B6(6, 2);
    B6 << 1, 0, 2, 1, 0, 1, 1, 3, 1, 1, 0, 2;
    B6 -= w * (w.transpose() * B6) / w.squaredNorm();
    auto m6 = mt::unreachable_modes(A6, B6, 0.9);
    CHECK(m6.size() == 1);
    if (!m6.empty()) {
      CHECK(std::abs(m6[0].eigenvalue - 1.2) <= 1e-10);
      CHECK((m6[0].direction - w.cwiseAbs() / w.norm()).norm() <= 1e-10);
    }
    // Every mode of modulus >= 0.9 is tested (the Jordan pair and the rotation too): with a
    // null B all three clusters are unreachable, the rotation counted once.
    CHECK(mt::unreachable_modes(A6, Mat::Zero(6, 1), 0.9).size() == 3);

    // The reordering keeps A = U T U^H, T upper triangular, and puts the selection last.
    Eigen::MatrixXcd T, U;
    CHECK(mt::complex_schur(A6, T, U));
    std::vector<bool> sel(6, false);
    for (long i = 0; i < 6; ++i) sel[i] = std::abs(T(i, i)) < 0.5;  // the mode 0.3
    CHECK(mt::schur_move_to_end(T, U, sel) == 1);
    CHECK(std::abs(T(5, 5) - 0.3) <= 1e-12);
    CHECK((U * T * U.adjoint() - A6.cast<std::complex<double>>()).norm() <= 1e-12 * A6.norm());
    CHECK(T.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm() == 0.0);

    // The Schur form of A' from A's: exact (a permutation and a conjugation, no rounding of
    // its own), triangular, and the same modes of (A', B') as from A' decomposed afresh.
    const mt::SchurForm f = mt::schur_form(A6), ft = mt::transposed(f);
    const Eigen::MatrixXcd A6t = A6.transpose().cast<std::complex<double>>();
    CHECK((ft.U * ft.T * ft.U.adjoint() - A6t).norm() <= 1e-12 * A6.norm());
    CHECK((ft.U.adjoint() * ft.U - Eigen::MatrixXcd::Identity(6, 6)).norm() <= 1e-12);
    CHECK(ft.T.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm() == 0.0);
    const Mat Ct = Mat::Zero(6, 1);  // nothing observed: every mode of modulus >= 0.9
    const auto shared = mt::unreachable_modes(A6.transpose(), ft, Ct, 0.9);
    const auto fresh = mt::unreachable_modes(A6.transpose(), Ct, 0.9);
    CHECK(shared.size() == fresh.size() && shared.size() == 3);
    for (const mt::Mode& md : shared) {  // in another order (the diagonal is reversed)
      // Rounding of two backward-stable Schur forms of the same matrix; the Jordan pair's
      // eigenvalue spreads like sqrt(eps) ~ 1e-8, its mean is tested.
      const mt::Mode* match = nullptr;
      for (const mt::Mode& other : fresh)
        if (std::abs(md.eigenvalue - other.eigenvalue) <= 1e-7) match = &other;
      CHECK(match != nullptr);
      if (match) CHECK((md.direction - match->direction).norm() <= 1e-6);
    }
  }
  // ModeTests (the PBH tests on the balanced A, each mode confirmed in A's own states).
  // [[0.5, e], [1, 1.5]] with B = [1; -1]: lambda = 1.5 is unreached to about e, and named for
  // every e down to the smallest subnormal (the w of the balanced system, mapped back, was
  // (0, 1) for (1, 1) / sqrt(2), and the mode was dropped below e = 1e-33); its dual with C.
  for (double e : {1e-20, 1e-33, 1e-100, 1e-300, 4.9e-324}) {
    Mat A(2, 2);
    A << 0.5, e, 1.0, 1.5;
    Mat B(2, 1);
    B << 1.0, -1.0;
    const auto modes = mt::ModeTests(A).unreachable(B, 0.999, 1e-8);
    CHECK(modes.size() == 1 && std::abs(modes[0].eigenvalue - 1.5) <= 1e-12);
    const auto dual = mt::ModeTests(A.transpose()).unobservable(B.transpose(), 0.999, 1e-8);
    CHECK(dual.size() == 1 && std::abs(dual[0].eigenvalue - 1.5) <= 1e-12);
  }
  // A chain x1 <- x2 <- ... <- x5 <- u with gains 1e150 (and 1e-150 back): reachable. Its
  // balancing stops at scales of 1e+-290, and the balanced test, with a tolerance relative to
  // that still graded ||Ab|| (1e75), "confirmed" three modes; a confirmation now needs B to
  // miss w by 1e-6 of ||B|| at least.
  {
    const long n = 5;
    Mat A = Mat::Zero(n, n);
    for (long i = 0; i + 1 < n; ++i) A(i, i + 1) = 1e150, A(i + 1, i) = 1e-150;
    A(0, 0) = 1.2;
    Mat B = Mat::Zero(n, 1);
    B(n - 1, 0) = 1.0;
    CHECK(mt::ModeTests(A).unreachable(B, 0.999, 1e-8).empty());
  }
  return mt_test::report();
}
