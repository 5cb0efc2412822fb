// Body motion reference, eqs. 6-9.
#include <cmath>
#include <doctest/doctest.h>

#include <limits>

#include "quadctl/planner/body_reference.hpp"

using namespace quadctl;
using namespace quadctl::planner;

// A named namespace around the file: its helpers do not collide with the
// other files' of this test in a unity build (CMAKE_UNITY_BUILD, CI).
namespace body_reference_test {
namespace {
constexpr double kDt = 0.002;
BodyReferenceParams unlimited() {
  BodyReferenceParams p;
  p.max_lin_acc = Vec3(1e9, 1e9, 0.0);
  p.max_ang_acc = Vec3::Constant(1e9);
  p.reanchor_position = 1e9;
  p.reanchor_orientation = 1e9;
  return p;
}
double orthoError(const Mat3& R) { return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(); }
}  // namespace

TEST_CASE("body reference: a constant planar twist follows the exact SE(3) exponential") {
  BodyReference ref(unlimited());
  const Vec3 p0(0.3, -0.2, 0.0);
  const double yaw0 = 0.7;
  ref.reset(p0, rotZ(yaw0));
  const Vec3 v(0.6, 0.2, 0.0), w(0.0, 0.0, 0.9);
  const SE3 X0(rotZ(yaw0), Vec3(p0.x(), p0.y(), ref.height()));
  double worst_p = 0.0, worst_R = 0.0, worst_v = 0.0, worst_w = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    ref.update(kDt, v, w, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()), Mat3::Identity());
    const double t = k * kDt;
    const SE3 X = X0 * expSE3(w * t, v * t);
    worst_p = std::max(worst_p, (ref.state().pos - X.p).norm());
    worst_R = std::max(worst_R, (ref.state().R - X.R).norm());
    worst_v = std::max(worst_v, (ref.state().vel - X.R * v).norm());
    worst_w = std::max(worst_w, (ref.state().omega - X.R * w).norm());
  }
  CHECK(worst_p < 1e-10);
  CHECK(worst_R < 1e-10);
  CHECK(worst_v < 1e-10);
  CHECK(worst_w < 1e-12);
  // Centripetal acceleration of the circular path: a = w x v (world).
  const Vec3 a_exact = ref.state().omega.cross(ref.state().vel);
  CHECK((ref.state().acc - a_exact).norm() < 1e-9);
  CHECK(ref.state().pos.z() == doctest::Approx(ref.height()));
}

TEST_CASE("body reference: a constant angular twist gives R0 Exp(w t)") {
  BodyReference ref(unlimited());
  ref.reset(Vec3::Zero(), Mat3::Identity());
  const Vec3 w(0.3, -0.2, 1.1);
  for (int k = 1; k <= 500; ++k) {  // 1 s: tilt stays below max_tilt
    ref.update(kDt, Vec3::Zero(), w, Vec3::Zero(), Mat3::Identity());
  }
  CHECK((ref.state().R - expSO3(w * 1.0)).norm() < 1e-10);
  CHECK((ref.state().pos.head<2>()).norm() < 1e-15);  // twisting in place keeps the CoM
}

TEST_CASE("body reference: orientation stays orthonormal over 10^6 steps") {
  BodyReferenceParams p = unlimited();
  p.max_tilt = 10.0;  // let it tumble freely: all axes, never clamped
  BodyReference ref(p);
  ref.reset(Vec3::Zero(), Mat3::Identity());
  const Vec3 w(1.7, -2.3, 2.1);
  double worst = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    ref.update(kDt, Vec3(0.5, 0.1, 0.0), w, Vec3::Zero(), Mat3::Identity());
    if (k % 1000 == 0) worst = std::max(worst, orthoError(ref.state().R));
  }
  worst = std::max(worst, orthoError(ref.state().R));
  CHECK(worst < 1e-14);
  CHECK(ref.state().R.determinant() == doctest::Approx(1.0).epsilon(1e-14));
}

TEST_CASE("body reference: speed and acceleration limits, tilt limit") {
  BodyReferenceParams p;
  BodyReference ref(p);
  ref.reset(Vec3::Zero(), Mat3::Identity());
  ref.update(kDt, Vec3(5.0, -3.0, 1.0), Vec3(0.0, 0.0, 9.0), Vec3::Zero(), Mat3::Identity());
  CHECK(ref.flags().command_clamped);
  CHECK(ref.flags().accel_limited);
  // One tick of the acceleration limit.
  CHECK(ref.state().v_body.x() == doctest::Approx(p.max_lin_acc.x() * kDt));
  CHECK(ref.state().v_body.y() == doctest::Approx(-p.max_lin_acc.y() * kDt));
  CHECK(ref.state().v_body.z() == 0.0);
  for (int k = 0; k < 2000; ++k)
    ref.update(kDt, Vec3(5.0, -3.0, 1.0), Vec3(0.0, 0.0, 9.0), ref.state().pos, ref.state().R);
  CHECK(ref.state().v_body.x() == doctest::Approx(p.max_lin_vel.x()));
  CHECK(ref.state().v_body.y() == doctest::Approx(-p.max_lin_vel.y()));
  CHECK(ref.state().w_body.z() == doctest::Approx(p.max_ang_vel.z()));
  CHECK(ref.state().pos.z() == doctest::Approx(ref.height()));  // height held, v_cmd.z ignored
  // Acceleration feed-forward never exceeds the limit during the ramp.
  BodyReference r2(p);
  r2.reset(Vec3::Zero(), Mat3::Identity());
  double amax = 0.0;
  for (int k = 0; k < 1000; ++k) {
    r2.update(kDt, Vec3(1.0, 0.0, 0.0), Vec3::Zero(), r2.state().pos, r2.state().R);
    amax = std::max(amax, r2.state().acc.norm());
  }
  CHECK(amax == doctest::Approx(p.max_lin_acc.x()));
  CHECK(r2.state().vel.x() == doctest::Approx(1.0));
  CHECK_FALSE(r2.flags().accel_limited);
  CHECK_FALSE(r2.flags().command_clamped);
  // Roll command: the reference tilts up to max_tilt and stops there.
  BodyReference r3(p);
  r3.reset(Vec3::Zero(), Mat3::Identity());
  bool clamped = false;
  for (int k = 0; k < 1000; ++k) {
    r3.update(kDt, Vec3::Zero(), Vec3(2.0, 0.0, 0.0), r3.state().pos, r3.state().R);
    clamped = clamped || r3.flags().command_clamped;
  }
  CHECK(clamped);
  CHECK(rpyFromRotation(r3.state().R).x() == doctest::Approx(p.max_tilt).epsilon(1e-9));
  CHECK(r3.state().omega.norm() < 1e-12);
}

TEST_CASE("body reference: non-finite commands are rejected safely") {
  BodyReference ref;
  ref.reset(Vec3(1.0, 2.0, 0.3), rotZ(0.4));
  for (int k = 0; k < 500; ++k) ref.update(kDt, Vec3(0.5, 0.0, 0.0), Vec3::Zero(), ref.state().pos, ref.state().R);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double v_before = ref.state().v_body.x();
  ref.update(kDt, Vec3(nan, 0.0, 0.0), Vec3::Zero(), ref.state().pos, ref.state().R);
  CHECK(ref.flags().command_rejected);
  CHECK(ref.state().pos.allFinite());
  CHECK(ref.state().R.allFinite());
  CHECK(ref.state().vel.allFinite());
  CHECK(ref.state().acc.allFinite());
  // Treated as a stop: decelerates at the limit, no jump.
  CHECK(ref.state().v_body.x() == doctest::Approx(v_before - ref.params().max_lin_acc.x() * kDt));
  ref.update(kDt, Vec3::Zero(), Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0), ref.state().pos,
             ref.state().R);
  CHECK(ref.flags().command_rejected);
  CHECK(ref.state().omega.allFinite());
  ref.update(kDt, Vec3(0.5, 0.0, 0.0), Vec3::Zero(), ref.state().pos, ref.state().R);
  CHECK_FALSE(ref.flags().command_rejected);
  // Non-finite measurement: no re-anchoring, reference unaffected.
  ref.update(kDt, Vec3(0.5, 0.0, 0.0), Vec3::Zero(), Vec3::Constant(nan), Mat3::Constant(nan));
  CHECK_FALSE(ref.flags().reanchored);
  CHECK(ref.state().pos.allFinite());
}

TEST_CASE("body reference: re-anchoring to the measured state beyond the bounds") {
  BodyReferenceParams p;
  BodyReference ref(p);
  ref.reset(Vec3::Zero(), Mat3::Identity());
  const double r = p.reanchor_position;
  // Within bounds: the reference stays put.
  ref.update(kDt, Vec3::Zero(), Vec3::Zero(), Vec3(0.9 * r, 0.0, 0.25), rotZ(0.5));
  CHECK_FALSE(ref.flags().reanchored);
  CHECK(ref.state().pos.x() == doctest::Approx(0.0));
  // Beyond the position bound: dragged along the line to the measurement
  // until it is exactly r behind; height stays nominal.
  const Vec3 m(0.4, -0.3, 0.2);  // 0.5 m away, direction (0.8, -0.6)
  ref.update(kDt, Vec3::Zero(), Vec3::Zero(), m, Mat3::Identity());
  CHECK(ref.flags().reanchored);
  CHECK(ref.state().pos.x() == doctest::Approx(0.4 - 0.8 * r));
  CHECK(ref.state().pos.y() == doctest::Approx(-0.3 + 0.6 * r));
  CHECK(std::hypot(m.x() - ref.state().pos.x(), m.y() - ref.state().pos.y()) == doctest::Approx(r));
  CHECK(ref.state().pos.z() == doctest::Approx(ref.height()));
  // Back within r: no further move.
  const Vec3 before = ref.state().pos;
  ref.update(kDt, Vec3::Zero(), Vec3::Zero(), Vec3(m.x() - 0.01, m.y(), m.z()), Mat3::Identity());
  CHECK_FALSE(ref.flags().reanchored);
  CHECK(ref.state().pos.x() == doctest::Approx(before.x()));
  // Beyond the orientation bound: heading snaps to the measured yaw.
  ref.update(kDt, Vec3::Zero(), Vec3::Zero(), ref.state().pos, rotZ(1.0));
  CHECK(ref.flags().reanchored);
  CHECK(yawOf(ref.state().R) == doctest::Approx(1.0));
  ref.update(kDt, Vec3::Zero(), Vec3::Zero(), ref.state().pos, rotZ(1.0));
  CHECK_FALSE(ref.flags().reanchored);
}

}  // namespace body_reference_test
