// The body-to-earth rotation R_EB = Rz(psi) Ry(theta) Rx(phi): built from the elementary
// rotations, orthonormal, the vectorised form equal to the scalar one, and the earth-frame
// disturbance of the simulator its transpose.
#include <cmath>
#include <string>

#include "check.hpp"
#include "minimax_track/linalg/error.hpp"
#include "minimax_track/models/earth_frame.hpp"
#include "minimax_track/models/rotation.hpp"

using Eigen::Matrix3d;

namespace {

Matrix3d rx(double a) {
  Matrix3d R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
Matrix3d ry(double a) {
  Matrix3d R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
Matrix3d rz(double a) {
  Matrix3d R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

}  // namespace

MT_TEST_MAIN {
  const double angles[][3] = {{0, 0, 0}, {0.3, -0.2, 1.1}, {-1.0, 0.7, -2.5}, {2.0, 1.4, 3.0}};
  // Products of three unit-size factors: a few ulps each, 1e-15 is ~5 ulps.
  for (const auto& a : angles) {
    const Matrix3d R = mt::rotation_body_to_earth(a[0], a[1], a[2]);
    CHECK((R - rz(a[2]) * ry(a[1]) * rx(a[0])).norm() <= 1e-15 * 3);
    CHECK((R * R.transpose() - Matrix3d::Identity()).norm() <= 1e-15 * 3);
    CHECK(std::abs(R.determinant() - 1.0) <= 1e-15 * 3);
  }
  // Yaw by 90 degrees takes the body x axis to the earth y axis.
  {
    const Eigen::Vector3d e = mt::rotation_body_to_earth(0, 0, M_PI / 2) * Eigen::Vector3d(1, 0, 0);
    CHECK((e - Eigen::Vector3d(0, 1, 0)).norm() <= 1e-15);
  }
  // Vectorised: the same matrices, row-major, bit for bit.
  {
    mt::Vec f(4), t(4), s(4);
    for (int k = 0; k < 4; ++k) f(k) = angles[k][0], t(k) = angles[k][1], s(k) = angles[k][2];
    double out[36];
    mt::rotation_body_to_earth(f, t, s, out);
    for (int k = 0; k < 4; ++k) {
      const Matrix3d R = mt::rotation_body_to_earth(f(k), t(k), s(k));
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) CHECK(out[9 * k + 3 * i + j] == R(i, j));
    }
    bool threw = false;
    try {
      mt::rotation_body_to_earth(f, t.head(3), s, out);
    } catch (const mt::Error& e) {
      threw = e.code() == mt::ErrorCode::kShape;
    }
    CHECK(threw);
  }
  // The simulator's earth-frame disturbance is d_body = R' d_earth with the angles of x.
  {
    mt::EarthFrame fr;
    fr.enabled = true;
    fr.phi = 0;
    fr.theta = 1;
    fr.psi = 2;
    const double x[3] = {0.3, -0.2, 1.1}, de[4] = {1.0, -2.0, 0.5, 7.0};
    double db[4];
    fr.rotate(x, de, db, 4);
    const Eigen::Vector3d want =
        mt::rotation_body_to_earth(x[0], x[1], x[2]).transpose() * Eigen::Vector3d(1.0, -2.0, 0.5);
    for (int i = 0; i < 3; ++i) CHECK(std::abs(db[i] - want(i)) <= 1e-15 * 4);
    CHECK(db[3] == 7.0);  // past the rotated 3-vector: passed through
  }
  return mt_test::report();
}
