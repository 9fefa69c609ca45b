// The checks of the requested poles: their order and conjugate pairing, their
// multiplicity, and the eigenvalues of A that no feedback moves (controllability staircase).
#include <algorithm>

#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/riccati/place_detail.hpp"

namespace mt {
namespace place_detail {

namespace {

// Eigenvalues that no feedback moves: those of the uncontrollable block of the
// controllability staircase form (orthogonal transformations only, so the rank decisions
// are well conditioned). nc receives the dimension of the controllable subspace.
CVec uncontrollable_eigenvalues(const Mat& A, const Mat& B, double rank_tol, long* nc) {
  const double tolA = rank_tol * A.norm();
  double tol = rank_tol * B.norm();  // first block is B itself, later ones parts of A
  Mat W = A, Bk = B;
  long rem = A.rows();
  *nc = 0;
  while (rem > 0) {
    const Svd d = svd(Bk, Eigen::ComputeFullU);
    const Vec& s = d.values;
    long r = 0;
    for (long i = 0; i < s.size(); ++i)
      if (s(i) > tol) ++r;
    if (r == 0) break;
    const Mat& U = d.U;
    W = U.transpose() * W * U;
    rem -= r;
    *nc += r;
    if (rem == 0) break;
    Bk = W.bottomLeftCorner(rem, r);
    Mat next = W.bottomRightCorner(rem, rem);
    W = next;
    tol = tolA;
  }
  if (rem == 0) return CVec();
  return eigenvalues(W, "the uncontrollable block");
}

}  // namespace

CVec order_poles(const CVec& poles, long m) {
  long bad = 0;
  for (long i = 0; i < poles.size(); ++i)
    if (!std::isfinite(poles(i).real()) || !std::isfinite(poles(i).imag())) ++bad;
  if (bad > 0)
    throw Error(ErrorCode::kNotFinite,
                "poles has " + std::to_string(bad) + " NaN or Inf entries");

  std::vector<double> reals;
  std::vector<cd> neg, pos;
  for (long i = 0; i < poles.size(); ++i) {
    cd z = poles(i);
    if (std::abs(z.imag()) <= kPoleTol * std::abs(z)) reals.push_back(z.real());
    else if (z.imag() < 0) neg.push_back(z);
    else pos.push_back(z);
  }
  std::sort(reals.begin(), reals.end());
  std::sort(neg.begin(), neg.end(), lex_less);

  std::vector<bool> used(pos.size(), false);
  std::vector<cd> ordered(reals.begin(), reals.end());
  for (cd q : neg) {
    long best = -1;
    double dist = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < pos.size(); ++k)
      if (!used[k] && std::abs(pos[k] - std::conj(q)) < dist) {
        dist = std::abs(pos[k] - std::conj(q));
        best = static_cast<long>(k);
      }
    if (best < 0 || dist > kPoleTol * std::abs(q))
      throw Error(ErrorCode::kAssumption,
                  "poles must be closed under complex conjugation (K is real): " + fmtc(q) +
                      " has no partner " + fmtc(std::conj(q)) +
                      (best < 0 ? std::string(" (no unpaired pole with positive imaginary part)")
                                : " (nearest unpaired candidate " + fmtc(pos[best]) +
                                      " at distance " + fmt(dist) + ")"));
    used[best] = true;
    ordered.push_back(q);
    ordered.push_back(std::conj(q));
  }
  for (size_t k = 0; k < pos.size(); ++k)
    if (!used[k])
      throw Error(ErrorCode::kAssumption,
                  "poles must be closed under complex conjugation (K is real): " +
                      fmtc(pos[k]) + " has no partner " + fmtc(std::conj(pos[k])));

  CVec out(static_cast<long>(ordered.size()));
  for (size_t i = 0; i < ordered.size(); ++i) out(static_cast<long>(i)) = ordered[i];

  // A pole of multiplicity k needs k independent eigenvectors in its m-dimensional S_j.
  for (long i = 0; i < out.size(); ++i) {
    long count = 0;
    for (long j = 0; j < out.size(); ++j)
      if (std::abs(out(j) - out(i)) <= kPoleTol * std::max(std::abs(out(i)), std::abs(out(j))))
        ++count;
    if (count > m)
      throw Error(ErrorCode::kAssumption,
                  "pole " + fmtc(out(i)) + " is requested " + std::to_string(count) +
                      " times, more than rank(B) = " + std::to_string(m) +
                      " (A - B K is made diagonalisable, and a pole has at most rank(B) "
                      "independent eigenvectors)");
  }
  return out;
}

void check_controllable(const Mat& A, const Mat& B, const CVec& poles, double rank_tol) {
  long nc = 0;
  CVec unc = uncontrollable_eigenvalues(A, B, rank_tol, &nc);
  if (unc.size() == 0) return;
  // The uncontrollable eigenvalues are computed from an orthogonally transformed block;
  // match them to the poles loosely (sqrt(eps)) as a multiple one is only that accurate.
  const double scale = std::max(norm2(A), poles.cwiseAbs().maxCoeff());
  std::vector<bool> used(poles.size(), false);
  for (long i = 0; i < unc.size(); ++i) {
    long best = -1;
    double dist = std::numeric_limits<double>::infinity();
    for (long j = 0; j < poles.size(); ++j)
      if (!used[j] && std::abs(poles(j) - unc(i)) < dist) {
        dist = std::abs(poles(j) - unc(i));
        best = j;
      }
    if (best < 0 || dist > std::sqrt(kEps) * std::max(scale, 1e-300))
      throw Error(ErrorCode::kAssumption,
                  "(A, B) is not controllable (controllable subspace of dimension " +
                      std::to_string(nc) + " < n = " + std::to_string(A.rows()) +
                      ") and its uncontrollable eigenvalue " + fmtc(unc(i)) +
                      ", which A - B K keeps, is not among the requested poles (nearest " +
                      (best < 0 ? std::string("none") : fmtc(poles(best))) + " at distance " +
                      fmt(dist) + ")");
    used[best] = true;
  }
}

}  // namespace place_detail
}  // namespace mt
