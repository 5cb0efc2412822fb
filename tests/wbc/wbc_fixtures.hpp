#pragma once
// Shared fixtures of the WBC tests: the A1 from its URDF, random states near
// the nominal stance, references built from them.
#include <random>
#include <string>

#include "quadctl/io/urdf.hpp"
#include "quadctl/wbc/whole_body_controller.hpp"
#include "test_models.hpp"

namespace wbc_test {
using namespace quadctl;
using A1 = Model<4, 3>;

inline const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

/// Nominal stance: base at 0.30 m, (hip, thigh, calf) = (0, 0.8, -1.6).
inline A1::JointVector nominalJoints() {
  A1::JointVector j;
  for (int l = 0; l < 4; ++l) j.segment<3>(3 * l) = Vec3(0.0, 0.8, -1.6);
  return j;
}
inline A1::ConfigVector nominalQ(const A1& m) {
  A1::ConfigVector q = neutralConfiguration(m);
  q[2] = 0.30;
  q.tail<12>() = nominalJoints();
  return q;
}

/// The A1 near its nominal stance: joints +-dq, base tilted up to tilt rad,
/// velocities up to vs (base) and 4 vs (joints).
inline void randomNearNominal(const A1& m, std::mt19937& rng, A1::ConfigVector& q, A1::TangentVector& v,
                              double dq = 0.3, double tilt = 0.2, double vs = 0.5) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q = nominalQ(m);
  for (int i = 0; i < A1::nj; ++i) q[7 + i] += dq * u(rng);
  q.head<3>() += Vec3(0.1 * u(rng), 0.1 * u(rng), 0.02 * u(rng));
  const Mat3 R = expSO3(tilt * Vec3(u(rng), u(rng), u(rng)));
  setBaseQuaternion<A1>(q, Quat(R));
  for (int i = 0; i < A1::nv; ++i) v[i] = (i < 6 ? vs : 4.0 * vs) * u(rng);
}

/// A reference near the current state: small offsets, planner-like forces
/// (m g shared by the stance feet plus a lateral part inside the pyramid).
inline wbc::WbcReference<4> nearbyReference(const A1& m, const Data<A1>& d, const std::array<bool, 4>& stance,
                                            std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  wbc::WbcReference<4> r;
  r.com_pos = d.com + scale * Vec3(0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng));
  r.com_vel = scale * Vec3(0.2 * u(rng), 0.2 * u(rng), 0.05 * u(rng));
  r.com_acc = scale * Vec3(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
  r.R = d.oMb.R * expSO3(scale * 0.05 * Vec3(u(rng), u(rng), u(rng)));
  r.omega = scale * Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
  r.omega_dot = scale * Vec3(u(rng), u(rng), u(rng));
  r.stance = stance;
  int nc = 0;
  for (bool s : stance) nc += s;
  const double fz = nc > 0 ? m.totalMass() * 9.81 / nc : 0.0;
  for (int l = 0; l < 4; ++l) {
    r.foot_pos[l] = d.foot_pos[l] + scale * Vec3(0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng));
    r.foot_vel[l] = scale * Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    r.foot_acc[l] = scale * Vec3(2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng));
    r.force[l] = stance[l] ? Vec3(0.2 * fz * u(rng), 0.2 * fz * u(rng), fz * (1.0 + 0.2 * u(rng))) : Vec3::Zero();
  }
  return r;
}

inline std::array<std::array<bool, 4>, 6> stanceSets() {
  return {{{true, true, true, true},
           {true, false, false, true},
           {false, true, true, false},
           {true, true, true, false},
           {true, false, false, false},
           {false, false, false, false}}};
}

}  // namespace wbc_test
