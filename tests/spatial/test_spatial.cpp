#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include "quadctl/spatial/friction_pyramid.hpp"
#include "quadctl/spatial/inertia.hpp"
#include "test_models.hpp"

using namespace quadctl;
using quadctl_test::randomRotation;
using quadctl_test::randomVec;

TEST_CASE("skew is the cross product and unskew inverts it") {
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Vec3 a = randomVec(rng), b = randomVec(rng);
    CHECK((skew(a) * b - a.cross(b)).norm() < 1e-15);
    CHECK((unskew(skew(a)) - a).norm() < 1e-15);
  }
}

TEST_CASE("Exp is a rotation and Exp(Log(R)) = R, including near 0 and near pi") {
  std::mt19937 rng(2);
  for (int k = 0; k < 2000; ++k) {
    Vec3 w = randomVec(rng);
    const int mode = k % 4;
    if (mode == 0) w = w.normalized() * (M_PI - std::pow(10.0, -1.0 - 8.0 * (k % 97) / 97.0));
    if (mode == 1) w = w.normalized() * std::pow(10.0, -12.0 + 11.0 * (k % 89) / 89.0);
    if (mode == 2) w = w.normalized() * M_PI;
    const Mat3 R = expSO3(w);
    CHECK((R.transpose() * R - Mat3::Identity()).norm() < 1e-14);
    CHECK(R.determinant() == doctest::Approx(1.0).epsilon(1e-14));
    const Vec3 l = logSO3(R);
    CHECK(l.norm() <= M_PI + 1e-12);
    CHECK((expSO3(l) - R).norm() < 1e-12);
    if (w.norm() < M_PI - 1e-6) CHECK((l - w).norm() < 1e-9);
  }
  CHECK(logSO3(Mat3::Identity()).norm() == 0.0);
  // Exactly pi about x, y, z and a diagonal axis.
  for (const Vec3& a : {Vec3::UnitX().eval(), Vec3::UnitY().eval(), Vec3::UnitZ().eval(), Vec3(1, 1, 1).normalized().eval()}) {
    const Mat3 R = Eigen::AngleAxisd(M_PI, a).toRotationMatrix();
    CHECK((expSO3(logSO3(R)) - R).norm() < 1e-12);
    CHECK(logSO3(R).norm() == doctest::Approx(M_PI));
  }
}

TEST_CASE("Exp derivative: right Jacobian against finite differences") {
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Vec3 w = randomVec(rng, 2.0) * (k % 5 == 0 ? 1e-6 : 1.0);
    const Mat3 Jr = rightJacobianSO3(w);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = Vec3::Unit(i) * h;
      const Vec3 fd = (logSO3(expSO3(w).transpose() * expSO3(w + e)) -
                       logSO3(expSO3(w).transpose() * expSO3(w - e))) / (2 * h);
      CHECK((fd - Jr.col(i)).norm() < 1e-8);
    }
    CHECK((rightJacobianInvSO3(w) * Jr - Mat3::Identity()).norm() < 1e-10);
  }
}

TEST_CASE("Exp time derivative: d/dt Exp(w t) = Exp(w t) [w]x") {
  std::mt19937 rng(4);
  const Vec3 w = randomVec(rng, 3.0);
  const double t = 0.7, h = 1e-6;
  const Mat3 fd = (expSO3(w * (t + h)) - expSO3(w * (t - h))) / (2 * h);
  CHECK((fd - expSO3(w * t) * skew(w)).norm() < 1e-8);
}

TEST_CASE("quaternion <-> rotation round trip and sign convention") {
  std::mt19937 rng(5);
  for (int k = 0; k < 200; ++k) {
    const Mat3 R = randomRotation(rng);
    const Quat q = quatFromRotation(R);
    CHECK(q.w() >= 0.0);
    CHECK(std::abs(q.norm() - 1.0) < 1e-15);
    CHECK((rotationFromQuat(q) - R).norm() < 1e-14);
    const Vec3 rpy = rpyFromRotation(R);
    CHECK((rotationFromRpy(rpy) - R).norm() < 1e-12);
  }
}

TEST_CASE("shortest-arc quaternion: maps a onto b by the smallest angle, as Eigen's FromTwoVectors") {
  std::mt19937 rng(7);
  for (int k = 0; k < 300; ++k) {
    const Vec3 a = randomVec(rng), b = (k % 3 == 0 ? 10.0 : 0.1) * randomVec(rng);
    const Quat q = quatFromTwoVectors(a, b);
    CAPTURE(k);
    CHECK(std::abs(q.norm() - 1.0) < 1e-14);
    CHECK((q * a.normalized() - b.normalized()).norm() < 1e-12);
    // The smallest rotation: its angle is the angle between a and b.
    const double angle = 2.0 * std::atan2(q.vec().norm(), q.w());
    CHECK(angle == doctest::Approx(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0))).epsilon(1e-9));
    // The same rotation as Eigen's (which instantiates a JacobiSVD: kept out of the headers).
    CHECK(q.angularDistance(Quat::FromTwoVectors(a, b)) < 1e-9);
  }
  // Antiparallel (the robot upside down): a half turn about an axis orthogonal to a.
  for (const Vec3& a : {Vec3(0, 0, -1), Vec3(1, 2, 3), Vec3(-1e-3, 0, 0)}) {
    const Quat q = quatFromTwoVectors(a, -a);
    CHECK(std::abs(q.w()) < 1e-12);
    CHECK(std::abs(q.vec().dot(a)) < 1e-12 * a.norm());
    CHECK((q * a + a).norm() < 1e-12 * a.norm());
  }
  // Nearly antiparallel: still a unit quaternion mapping a onto b.
  const Vec3 a(0, 0, 1), b(1e-9, 0, -1);
  CHECK((quatFromTwoVectors(a, b) * a - b.normalized()).norm() < 1e-8);
  // Degenerate input: identity, never NaN.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(quatFromTwoVectors(Vec3::Zero(), Vec3::UnitZ()).isApprox(Quat::Identity()));
  CHECK(quatFromTwoVectors(Vec3(nan, 0, 0), Vec3::UnitZ()).isApprox(Quat::Identity()));
  CHECK(quatFromTwoVectors(Vec3::UnitX(), Vec3(0, std::numeric_limits<double>::infinity(), 0)).isApprox(Quat::Identity()));
}

TEST_CASE("SE3 composition, inverse and the SE(3) exponential") {
  std::mt19937 rng(6);
  const SE3 A(randomRotation(rng), randomVec(rng)), B(randomRotation(rng), randomVec(rng));
  const Vec3 x = randomVec(rng);
  CHECK(((A * B).act(x) - A.act(B.act(x))).norm() < 1e-14);
  CHECK((A.inverse().act(A.act(x)) - x).norm() < 1e-14);
  CHECK((A.actInv(x) - A.inverse().act(x)).norm() < 1e-14);
  // expSE3 against a fine Euler integration of a constant body twist.
  const Vec3 w = randomVec(rng, 2.0), v = randomVec(rng, 1.0);
  SE3 X;
  const int n = 200000;
  const double dt = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    X.p += X.R * v * dt;
    X.R = X.R * expSO3(w * dt);
  }
  const SE3 E = expSE3(w, v);
  CHECK((E.R - X.R).norm() < 1e-9);
  CHECK((E.p - X.p).norm() < 1e-5);  // first-order Euler error ~ dt
  CHECK((expSE3(w * 1e-9, v).p - v).norm() < 1e-8);
}

TEST_CASE("spatial transforms are consistent with the 6x6 Plucker matrices and power") {
  std::mt19937 rng(7);
  const SE3 X(randomRotation(rng), randomVec(rng));
  const Motion m(randomVec(rng), randomVec(rng));
  const Force f(randomVec(rng), randomVec(rng));
  CHECK((toVector(actMotion(X, m)) - motionMatrix(X) * toVector(m)).norm() < 1e-14);
  const Motion back = actInvMotion(X, actMotion(X, m));
  CHECK((toVector(back) - toVector(m)).norm() < 1e-14);
  // Power is frame independent.
  CHECK(actForce(X, f).dot(actMotion(X, m)) == doctest::Approx(f.dot(m)).epsilon(1e-13));
  CHECK((toVector(actInvForce(X, actForce(X, f))) - toVector(f)).norm() < 1e-14);
  // Cross products: m x* is minus the transpose of m x (Featherstone 2.34).
  const Motion m2(randomVec(rng), randomVec(rng));
  CHECK(crossForce(m, f).dot(m2) == doctest::Approx(-f.dot(crossMotion(m, m2))).epsilon(1e-13));
}

TEST_CASE("spatial inertia: matrix form, transform and parallel-axis sum") {
  std::mt19937 rng(8);
  const Inertia I(2.5, randomVec(rng, 0.1), quadctl_test::randomInertiaTensor(rng, 0.1));
  const Motion m(randomVec(rng), randomVec(rng));
  CHECK((toVector(I * m) - I.matrix() * toVector(m)).norm() < 1e-13);
  const SE3 X(randomRotation(rng), randomVec(rng));
  // Kinetic energy is frame independent.
  const Inertia IX = actInertia(X, I);
  const Motion mX = actMotion(X, m);
  CHECK((IX * mX).dot(mX) == doctest::Approx((I * m).dot(m)).epsilon(1e-12));
  // Matrix transform rule: I_A = X^-T I_B X^-1.
  const Eigen::Matrix<double, 6, 6> Xm = motionMatrix(X);
  CHECK((IX.matrix() - Xm.inverse().transpose() * I.matrix() * Xm.inverse()).norm() < 1e-12);
  // Sum of inertias equals the sum of matrices.
  const Inertia J(1.5, randomVec(rng, 0.3), quadctl_test::randomInertiaTensor(rng, 0.05));
  CHECK(((I + J).matrix() - I.matrix() - J.matrix()).norm() < 1e-12);
}

TEST_CASE("friction pyramid: its rows, violation() and clip() describe the same set") {
  const FrictionPyramid py{0.5, 2.0, 100.0};
  Eigen::Matrix<double, FrictionPyramid::kRows, 3> C = Eigen::Matrix<double, FrictionPyramid::kRows, 3>::Zero();
  Eigen::Matrix<double, FrictionPyramid::kRows, 1> lo, hi;
  lo.setConstant(-std::numeric_limits<double>::infinity());
  hi.setConstant(std::numeric_limits<double>::infinity());
  py.writeRows(C, lo, hi, 0, 0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 f(60.0 * u(rng), 60.0 * u(rng), 60.0 + 70.0 * u(rng));
    const Eigen::Matrix<double, FrictionPyramid::kRows, 1> c = C * f;
    double row_violation = -std::numeric_limits<double>::infinity();
    for (int r = 0; r < FrictionPyramid::kRows; ++r)
      row_violation = std::max(row_violation, std::max(lo[r] - c[r], c[r] - hi[r]));
    // Every face row is |f_t| - mu f_z (unit normal in f_t); the last f_z itself.
    CHECK(row_violation == doctest::Approx(py.violation(f)).epsilon(1e-12));
    CHECK(py.contains(f) == (std::abs(f.x()) <= 0.5 * f.z() && std::abs(f.y()) <= 0.5 * f.z() && f.z() >= 2.0 &&
                             f.z() <= 100.0));
    inside += py.contains(f);
    const Vec3 p = py.clip(f);
    CHECK(py.contains(p, 1e-12));
    CHECK((py.clip(p) - p).norm() == 0.0);  // a projection: inside stays put
    if (py.contains(f)) CHECK((p - f).norm() == 0.0);
  }
  CHECK(inside > 100);  // both sides of the boundary were sampled
  CHECK(inside < 1900);
  // Non-finite components: a finite point inside.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 p = py.clip(Vec3(nan, 1.0, nan));
  CHECK(p.allFinite());
  CHECK(py.contains(p));
  CHECK(std::isnan(py.violation(Vec3(0.0, 0.0, nan))));
  CHECK_FALSE(py.contains(Vec3(nan, 0.0, 10.0)));
}
