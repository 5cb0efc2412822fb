// AttitudeFilter (Mahony): tilt converges to a known rotation from the
// accelerometer, gyro-only integration matches an analytic rotation, and
// the integral term learns a gyro bias on the observable (tilt) axes.
#include <doctest/doctest.h>

#include <random>

#include "quadctl/estimation/attitude_filter.hpp"

using namespace quadctl;
using namespace quadctl::estimation;

namespace {
double angleBetween(const Mat3& A, const Mat3& B) { return logSO3(A.transpose() * B).norm(); }
Vec3 tiltOf(const Mat3& R) { return R.transpose() * Vec3::UnitZ(); }
}  // namespace

TEST_CASE("attitude filter: roll and pitch converge to a known rotation at rest, yaw is left alone") {
  const Mat3 R_true = rotationFromRpy(Vec3(0.3, -0.2, 0.0));
  AttitudeFilterParams p;
  p.ki = 0.0;  // proportional only: exponential convergence at rate kp
  AttitudeFilter f(p);
  f.reset();
  const Vec3 accel = R_true.transpose() * Vec3(0, 0, 9.81);
  for (int k = 0; k < 10000; ++k) REQUIRE(f.update(Vec3::Zero(), accel, 0.002));
  CHECK((tiltOf(f.rotation()) - tiltOf(R_true)).norm() < 1e-4);
  // The correction axis is horizontal: yaw moves only through the roll-pitch coupling of the path.
  CHECK(std::abs(rpyFromRotation(f.rotation()).z()) < 0.05);
  CHECK(f.accelTrust() == doctest::Approx(1.0));
  // alignToGravity gives the same tilt at once.
  AttitudeFilter g;
  g.alignToGravity(accel);
  CHECK((tiltOf(g.rotation()) - tiltOf(R_true)).norm() < 1e-12);
}

TEST_CASE("attitude filter: gyro-only integration matches the analytic rotation") {
  // Rotation about a fixed axis with a varying rate: R(t) = R0 exp(axis a sin(w t)).
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  const double a = 1.2, w = 3.0, dt = 0.002;
  const Mat3 R0 = rotationFromRpy(Vec3(0.1, 0.2, -0.4));
  AttitudeFilterParams p;
  p.kp = p.ki = 0.0;
  AttitudeFilter f(p);
  f.reset(Quat(R0));
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double tm = (k + 0.5) * dt;  // an IMU's rate is the interval's average: midpoint sample
    REQUIRE(f.update(axis * a * w * std::cos(w * tm), Vec3(0, 0, 9.81), dt));
    const double t = (k + 1) * dt;
    worst = std::max(worst, angleBetween(f.rotation(), R0 * expSO3(axis * a * std::sin(w * t))));
  }
  CHECK(worst < 1e-5);
  // A constant body rate about a general axis is integrated exactly.
  AttitudeFilter g(p);
  const Vec3 wb(0.4, -0.7, 1.1);
  for (int k = 0; k < 1000; ++k) g.update(wb, Vec3(0, 0, 9.81), dt);
  CHECK(angleBetween(g.rotation(), expSO3(wb * 2.0)) < 1e-9);
}

TEST_CASE("attitude filter: gyro bias learnt on the tilt axes, yaw bias drifts (reported)") {
  const Vec3 bias(0.01, -0.015, 0.004);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  AttitudeFilter f;
  const Vec3 accel(0, 0, 9.81);
  for (int k = 0; k < 60000; ++k)  // 120 s at rest
    f.update(bias + 0.005 * Vec3(n(rng), n(rng), n(rng)), accel + 0.05 * Vec3(n(rng), n(rng), n(rng)), 0.002);
  CHECK(std::abs(f.gyroBias().x() - bias.x()) < 2e-3);
  CHECK(std::abs(f.gyroBias().y() - bias.y()) < 2e-3);
  CHECK(tiltOf(f.rotation()).z() > std::cos(0.005));  // level within 5 mrad
  const double yaw = rpyFromRotation(f.rotation()).z();
  CHECK(std::abs(yaw - bias.z() * 120.0) < 0.05);  // yaw integrates its bias
  MESSAGE("gyro bias estimate " << f.gyroBias().transpose() << ", yaw drift " << yaw << " rad in 120 s");
  // The accelerometer is ignored when its magnitude is far from g (a kick).
  f.update(Vec3::Zero(), Vec3(0, 30, 9.81), 0.002);
  CHECK(f.accelTrust() == 0.0);
  CHECK_FALSE(f.update(Vec3(std::nan(""), 0, 0), accel, 0.002));
}
