// BaseStateEstimator on the A1: stationary calibration of gyro and
// accelerometer biases, velocity error and position drift standing and in
// a flight phase with and without the bias correction, heap freedom.
#include <doctest/doctest.h>

#include <random>

#include "alloc_counter.hpp"
#include "quadctl/control/controller.hpp"
#include "quadctl/estimation/base_state_estimator.hpp"
#include "quadctl/io/urdf.hpp"
#include "a1_stack.hpp"

using namespace quadctl;
using namespace quadctl::estimation;
using A1 = Model<4, 3>;
using Est = BaseStateEstimator<A1>;

namespace {
const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

struct Run {
  double vel_err = 0.0;   ///< max |v_est - v| after the first 0.2 s
  double pos_drift = 0.0; ///< |p_est - p| at the end
  double height_err = 0.0;
};

/// The A1 standing still at the nominal posture, level, yawed; IMU with
/// biases and white noise; `flight` s without contacts at the end.
Run standStill(Est& est, bool imu_quat, bool calibrate, double T, double flight, const Vec3& bg, const Vec3& ba,
               unsigned seed) {
  const A1& m = a1();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double dt = 0.002;
  const A1::ConfigVector q = control::nominalConfiguration(m, 0.30, control::nominalPosture<A1>());
  const Mat3 R = rotZ(0.7);
  const Quat quat(R);
  Eigen::Vector4d qv = quat.coeffs();
  const A1::JointVector qj = q.tail<12>();
  const Vec3 f_up = R.transpose() * Vec3(0, 0, 9.81);
  auto gyro = [&] { return Vec3(bg + 0.003 * Vec3(n(rng), n(rng), n(rng))); };
  auto accel = [&] { return Vec3(f_up + ba + 0.03 * Vec3(n(rng), n(rng), n(rng))); };
  if (calibrate) {
    est.calibrateBegin();
    bool done = false;
    for (int k = 0; k < 250 && !done; ++k) done = est.calibrateSample(gyro(), accel(), imu_quat ? &quat : nullptr);
    REQUIRE(done);
  }
  est.attitudeFilter().reset(imu_quat ? quat : Quat(R), est.attitudeFilter().gyroBias());
  est.reset(q[0], q[1]);
  Run r;
  std::array<bool, 4> stance{true, true, true, true};
  const int n_total = static_cast<int>((T + flight) / dt);
  for (int k = 0; k < n_total; ++k) {
    if (k * dt >= T) stance = {false, false, false, false};
    est.attitude(qv, imu_quat, gyro(), accel(), dt);
    est.kinematics(qj + 1e-4 * A1::JointVector::NullaryExpr([&] { return n(rng); }), A1::JointVector::Zero(), dt);
    REQUIRE(est.correct(stance, dt));
    if (k * dt > 0.2) r.vel_err = std::max(r.vel_err, est.v().head<3>().norm());
  }
  r.pos_drift = (est.q().head<3>() - q.head<3>()).norm();
  r.height_err = std::abs(est.q()[2] - q[2]);
  return r;
}

Est makeEst() {
  BaseStateParams<4> p;
  p.kf.ground_height = a1().foot_radius;
  return Est(a1(), p);
}
}  // namespace

TEST_CASE("base state: stationary calibration estimates gyro and accelerometer biases (IMU quaternion)") {
  Est est = makeEst();
  const Vec3 bg(0.01, -0.02, 0.005), ba(0.2, -0.15, 0.25);
  const Run r = standStill(est, true, true, 2.0, 0.0, bg, ba, 1);
  CHECK((est.diagnostics().gyro_bias - bg).norm() < 1e-3);
  CHECK((est.diagnostics().accel_bias - ba).norm() < 0.01);
  CHECK(est.diagnostics().calibrated);
  CHECK(r.vel_err < 0.01);
  CHECK(r.pos_drift < 0.005);
  CHECK(r.height_err < 0.003);
  CHECK(est.diagnostics().contacts == 4);
  MESSAGE("standing 2 s: velocity error " << r.vel_err << " m/s, drift " << r.pos_drift << " m");
}

TEST_CASE("base state: in flight the accelerometer bias integrates unless calibrated") {
  const Vec3 bg = Vec3::Zero(), ba(0.3, -0.2, 0.3);
  Est cal = makeEst(), raw = makeEst();
  const Run rc = standStill(cal, true, true, 1.0, 0.3, bg, ba, 2);
  const Run rr = standStill(raw, true, false, 1.0, 0.3, bg, ba, 2);
  MESSAGE("0.3 s flight: velocity error " << rc.vel_err << " m/s calibrated, " << rr.vel_err << " m/s not; drift "
                                          << rc.pos_drift << " / " << rr.pos_drift << " m");
  CHECK(rc.vel_err < 0.03);
  CHECK(rr.vel_err > 0.08);  // |ba| 0.47 m/s^2 over 0.3 s would be 0.14 m/s
  CHECK(rc.pos_drift < rr.pos_drift);
  // The position uncertainty grows without contacts (the reported drift bound).
  CHECK(cal.diagnostics().position_sigma.x() > 0.0);
  CHECK(cal.diagnostics().contacts == 0);
}

TEST_CASE("base state: attitude filter mode (no IMU quaternion) -- only the bias along gravity is observable") {
  Est est = makeEst();
  const Vec3 bg(0.004, -0.003, 0.002), ba(0.1, 0.0, 0.3);
  const Run r = standStill(est, false, true, 3.0, 0.0, bg, ba, 3);
  const Vec3 g_dir = (rotZ(0.7).transpose() * Vec3(0, 0, 9.81) + ba).normalized();
  CHECK(std::abs(est.diagnostics().accel_bias.dot(g_dir) - ba.dot(g_dir)) < 0.01);
  CHECK(r.vel_err < 0.02);
  CHECK(r.height_err < 0.005);
  CHECK_FALSE(est.diagnostics().from_imu_quaternion);
}

TEST_CASE("base state: attitude + kinematics + correction are heap-free") {
  Est est = makeEst();
  const A1::ConfigVector q = control::nominalConfiguration(a1(), 0.30, control::nominalPosture<A1>());
  const Eigen::Vector4d qv(0, 0, 0, 1);
  const A1::JointVector qj = q.tail<12>();
  std::array<bool, 4> c{true, false, false, true};
  long allocs = 0;
  {
    quadctl_test::NoHeapScope scope;
    for (int k = 0; k < 50; ++k) {
      est.attitude(qv, k % 2 == 0, Vec3(0.01, 0, 0), Vec3(0, 0, 9.81), 0.002);
      est.kinematics(qj, A1::JointVector::Zero(), 0.002);
      est.correct(c, 0.002);
    }
    allocs = scope.allocations();
  }
  CHECK(allocs == 0);
}

namespace {
/// Joint rates at which every foot of the A1 rolls without slipping while the
/// base moves at v_base (level, not rotating): the contact point of foot l,
/// centre - r z, at rest, its velocity v_centre + r w x (-z) from central
/// differences of the foot position and the foot link's rotation (not from
/// the velocity kinematics the estimator uses).
A1::JointVector rollingJointRates(const A1::ConfigVector& q, const Vec3& v_base) {
  const A1& m = a1();
  static Data<A1> d;
  const double h = 1e-6;
  auto contactVel = [&](const A1::JointVector& qd, int l) {
    A1::ConfigVector qp = q, qm = q;
    qp.head<3>() += h * v_base, qm.head<3>() -= h * v_base;
    qp.tail<12>() += h * qd, qm.tail<12>() -= h * qd;
    forwardKinematics(m, d, qp);
    const Vec3 cp = d.foot_pos[l];
    const Mat3 Rp = d.oMi[A1::footBody(l)].R;
    forwardKinematics(m, d, qm);
    const Vec3 vc = (cp - d.foot_pos[l]) / (2 * h);
    const Mat3 W = (Rp - d.oMi[A1::footBody(l)].R) / (2 * h) * d.oMi[A1::footBody(l)].R.transpose();
    const Vec3 w(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
    return Vec3(vc - m.foot_radius * w.cross(Vec3::UnitZ()));
  };
  A1::JointVector qd = A1::JointVector::Zero();
  for (int l = 0; l < 4; ++l) {  // contactVel is linear in qd: one 3x3 solve per leg
    const Vec3 f0 = contactVel(A1::JointVector::Zero(), l);
    Mat3 A;
    for (int j = 0; j < 3; ++j) {
      A1::JointVector e = A1::JointVector::Zero();
      e[3 * l + j] = 1.0;
      A.col(j) = contactVel(e, l) - f0;
    }
    qd.segment<3>(3 * l) = A.lu().solve(-f0);
  }
  return qd;
}

/// Max horizontal velocity error of the estimator on rolling feet, the base
/// speeding up from rest to 0.5 m/s in 0.1 s, then gliding for 0.2 s (after
/// 0.15 s); and the largest foot-centre travel with r times its link's turn.
struct Glide {
  double vel_err = 0.0;
  double moved = 0.0, rolled = 0.0;  ///< m, the foot with the largest travel
};
Glide rollingGlide(bool foot_rolling) {
  BaseStateParams<4> p;
  p.kf.ground_height = a1().foot_radius;
  p.foot_rolling = foot_rolling;
  Est est(a1(), p);
  const double dt = 0.002;
  A1::ConfigVector q = control::nominalConfiguration(a1(), 0.30, control::nominalPosture<A1>());
  static Data<A1> d;
  forwardKinematics(a1(), d, q);
  std::array<Vec3, 4> c0;
  std::array<Mat3, 4> R0;
  for (int l = 0; l < 4; ++l) c0[l] = d.foot_pos[l], R0[l] = d.oMi[A1::footBody(l)].R;
  est.attitudeFilter().reset(Quat::Identity(), Vec3::Zero());
  est.reset(q[0], q[1]);
  const std::array<bool, 4> stance{true, true, true, true};
  Glide g;
  auto speed = [](int k) { return 0.5 * std::min(1.0, k * 0.002 / 0.1); };
  for (int k = 0; k < 150; ++k) {
    const Vec3 vb(speed(k), 0.0, 0.0);
    const A1::JointVector qd = rollingJointRates(q, vb);
    const double ax = (speed(k + 1) - speed(k)) / dt;  // level: specific force (ax, 0, g)
    est.attitude(Eigen::Vector4d(0, 0, 0, 1), true, Vec3::Zero(), Vec3(ax, 0, 9.81), dt);
    est.kinematics(q.tail<12>(), qd, dt);
    REQUIRE(est.correct(stance, dt));
    if (k * dt >= 0.15) g.vel_err = std::max(g.vel_err, (est.v().head<2>() - vb.head<2>()).norm());
    q.head<3>() += dt * vb;
    q.tail<12>() += dt * qd;
  }
  forwardKinematics(a1(), d, q);
  for (int l = 0; l < 4; ++l) {
    const double moved = (d.foot_pos[l] - c0[l]).norm();
    if (moved > g.moved)
      g.moved = moved, g.rolled = a1().foot_radius * Eigen::AngleAxisd(d.oMi[A1::footBody(l)].R * R0[l].transpose()).angle();
  }
  return g;
}
}  // namespace

TEST_CASE("base state: feet rolling on their spheres do not bias the velocity (foot_rolling)") {
  const Glide roll = rollingGlide(true), point = rollingGlide(false);
  MESSAGE("0.5 m/s on rolling feet: velocity error " << roll.vel_err << " m/s with rolling, " << point.vel_err
          << " m/s as point feet; foot centres travelled " << roll.moved << " m, r x link turn " << roll.rolled
          << " m");
  // The construction: the centres travel r times the foot link's turn (the
  // contact points roll along the ground), up to the Euler step.
  CHECK(roll.moved > 0.005);
  CHECK(std::abs(roll.moved - roll.rolled) < 0.05 * roll.moved);
  // A point-foot filter reads the base slower by r w (w ~ 0.5 m/s / leg length).
  CHECK(point.vel_err > 0.02);
  CHECK(roll.vel_err < 0.2 * point.vel_err);
  CHECK(roll.vel_err < 0.005);
}
