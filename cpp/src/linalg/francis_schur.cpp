#include "minimax_track/linalg/francis_schur.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mt {

namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();
constexpr double kSafeMin = std::numeric_limits<double>::min();
// Sweeps per eigenvalue before giving up (LAPACK's cap), and every kExceptional-th sweep
// without a deflation uses an ad hoc shift to break a cycle.
constexpr long kSweepsPerEigenvalue = 30;
constexpr long kExceptional = 10;
// Input scaled (exactly, by a power of 2) into [2^-400, 2^400] in max |entry|: the products
// of two entries in the shifts and the deflation test then neither overflow nor underflow.
constexpr int kScaleExponent = 400;

// Column-major access to an n x n array.
struct View {
  double* p;
  long n;
  double& operator()(long i, long j) const { return p[i + j * n]; }
  double* col(long j) const { return p + j * n; }
};

// (I - tau v v') [alpha; x] = [beta; 0] with v = [1; x_new]: alpha becomes beta, x becomes
// v's tail, tau is returned (0: the identity, x exactly zero). As LAPACK's dlarfg, including
// its rescaling when beta is too small to divide by accurately. The norm is taken relative to
// the largest entry: squares of raw entries below ~1e-154 lose digits to underflow (a
// reflector that is no longer orthogonal), and below ~1e-162 vanish (a coupling never
// removed, the sweeps stall).
double householder(double& alpha, double* x, long len) {
  if (len <= 0) return 0.0;
  double big = 0.0;
  for (long i = 0; i < len; ++i) big = std::max(big, std::fabs(x[i]));
  if (big == 0.0) return 0.0;
  auto norm_with_alpha = [&] {
    const double m = std::max(big, std::fabs(alpha)), inv = 1.0 / m;
    double ss = (alpha * inv) * (alpha * inv);
    for (long i = 0; i < len; ++i) ss += (x[i] * inv) * (x[i] * inv);
    return m * std::sqrt(ss);
  };
  double beta = -std::copysign(norm_with_alpha(), alpha);
  const double small = kSafeMin / kUlp;
  int rescaled = 0;
  while (std::fabs(beta) < small && rescaled < 20) {
    ++rescaled;
    for (long i = 0; i < len; ++i) x[i] /= small;
    alpha /= small;
    beta /= small;
    big /= small;
  }
  if (rescaled) beta = -std::copysign(norm_with_alpha(), alpha);
  const double tau = (beta - alpha) / beta;
  const double scale = 1.0 / (alpha - beta);
  for (long i = 0; i < len; ++i) x[i] *= scale;
  for (int k = 0; k < rescaled; ++k) beta *= small;
  alpha = beta;
  return tau;
}

// M(:, c0 .. c0 + len) <- M(:, ...) (I - tau v v') on rows [r0, r1): w = M v, M -= tau w v'.
void reflect_columns(const View& M, long r0, long r1, long c0, const double* v, long len,
                     double tau, double* w) {
  for (long r = r0; r < r1; ++r) w[r] = 0.0;
  for (long i = 0; i < len; ++i) {
    const double* c = M.col(c0 + i);
    const double vi = v[i];
    for (long r = r0; r < r1; ++r) w[r] += vi * c[r];
  }
  for (long i = 0; i < len; ++i) {
    double* c = M.col(c0 + i);
    const double f = tau * v[i];
    for (long r = r0; r < r1; ++r) c[r] -= f * w[r];
  }
}

// H <- Q' S Q Hessenberg (Q accumulated into U when given).
void hessenberg(const View& H, const View* U, double* v, double* w) {
  const long n = H.n;
  for (long k = 0; k + 2 < n; ++k) {
    double* x = H.col(k) + k + 2;
    const long len = n - k - 2;
    double alpha = H(k + 1, k);
    const double tau = householder(alpha, x, len);
    H(k + 1, k) = alpha;
    if (tau == 0.0) continue;
    v[0] = 1.0;
    for (long i = 0; i < len; ++i) {
      v[i + 1] = x[i];
      x[i] = 0.0;
    }
    // From the left on rows k+1 .. n-1 of columns k+1 .. n-1 (column k is done above).
    for (long j = k + 1; j < n; ++j) {
      double* c = H.col(j) + k + 1;
      double s = 0.0;
      for (long i = 0; i <= len; ++i) s += v[i] * c[i];
      s *= tau;
      for (long i = 0; i <= len; ++i) c[i] -= s * v[i];
    }
    reflect_columns(H, 0, n, k + 1, v, len + 1, tau, w);
    if (U) reflect_columns(*U, 0, n, k + 1, v, len + 1, tau, w);
  }
}

// Rows i, i+1 over columns [c0, c1) and columns i, i+1 over rows [r0, r1) by the rotation
// x <- c x + s y, y <- c y - s x (LAPACK's drot), the similarity of a 2 x 2 block.
void rotate_rows(const View& M, long i, long c0, long c1, double c, double s) {
  for (long j = c0; j < c1; ++j) {
    const double x = M(i, j), y = M(i + 1, j);
    M(i, j) = c * x + s * y;
    M(i + 1, j) = c * y - s * x;
  }
}
void rotate_columns(const View& M, long i, long r0, long r1, double c, double s) {
  double* x = M.col(i);
  double* y = M.col(i + 1);
  for (long r = r0; r < r1; ++r) {
    const double a = x[r], b = y[r];
    x[r] = c * a + s * b;
    y[r] = c * b - s * a;
  }
}

// [a b; c d] = [cs -sn; sn cs] [a' b'; c' d'] [cs sn; -sn cs] with [a' b'; c' d'] upper
// triangular (real eigenvalues) or with a' = d' and b' c' < 0 (a complex pair): the
// standard form of a 2 x 2 block (LAPACK's dlanv2). a, b, c, d are replaced.
void standardise(double& a, double& b, double& c, double& d, double& cs, double& sn) {
  constexpr double kMultiple = 4.0;
  cs = 1.0;
  sn = 0.0;
  if (c == 0.0) return;
  if (b == 0.0) {  // swap the rows and the columns
    cs = 0.0;
    sn = 1.0;
    std::swap(a, d);
    b = -c;
    c = 0.0;
    return;
  }
  if (a - d == 0.0 && std::signbit(b) != std::signbit(c)) return;
  double temp = a - d;
  double p = 0.5 * temp;
  const double bcmax = std::max(std::fabs(b), std::fabs(c));
  const double bcmis = std::min(std::fabs(b), std::fabs(c)) * std::copysign(1.0, b) * std::copysign(1.0, c);
  double scale = std::max(std::fabs(p), bcmax);
  double z = p / scale * p + bcmax / scale * bcmis;
  if (z >= kMultiple * kUlp) {  // real eigenvalues: make c zero
    z = p + std::copysign(std::sqrt(scale) * std::sqrt(z), p);
    a = d + z;
    d -= bcmax / z * bcmis;
    const double tau = std::hypot(c, z);
    cs = z / tau;
    sn = c / tau;
    b -= c;
    c = 0.0;
    return;
  }
  // A complex pair or nearly equal real eigenvalues: equalise the diagonal first.
  double sigma = b + c;
  const double safe_small = std::ldexp(1.0, -485), safe_large = std::ldexp(1.0, 485);
  for (int count = 0; count < 20; ++count) {
    scale = std::max(std::fabs(temp), std::fabs(sigma));
    if (scale >= safe_large) {
      sigma *= safe_small;
      temp *= safe_small;
    } else if (scale <= safe_small) {
      sigma *= safe_large;
      temp *= safe_large;
    } else {
      break;
    }
  }
  p = 0.5 * temp;
  double tau = std::hypot(sigma, temp);
  cs = std::sqrt(0.5 * (1.0 + std::fabs(sigma) / tau));
  sn = -(p / (tau * cs)) * std::copysign(1.0, sigma);
  const double aa = a * cs + b * sn, bb = -a * sn + b * cs;
  const double cc = c * cs + d * sn, dd = -c * sn + d * cs;
  a = aa * cs + cc * sn;
  b = bb * cs + dd * sn;
  c = -aa * sn + cc * cs;
  d = -bb * sn + dd * cs;
  temp = 0.5 * (a + d);
  a = d = temp;
  if (c == 0.0) return;
  if (b == 0.0) {
    b = -c;
    c = 0.0;
    temp = cs;
    cs = -sn;
    sn = temp;
    return;
  }
  if (std::signbit(b) == std::signbit(c)) {  // real after all: make it triangular
    const double sab = std::sqrt(std::fabs(b)), sac = std::sqrt(std::fabs(c));
    p = std::copysign(sab * sac, c);
    tau = 1.0 / std::sqrt(std::fabs(b + c));
    a = temp + p;
    d = temp - p;
    b -= c;
    c = 0.0;
    const double cs1 = sab * tau, sn1 = sac * tau;
    temp = cs * cs1 - sn * sn1;
    sn = cs * sn1 + sn * cs1;
    cs = temp;
  }
}

// The two shifts of a sweep on the active window [l, i]: the eigenvalues of its trailing
// 2 x 2 block (the pair when complex, else the one nearer H(i, i) twice), or LAPACK's ad hoc
// shifts on an exceptional sweep.
void shifts(const View& H, long l, long i, long sweep, double& re1, double& im1, double& re2,
            double& im2) {
  double h11, h12, h21, h22;
  if (sweep % (2 * kExceptional) == 0) {
    const double s = std::fabs(H(i, i - 1)) + std::fabs(H(i - 1, i - 2));
    h11 = 0.75 * s + H(i, i);
    h12 = -0.4375 * s;
    h21 = s;
    h22 = h11;
  } else if (sweep % kExceptional == 0) {
    const double s = std::fabs(H(l + 1, l)) + std::fabs(H(l + 2, l + 1));
    h11 = 0.75 * s + H(l, l);
    h12 = -0.4375 * s;
    h21 = s;
    h22 = h11;
  } else {
    h11 = H(i - 1, i - 1);
    h21 = H(i, i - 1);
    h12 = H(i - 1, i);
    h22 = H(i, i);
  }
  const double s = std::fabs(h11) + std::fabs(h12) + std::fabs(h21) + std::fabs(h22);
  re1 = im1 = re2 = im2 = 0.0;
  if (s == 0.0) return;
  h11 /= s;
  h21 /= s;
  h12 /= s;
  h22 /= s;
  const double tr = 0.5 * (h11 + h22);
  const double det = (h11 - tr) * (h22 - tr) - h12 * h21;
  const double disc = std::sqrt(std::fabs(det));
  if (det >= 0.0) {
    re1 = re2 = tr * s;
    im1 = disc * s;
    im2 = -im1;
  } else {
    re1 = tr + disc;
    re2 = tr - disc;
    re1 = re2 = (std::fabs(re1 - h22) <= std::fabs(re2 - h22) ? re1 : re2) * s;
  }
}

// The deflation point of the window [l, i]: the largest k in (l, i] whose subdiagonal
// H(k, k-1) is negligible (Ahues and Tisseur's test, as dlahqr), else l.
long deflation_point(const View& H, long l, long i, double small) {
  const long n = H.n;
  for (long k = i; k > l; --k) {
    const double sub = std::fabs(H(k, k - 1));
    if (sub <= small) return k;
    double tst = std::fabs(H(k - 1, k - 1)) + std::fabs(H(k, k));
    if (tst == 0.0) {
      if (k - 2 >= 0) tst += std::fabs(H(k - 1, k - 2));
      if (k + 1 < n) tst += std::fabs(H(k + 1, k));
    }
    if (sub <= kUlp * tst) {
      const double ab = std::max(sub, std::fabs(H(k - 1, k)));
      const double ba = std::min(sub, std::fabs(H(k - 1, k)));
      const double diff = std::fabs(H(k - 1, k - 1) - H(k, k));
      const double aa = std::max(std::fabs(H(k, k)), diff), bb = std::min(std::fabs(H(k, k)), diff);
      const double s = aa + ab;
      if (ba * (ab / s) <= std::max(small, kUlp * (bb * (aa / s)))) return k;
    }
  }
  return l;
}

// One double-shift sweep on the window [l, i], starting at row m with the first column v of
// the shifted product: the bulge is chased down by 3 x 3 reflectors applied to all of H
// (rows to its last column, columns from its first row: the Schur form, not only the
// eigenvalues) and to U's columns.
void sweep(const View& H, const View* U, long l, long m, long i, double* v) {
  const long n = H.n;
  for (long k = m; k < i; ++k) {
    const long nr = std::min<long>(3, i - k + 1);
    if (k > m)
      for (long r = 0; r < nr; ++r) v[r] = H(k + r, k - 1);
    double alpha = v[0];
    const double t1 = householder(alpha, v + 1, nr - 1);
    if (k > m) {
      H(k, k - 1) = alpha;
      H(k + 1, k - 1) = 0.0;
      if (k < i - 1) H(k + 2, k - 1) = 0.0;
    } else if (m > l) {
      H(k, k - 1) *= 1.0 - t1;  // not -H(k, k-1): correct when v's tail underflows (dlahqr)
    }
    const double v2 = v[1], t2 = t1 * v2;
    const long last = std::min(k + 3, i);
    if (nr == 3) {
      const double v3 = v[2], t3 = t1 * v3;
      for (long j = k; j < n; ++j) {
        double* c = H.col(j) + k;
        const double sum = c[0] + v2 * c[1] + v3 * c[2];
        c[0] -= sum * t1;
        c[1] -= sum * t2;
        c[2] -= sum * t3;
      }
      auto right = [&](const View& M, long rows) {
        double* c0 = M.col(k);
        double* c1 = M.col(k + 1);
        double* c2 = M.col(k + 2);
        for (long r = 0; r < rows; ++r) {
          const double sum = c0[r] + v2 * c1[r] + v3 * c2[r];
          c0[r] -= sum * t1;
          c1[r] -= sum * t2;
          c2[r] -= sum * t3;
        }
      };
      right(H, last + 1);
      if (U) right(*U, n);
    } else {  // the last step: a 2 x 2 reflector
      for (long j = k; j < n; ++j) {
        double* c = H.col(j) + k;
        const double sum = c[0] + v2 * c[1];
        c[0] -= sum * t1;
        c[1] -= sum * t2;
      }
      auto right = [&](const View& M, long rows) {
        double* c0 = M.col(k);
        double* c1 = M.col(k + 1);
        for (long r = 0; r < rows; ++r) {
          const double sum = c0[r] + v2 * c1[r];
          c0[r] -= sum * t1;
          c1[r] -= sum * t2;
        }
      };
      right(H, last + 1);
      if (U) right(*U, n);
    }
  }
}

// The first row m >= l of the sweep: where two consecutive subdiagonals are small enough
// for the bulge to start there; v receives the (scaled) first column of the shifted product.
long sweep_start(const View& H, long l, long i, double re1, double im1, double re2, double im2,
                 double* v) {
  long m = i - 2;
  for (;; --m) {
    const double h21 = H(m + 1, m);
    double s = std::fabs(H(m, m) - re2) + std::fabs(im2) + std::fabs(h21);
    const double h21s = h21 / s;
    v[0] = h21s * H(m, m + 1) + (H(m, m) - re1) * ((H(m, m) - re2) / s) - im1 * (im2 / s);
    v[1] = h21s * (H(m, m) + H(m + 1, m + 1) - re1 - re2);
    v[2] = h21s * H(m + 2, m + 1);
    s = std::fabs(v[0]) + std::fabs(v[1]) + std::fabs(v[2]);
    v[0] /= s;
    v[1] /= s;
    v[2] /= s;
    if (m == l) return m;
    const double h00 = std::fabs(H(m, m - 1)) * (std::fabs(v[1]) + std::fabs(v[2]));
    const double h01 = std::fabs(v[0]) * (std::fabs(H(m - 1, m - 1)) + std::fabs(H(m, m)) +
                                          std::fabs(H(m + 1, m + 1)));
    if (h00 <= kUlp * h01) return m;
  }
}

// The QR iteration on the Hessenberg H (dlahqr with the Schur form and vectors wanted).
bool qr_iteration(const View& H, const View* U) {
  const long n = H.n;
  const double small = kSafeMin * (double(n) / kUlp);
  const long max_sweeps = kSweepsPerEigenvalue * std::max<long>(10, n);
  double v[3];
  for (long i = n - 1; i >= 0;) {
    long l = 0;
    bool split = false;
    for (long sweeps = 0; sweeps <= max_sweeps; ++sweeps) {
      l = deflation_point(H, l, i, small);  // the window only shrinks from the top
      if (l > 0) H(l, l - 1) = 0.0;
      if (l >= i - 1) {
        split = true;
        break;
      }
      double re1, im1, re2, im2;
      shifts(H, l, i, sweeps + 1, re1, im1, re2, im2);
      const long m = sweep_start(H, l, i, re1, im1, re2, im2, v);
      sweep(H, U, l, m, i, v);
    }
    if (!split) return false;
    if (l == i - 1) {  // a 2 x 2 block: standardise it and rotate the rest of H and U
      double cs, sn;
      standardise(H(i - 1, i - 1), H(i - 1, i), H(i, i - 1), H(i, i), cs, sn);
      rotate_rows(H, i - 1, i + 1, n, cs, sn);
      rotate_columns(H, i - 1, 0, i - 1, cs, sn);
      if (U) rotate_columns(*U, i - 1, 0, n, cs, sn);
    }
    i = l - 1;
  }
  return true;
}

}  // namespace

bool francis_schur(const Mat& S, Mat& T, Mat* U) {
  const long n = S.rows();
  T = S;
  if (U) U->setIdentity(n, n);
  if (n == 0) return true;
  if (!all_finite(S)) return false;  // NaN would spin the sweeps to their cap
  // An exact power-of-2 scaling keeps the shifts' and the deflation test's products finite.
  int e = magnitude_exponent(T);
  if (std::abs(e) > kScaleExponent) scale_by_power_of_two(T, -e);
  else e = 0;
  Vec work(2 * n + 3);
  View H{T.data(), n};
  View Uv{U ? U->data() : nullptr, n};
  hessenberg(H, U ? &Uv : nullptr, work.data(), work.data() + n);
  if (!qr_iteration(H, U ? &Uv : nullptr)) return false;
  for (long j = 0; j + 2 < n; ++j) T.col(j).tail(n - j - 2).setZero();  // exact zeros below
  if (e) scale_by_power_of_two(T, e);
  return all_finite(T);  // a Schur form of entries near the largest double can overflow
}

CVec schur_eigenvalues(const Mat& T) {
  const long n = T.rows();
  CVec lambda(n);
  for (long i = 0; i < n;) {
    if (i + 1 < n && T(i + 1, i) != 0.0) {
      const double p = 0.5 * T(i, i) + 0.5 * T(i + 1, i + 1);
      const double q = std::fabs(0.5 * T(i, i) - 0.5 * T(i + 1, i + 1));
      // im^2 = -(q^2 + bc) = r^2 (1 - q/r)(1 + q/r) with r = sqrt(-bc), factored so that
      // entries beyond 1e154 do not overflow the squares (bc >= 0: real, im = 0).
      const double b = T(i, i + 1), c = T(i + 1, i);
      const double r = std::signbit(b) != std::signbit(c) ? std::sqrt(std::fabs(b)) * std::sqrt(std::fabs(c)) : 0.0;
      const double im = r > q ? r * std::sqrt((1.0 - q / r) * (1.0 + q / r)) : 0.0;
      lambda(i) = {p, im};
      lambda(i + 1) = {p, -im};
      i += 2;
    } else {
      lambda(i) = T(i, i);
      i += 1;
    }
  }
  return lambda;
}

}  // namespace mt
