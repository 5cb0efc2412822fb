// The Unitree Go2: Unitree's own go2_description.urdf (rotor, head, sensor
// and foot links, some massless, meshes) loaded as it is, checked against
// figures computed here by hand from the file's numbers; and the project's
// models/go2/go2.urdf (bodies merged) giving the same dynamics.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "quadctl/io/urdf.hpp"
#include "quadctl/quadctl.hpp"

using namespace quadctl;

namespace {

using Go2 = Model<4, 3>;
const std::string kProjectGo2 = std::string(QUADCTL_MODEL_DIR) + "/go2/go2.urdf";
const std::string kSharedGo2 = std::string(QUADCTL_SHARED_DIR) + "/models/unitree_go2/go2_description.urdf";

bool haveShared() {
  if (std::ifstream(kSharedGo2).good()) return true;
  MESSAGE("SKIPPED: Unitree's Go2 URDF not found at " << kSharedGo2);
  return false;
}

// ---- figures from go2_description.urdf, by hand ------------------------------
// Hip joint origins (+-0.1934, +-0.0465, 0); thigh joint (0, +-0.0955, 0) in
// the hip; calf joint (0, 0, -0.213) in the thigh; FL_foot_joint (0, 0, -0.213)
// in the calf; the foot sphere (radius 0.022) is centred at (-0.002, 0, 0) in
// the foot link, and that centre is the model's foot point.
constexpr double kHipX = 0.1934, kHipY = 0.0465, kThighY = 0.0955, kThigh = 0.213, kCalf = 0.213;
constexpr double kSphereX = -0.002;

double sx(int l) { return l < 2 ? 1.0 : -1.0; }  // FL, FR front
double sy(int l) { return l % 2 == 0 ? 1.0 : -1.0; }  // FL, RL left

/// Foot point in the base frame for joint angles (a, b, c) of leg l:
/// p = hip + Rx(a) [ (0, sy 0.0955, 0) + Ry(b) ( (0, 0, -0.213) + Ry(c) (-0.002, 0, -0.213) ) ].
Vec3 footByHand(int l, double a, double b, double c) {
  // Ry(t) (x, 0, z) = (x cos t + z sin t, 0, -x sin t + z cos t)
  const double fx = kSphereX * std::cos(c) + (-kCalf) * std::sin(c);
  const double fz = -kSphereX * std::sin(c) + (-kCalf) * std::cos(c);
  const double kx = fx, kz = fz - kThigh;  // + calf joint origin, thigh frame
  const double X = kx * std::cos(b) + kz * std::sin(b);
  const double Z = -kx * std::sin(b) + kz * std::cos(b);
  const double Y = sy(l) * kThighY;
  // Rx(a) (X, Y, Z) = (X, Y cos a - Z sin a, Y sin a + Z cos a)
  return Vec3(sx(l) * kHipX + X, sy(l) * kHipY + Y * std::cos(a) - Z * std::sin(a),
              Y * std::sin(a) + Z * std::cos(a));
}

void checkAgainstFile(const UrdfModel<4, 3>& u) {
  const Go2& M = u.model;
  CHECK(u.legs_from_names);
  CHECK(u.base_link == "base");
  CHECK(u.leg_names == std::array<std::string, 4>{"FL", "FR", "RL", "RR"});
  CHECK(u.foot_names == std::array<std::string, 4>{"FL_foot", "FR_foot", "RL_foot", "RR_foot"});
  const char* legs[4] = {"FL", "FR", "RL", "RR"};
  const char* parts[3] = {"hip", "thigh", "calf"};
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 3; ++k)
      CHECK(u.joint_names[static_cast<size_t>(3 * l + k)] == std::string(legs[l]) + "_" + parts[k] + "_joint");

  // Every <mass> of the file: base 6.921, Head_upper and Head_lower 0.001,
  // imu and radar 0; per leg hip 0.678, thigh 1.152, calf 0.154, foot 0.04,
  // three rotors 0.089.
  const double leg = 0.678 + 1.152 + 0.154 + 0.04 + 3 * 0.089;
  CHECK(M.totalMass() == doctest::Approx(6.921 + 0.002 + 4 * leg).epsilon(1e-13));
  CHECK(M.totalMass() == doctest::Approx(16.087).epsilon(1e-13));
  // Merged bodies: the hip rotors are bolted to the base, the thigh rotor to
  // the hip, the calf rotor to the thigh, the foot to the calf.
  CHECK(M.base_inertia.m == doctest::Approx(6.921 + 0.002 + 4 * 0.089).epsilon(1e-13));
  for (int l = 0; l < 4; ++l) {
    CHECK(M.body_inertia[3 * l + 0].m == doctest::Approx(0.678 + 0.089).epsilon(1e-13));
    CHECK(M.body_inertia[3 * l + 1].m == doctest::Approx(1.152 + 0.089).epsilon(1e-13));
    CHECK(M.body_inertia[3 * l + 2].m == doctest::Approx(0.154 + 0.04).epsilon(1e-13));
    CHECK((M.hipPosition(l) - Vec3(sx(l) * kHipX, sy(l) * kHipY, 0)).norm() < 1e-15);
    CHECK((M.foot_offset[l] - Vec3(kSphereX, 0, -kCalf)).norm() < 1e-15);
    CHECK((M.joint_axis[3 * l + 0] - Vec3::UnitX()).norm() < 1e-15);
    CHECK((M.joint_axis[3 * l + 1] - Vec3::UnitY()).norm() < 1e-15);
    CHECK((M.joint_axis[3 * l + 2] - Vec3::UnitY()).norm() < 1e-15);
    // Limits: hip +-1.0472; thigh -1.5708..3.4907 (front), -0.5236..4.5379
    // (rear); calf -2.7227..-0.83776. Effort 23.7, 23.7, 45.43 N m; velocity
    // 30.1, 30.1, 15.70 rad/s.
    CHECK(M.q_min[3 * l + 0] == -1.0472);
    CHECK(M.q_max[3 * l + 0] == 1.0472);
    CHECK(M.q_min[3 * l + 1] == (l < 2 ? -1.5708 : -0.5236));
    CHECK(M.q_max[3 * l + 1] == (l < 2 ? 3.4907 : 4.5379));
    CHECK(M.q_min[3 * l + 2] == -2.7227);
    CHECK(M.q_max[3 * l + 2] == -0.83776);
    CHECK(M.tau_max[3 * l + 0] == 23.7);
    CHECK(M.tau_max[3 * l + 1] == 23.7);
    CHECK(M.tau_max[3 * l + 2] == 45.43);
    CHECK(M.v_max[3 * l + 0] == 30.1);
    CHECK(M.v_max[3 * l + 1] == 30.1);
    CHECK(M.v_max[3 * l + 2] == 15.70);
  }
  CHECK(M.foot_radius == 0.022);

  // FL hip body = FL_hip (0.678 at (-0.0054, 0.00194, -0.000105)) + FL_thigh_rotor
  // (0.089 at (0, -0.00015, 0), point-like inertia 1.11842e-4 / 5.9647e-5 about x / y, z).
  const Inertia& hip = M.body_inertia[0];
  const Vec3 c1(-0.0054, 0.00194, -0.000105), c2(0.0, -0.00015, 0.0);
  const Vec3 c = (0.678 * c1 + 0.089 * c2) / 0.767;
  CHECK((hip.c - c).norm() < 1e-12);  // go2.urdf has 12 significant digits
  Mat3 I1, I2;
  I1 << 0.00048, -3.01e-06, 1.11e-06, -3.01e-06, 0.000884, -1.42e-06, 1.11e-06, -1.42e-06, 0.000596;
  I2 = Vec3(0.000059647, 0.000111842, 0.000059647).asDiagonal();
  auto pa = [](double m, const Vec3& d) { return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
  CHECK((hip.Ic - (I1 + I2 + pa(0.678, c1 - c) + pa(0.089, c2 - c))).norm() < 1e-12);

  // Foot positions, base at the origin, level: q = 0 and a bent posture per leg.
  Data<Go2> d;
  Go2::ConfigVector q = neutralConfiguration(M);
  forwardKinematics(M, d, q);
  // q = 0, by hand: x = +-0.1934 - 0.002, y = +-(0.0465 + 0.0955), z = -(0.213 + 0.213).
  const Vec3 fl0(0.1914, 0.142, -0.426), rr0(-0.1954, -0.142, -0.426);
  CHECK((d.foot_pos[0] - fl0).norm() < 1e-12);
  CHECK((d.foot_pos[3] - rr0).norm() < 1e-12);
  for (int l = 0; l < 4; ++l) CHECK((d.foot_pos[l] - footByHand(l, 0, 0, 0)).norm() < 1e-12);
  const double bent[4][3] = {{0.1, 0.8, -1.5}, {-0.2, 1.1, -2.2}, {0.3, 0.5, -1.0}, {-0.05, 1.4, -2.6}};
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 3; ++k) q[7 + 3 * l + k] = bent[l][k];
  forwardKinematics(M, d, q);
  for (int l = 0; l < 4; ++l) {
    CAPTURE(l);
    CHECK((d.foot_pos[l] - footByHand(l, bent[l][0], bent[l][1], bent[l][2])).norm() < 1e-12);
  }
  // One worked through with numbers: FR at (a, b, c) = (-0.2, 1.1, -2.2).
  // Calf: Ry(-2.2) (-0.002, 0, -0.213) = (-0.002 cos2.2 + 0.213 sin2.2, 0,
  // -0.002 sin2.2 + 0.213 cos2.2) = (0.173387, 0, 0.123734); + (0, 0, -0.213)
  // = (0.173387, 0, -0.089266). Ry(1.1): x = 0.173387 cos1.1 - 0.089266 sin1.1
  // = -0.000907, z = -0.173387 sin1.1 - 0.089266 cos1.1 = -0.195014. Rx(-0.2)
  // of (-0.000907, -0.0955, -0.195014): y = -0.0955 cos0.2 - 0.195014 sin0.2
  // = -0.132339, z = 0.0955 sin0.2 - 0.195014 cos0.2 = -0.172154; + hip
  // (0.1934, -0.0465, 0).
  CHECK((d.foot_pos[1] - Vec3(0.192493, -0.178839, -0.172154)).norm() < 2e-6);
}

/// A random state: base pose and twist, joints inside their limits.
void randomState(const Go2& M, std::mt19937& rng, Go2::ConfigVector& q, Go2::TangentVector& v) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.0, 1.0);
  q = neutralConfiguration(M);
  q.head<3>() = Vec3(u(rng), u(rng), 0.3 + 0.1 * u(rng));
  setBaseQuaternion<Go2>(q, Quat(u(rng), u(rng), u(rng), u(rng)).normalized());
  for (int i = 0; i < Go2::nj; ++i) q[7 + i] = M.q_min[i] + w(rng) * (M.q_max[i] - M.q_min[i]);
  for (int i = 0; i < Go2::nv; ++i) v[i] = 2.0 * u(rng);
}

}  // namespace

TEST_CASE("Unitree Go2 URDF loads as it is into Model<4,3>, matching figures by hand") {
  if (!haveShared()) return;
  const auto u = loadUrdf<4, 3>(kSharedGo2);
  CHECK(u.robot_name == "go2_description");
  checkAgainstFile(u);
}

TEST_CASE("project Go2 URDF loads into Model<4,3>, matching the same figures") {
  const auto u = loadUrdf<4, 3>(kProjectGo2);
  CHECK(u.robot_name == "go2");
  checkAgainstFile(u);
}

TEST_CASE("project and Unitree Go2 files give the same M, h, feet and Jacobians") {
  if (!haveShared()) return;
  const Go2 a = loadUrdf<4, 3>(kProjectGo2).model;
  const Go2 b = loadUrdf<4, 3>(kSharedGo2).model;
  std::mt19937 rng(12);
  Data<Go2> da, db;
  Go2::ConfigVector q;
  Go2::TangentVector v;
  for (int trial = 0; trial < 20; ++trial) {
    CAPTURE(trial);
    randomState(a, rng, q, v);
    crba(a, da, q);
    crba(b, db, q);
    CHECK((da.M - db.M).cwiseAbs().maxCoeff() <= 1e-9);
    nonLinearEffects(a, da, q, v);
    nonLinearEffects(b, db, q, v);
    CHECK((da.h - db.h).cwiseAbs().maxCoeff() <= 1e-9);
    forwardKinematics(a, da, q, v);
    forwardKinematics(b, db, q, v);
    computeFootJacobians(a, da);
    computeFootJacobians(b, db);
    for (int l = 0; l < 4; ++l) {
      CHECK((da.foot_pos[l] - db.foot_pos[l]).cwiseAbs().maxCoeff() <= 1e-9);
      CHECK((da.J_foot[l] - db.J_foot[l]).cwiseAbs().maxCoeff() <= 1e-9);
    }
    // Not trivially equal: the base block of M is the total mass.
    CHECK(da.M(0, 0) == doctest::Approx(16.087).epsilon(1e-12));
  }
}
