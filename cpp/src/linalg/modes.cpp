#include "minimax_track/linalg/modes.hpp"

#include <algorithm>
#include <sstream>

#include "minimax_track/linalg/balance.hpp"
#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/linalg/factorizations.hpp"
#include "minimax_track/linalg/schur_reorder.hpp"

namespace mt {

namespace {

// A basis of the null space W (n x d, orthonormal columns) that does not depend
// on the SVD's arbitrary choice within it: the reduced column echelon form on the d states
// that column-pivoted QR picks (each vector 1 on its own state, 0 on the others', so that an
// unreachable pair along u and v is named "u" and "v"), unit vectors in the states' order.
std::vector<CVec> canonical_vectors(const Eigen::MatrixXcd& W) {
  const long d = W.cols();
  if (d == 1) return {W.col(0)};  // unit already
  Eigen::ColPivHouseholderQR<Eigen::MatrixXcd> qr(W.transpose());
  std::vector<long> piv(d);
  for (long j = 0; j < d; ++j) piv[j] = qr.colsPermutation().indices()(j);
  std::sort(piv.begin(), piv.end());
  Eigen::MatrixXcd Wp(d, d);
  for (long j = 0; j < d; ++j) Wp.row(j) = W.row(piv[j]);
  const Eigen::MatrixXcd E = W * ComplexLu(Wp).inverse();
  std::vector<CVec> out;
  for (long j = 0; j < d; ++j) out.push_back(E.col(j) / std::max(E.col(j).norm(), 1e-300));
  return out;
}

}  // namespace

SchurForm schur_form(const Mat& A) {
  SchurForm s;
  if (A.rows() == 0) return s;  // no modes
  if (!complex_schur(A, s.T, s.U))  // LAPACK's when the run-time BLAS is loaded (blas.hpp)
    throw Error(ErrorCode::kBreakdown, "mode analysis: the complex Schur form did not converge");
  return s;
}

SchurForm transposed(const SchurForm& s) {
  SchurForm t;
  t.T = s.T.transpose().reverse();  // (J T' J)_ij = T_{n-1-j, n-1-i}
  t.U = s.U.conjugate().rowwise().reverse();
  return t;
}

std::vector<Mode> unreachable_modes(const Mat& A, const Mat& B, double min_modulus, double rtol) {
  return unreachable_modes(A, schur_form(A), B, min_modulus, rtol);
}

std::vector<Mode> unreachable_modes(const Mat& A, const SchurForm& schur, const Mat& B,
                                    double min_modulus, double rtol) {
  using Cplx = std::complex<double>;
  const long n = A.rows();
  std::vector<Mode> modes;
  if (n == 0) return modes;
  // One complex Schur form A = U T U^H for all modes: the tested eigenvalues are moved to the
  // trailing block T22 (k x k). A left eigenvector of A for an eigenvalue of T22 that T11 does
  // not share is U [0; y2] with y2 one of T22's, so the PBH test of each mode is a k x k
  // problem: O(n^3) once instead of an (n + m) x n SVD per eigenvalue.
  CMat T = schur.T, U = schur.U;
  const Eigen::VectorXcd ev = T.diagonal();
  const double bn = B.size() ? B.norm() : 0.0;
  Mat Bs = bn > 0 ? Mat(B / bn) : Mat::Zero(n, std::max<long>(B.cols(), 1));
  const double tol = rtol * std::max(1.0, A.norm());
  // Clusters: a Jordan block of size k spreads its eigenvalue by about eps^(1/k); the mean
  // is accurate. A cluster is tested (all its members moved) when its mean is.
  std::vector<bool> used(n, false), tested(n, false);
  std::vector<Cplx> means;
  for (long i = 0; i < n; ++i) {
    if (used[i]) continue;
    std::vector<long> members;
    Cplx sum = 0.0;
    for (long j = i; j < n; ++j) {
      if (!used[j] && std::abs(ev(j) - ev(i)) <= 1e-3 * std::max(1.0, std::abs(ev(i)))) {
        used[j] = true;
        sum += ev(j);
        members.push_back(j);
      }
    }
    Cplx mu = sum / double(members.size());
    if (std::abs(mu.imag()) < 1e-9 * std::max(1.0, std::abs(mu))) mu = mu.real();
    if (mu.imag() < 0.0 || std::abs(mu) < min_modulus) continue;
    for (long j : members) tested[j] = true;
    means.push_back(mu);
  }
  if (means.empty()) return modes;
  const long k = schur_move_to_end(T, U, tested);
  const CMat T22 = T.bottomRightCorner(k, k), U2 = U.rightCols(k);
  const CMat B2 = U2.adjoint() * Bs.cast<Cplx>();
  for (const Cplx& mu : means) {
    // y^H [mu I - T22, B2] = 0  <=>  [(mu I - T22)^H; B2^H] y = 0
    CMat M(k + B2.cols(), k);
    M << (mu * CMat::Identity(k, k) - T22).adjoint(), B2.adjoint();
    const ComplexSvd d = svd(M, Eigen::ComputeFullV);
    const Vec& s = d.values;
    std::vector<long> null;
    for (long j = 0; j < k; ++j)
      if ((j < s.size() ? s(j) : 0.0) <= tol) null.push_back(j);
    if (null.empty()) continue;
    CMat W(n, long(null.size()));
    for (size_t j = 0; j < null.size(); ++j) W.col(long(j)) = U2 * d.V.col(null[j]);
    for (CVec& w : canonical_vectors(W)) modes.push_back({mu, w.cwiseAbs(), std::move(w)});
  }
  return modes;
}

namespace {

using Cplx = std::complex<double>;

// The confirmation's tolerance at most: rtol max(1, ||Ab||) is the balanced test's, and an
// Ab that balancing could not tame (its scales stop at 1e+-150: ||Ab|| = 1e75) made it 1e67,
// so that every w "confirmed" a mode. A w that B meets at this fraction of ||B|| reaches it.
constexpr double kMaxConfirmTol = 1e-6;

// Whether w (unit, in A's states) shows the mode mu of (A, M) unreached there:
// ||w^H M|| <= tol ||M||, and w is a left eigenvector to a componentwise relative residual
// ||w^H (mu I - A)|| <= tol || |w|^H (|mu| I + |A|) || (unchanged by any diagonal scaling, so
// graded states do not make every w look like one).
bool unreached_in(const CVec& w, Cplx mu, const Mat& A, const CMat& unit_m, double tol) {
  if (unit_m.size() && !((w.adjoint() * unit_m).norm() <= tol)) return false;
  const CVec r = (w.adjoint() * (mu * CMat::Identity(A.rows(), A.rows()) - A.cast<Cplx>())).adjoint();
  const Vec size = (w.cwiseAbs().transpose() * A.cwiseAbs()).transpose() + std::abs(mu) * w.cwiseAbs();
  return r.norm() <= tol * size.norm();
}

}  // namespace

std::vector<Mode> ModeTests::confirmed(std::vector<Mode> modes, const Mat& At, const Vec& scale,
                                       const Mat& M, double tol) const {
  std::vector<Mode> kept;
  tol = std::min(tol, kMaxConfirmTol);
  const double mn = M.size() ? frobenius_norm(M) : 0.0;
  const CMat unit = mn > 0.0 ? CMat((M / mn).cast<Cplx>()) : CMat();
  for (Mode& md : modes) {
    md.vector = md.vector.cwiseProduct(scale);
    md.vector /= std::max(md.vector.stableNorm(), 1e-300);  // scales reach 1e150
    md.direction = md.vector.cwiseAbs();
    if (!(mn > 0.0) || (md.vector.adjoint() * unit).norm() <= tol) {
      kept.push_back(std::move(md));
      continue;
    }
    // Mapped back, w_b's rounding in its small entries is multiplied by up to max(d) /
    // min(d) ([[0.5, 1e-33], [1, 1.5]] with B = [1; -1]: w_b = (0, 1) for (1e-150, 1), and
    // w came out as (0, 1) for (1, 1) / sqrt(2)). So the mode is also looked for in A's own
    // states directly: the null vector of [(mu I - A)^H; (M / ||M||)^H] there.
    CMat S(At.rows() + M.cols(), At.rows());
    S << (md.eigenvalue * CMat::Identity(At.rows(), At.rows()) - At.cast<Cplx>()).adjoint(), unit.adjoint();
    const ComplexSvd d = svd(S, Eigen::ComputeFullV);
    const CVec w = d.V.col(At.rows() - 1);
    if (unreached_in(w, md.eigenvalue, At, unit, tol)) {
      md.vector = w;
      md.direction = w.cwiseAbs();
      kept.push_back(std::move(md));
    }
  }
  return kept;
}

ModeTests::ModeTests(const Mat& A) : A_(A), Ab_(balanced(A, d_)), schur_(schur_form(Ab_)) {}

std::vector<Mode> ModeTests::unreachable(const Mat& B, double min_modulus, double rtol) const {
  // (Ab, D^-1 B): left null vectors w_b of the balanced pair are D w of A's.
  const Mat Bb = d_.cwiseInverse().asDiagonal() * B;
  return confirmed(unreachable_modes(Ab_, schur_, Bb, min_modulus, rtol), A_, d_.cwiseInverse(), B,
                   rtol * std::max(1.0, Ab_.norm()));
}

std::vector<Mode> ModeTests::unobservable(const Mat& C, double min_modulus, double rtol) const {
  // (A', C') balanced: Ab' = D A' D^-1 with inputs D C'; its w_b are D^-1 w of A''s.
  const Mat Ct = d_.asDiagonal() * C.transpose();
  return confirmed(unreachable_modes(Ab_.transpose(), transposed(schur_), Ct, min_modulus, rtol),
                   A_.transpose(), d_, C.transpose(), rtol * std::max(1.0, Ab_.norm()));
}

std::string describe_modes(const std::vector<Mode>& modes, const std::vector<std::string>& names) {
  std::ostringstream os;
  for (size_t i = 0; i < modes.size(); ++i) {
    const auto& md = modes[i];
    if (i) os << "; ";
    os << "lambda = " << fmt(md.eigenvalue);
    os << " along";
    int shown = 0;
    for (long j = 0; j < md.direction.size(); ++j)
      if (md.direction(j) > 0.1 && shown < 4) {
        os << " " << (j < long(names.size()) ? names[j] : "x" + std::to_string(j));
        ++shown;
      }
  }
  return os.str();
}

}  // namespace mt
