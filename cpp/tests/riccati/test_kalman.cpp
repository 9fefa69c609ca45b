// The steady-state Kalman filter (dlqe): a scalar case solved by hand, and the Riccati
// residual and stability of a two-state case.
#include <cmath>

#include "check.hpp"
#include "minimax_track/linalg/decompositions.hpp"
#include "minimax_track/riccati/kalman.hpp"

using mt::Mat;

MT_TEST_MAIN {
  // x+ = a x + w, y = x + v, E w^2 = q, E v^2 = rv: the prior covariance solves
  // P = a^2 P rv / (P + rv) + q, i.e. P^2 + (rv (1 - a^2) - q) P - q rv = 0.
  {
    const double a = 0.9, q = 1.0, rv = 0.5;
    Mat A(1, 1), G(1, 1), C(1, 1), QN(1, 1), RN(1, 1);
    A << a;
    G << 1.0;
    C << 1.0;
    QN << q;
    RN << rv;
    const double bq = rv * (1 - a * a) - q;
    const double P = 0.5 * (-bq + std::sqrt(bq * bq + 4 * q * rv));
    const mt::KalmanResult kf = mt::dlqe(A, G, C, QN, RN);
    // The solver's answer is refined to rounding; 1e-12 relative leaves a few hundred ulps.
    CHECK(std::abs(kf.P(0, 0) - P) <= 1e-12 * P);
    CHECK(std::abs(kf.Lf(0, 0) - P / (P + rv)) <= 1e-12);
    CHECK(std::abs(kf.L(0, 0) - a * P / (P + rv)) <= 1e-12);
    CHECK(!kf.limiting);
    // eig(A - L C) = a rv / (P + rv) < 1: the error dynamics are stable.
    CHECK(std::abs(kf.E(0).real() - a * rv / (P + rv)) <= 1e-12);
  }
  // Two states, one measurement, an unstable mode: the covariance satisfies its Riccati
  // equation and the predictor error dynamics A - L C are stable.
  {
    Mat A(2, 2), G(2, 1), C(1, 2), QN(1, 1), RN(1, 1);
    A << 1.05, 0.1, 0.0, 0.8;
    G << 0.0, 1.0;
    C << 1.0, 0.0;
    QN << 0.3;
    RN << 0.1;
    const mt::KalmanResult kf = mt::dlqe(A, G, C, QN, RN);
    const Mat& P = kf.P;
    const Mat S = C * P * C.transpose() + RN;
    const Mat rhs = A * P * A.transpose() -
                    A * P * C.transpose() * S.inverse() * C * P * A.transpose() +
                    G * QN * G.transpose();
    // Relative residual of a backward-stable solve of a well-conditioned 2 x 2 equation.
    CHECK((rhs - P).norm() <= 1e-12 * P.norm());
    CHECK(mt::symmetric_eigen(P, false, "P").values.minCoeff() > 0.0);
    CHECK((kf.L - A * kf.Lf).norm() <= 1e-14 * kf.L.norm());  // the two gains' relation
    CHECK(mt::spectral_radius(A - kf.L * C) < 1.0);
    CHECK(kf.residual <= mt::DareOptions().residual_tol);  // what the solver promises
  }
  return mt_test::report();
}
