// Contact-force QP, eqs. 17-28.
#include <doctest/doctest.h>

#include <limits>
#include <random>

#include "quadctl/planner/contact_force.hpp"
#include "quadctl/planner/foothold.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::planner;

// A named namespace around the file: its helpers do not collide with the
// other files' of this test in a unity build (CMAKE_UNITY_BUILD, CI).
namespace contact_force_test {
namespace {
constexpr double kDt = 0.002;
constexpr double kH = 0.30;

MeasuredState<4> standing(const Vec3& com = Vec3(0, 0, kH)) {
  MeasuredState<4> m;
  m.com_pos = com;
  const auto l = a1HipOffsets();
  for (int i = 0; i < 4; ++i) m.foot_pos[i] = Vec3(l[i].x(), l[i].y(), 0.0);
  return m;
}
BodyReferenceState referenceAt(const MeasuredState<4>& m) {
  BodyReferenceState d;
  d.pos = m.com_pos;
  d.vel = m.com_vel;
  d.R = m.R;
  d.omega = m.omega;
  return d;
}
void netWrench(const MeasuredState<4>& m, const ContactForceResult<4>& r, Vec3& F, Vec3& tau) {
  F.setZero();
  tau.setZero();
  for (int i = 0; i < 4; ++i) {
    F += r.force[i];
    tau += (m.foot_pos[i] - m.com_pos).cross(r.force[i]);
  }
}
bool insidePyramid(const Vec3& f, const ContactForceParams& p, double tol = 1e-9) {
  return f.z() >= p.f_min - tol && f.z() <= p.f_max + tol && std::abs(f.x()) <= p.mu * f.z() + tol &&
         std::abs(f.y()) <= p.mu * f.z() + tol;
}
const std::array<bool, 4> kAll{true, true, true, true};
}  // namespace

TEST_CASE("contact forces: standing with zero error carries m g with zero moment about the CoM") {
  ContactForcePlanner<4> cf;
  const double mg = cf.params().body.mass * 9.81;
  for (const Vec3& com : {Vec3(0, 0, kH), Vec3(0.03, -0.02, kH)}) {  // centred and off-centre CoM
    const MeasuredState<4> m = standing(com);
    const auto& r = cf.compute(m, referenceAt(m), kAll, kDt);
    REQUIRE(r.source == ForceSource::Qp);
    CHECK((r.qp_status == qp::Status::Optimal));
    Vec3 F, tau;
    netWrench(m, r, F, tau);
    // The R regularisation trades a little tracking for force norm: < 0.1 % of m g.
    MESSAGE("sum f - m g = " << (F - Vec3(0, 0, mg)).transpose() << " N, moment " << tau.transpose() << " N m");
    CHECK(F.z() == doctest::Approx(mg).epsilon(1e-3));
    CHECK(std::hypot(F.x(), F.y()) < 1e-3 * mg);
    CHECK(tau.norm() < 1e-3 * mg * 0.1);  // 0.1 % of m g at a 10 cm lever
    for (const auto& f : r.force) CHECK(insidePyramid(f, cf.params()));
    CHECK_FALSE(r.limits_active);
  }
  // Centred: the four legs share equally.
  const MeasuredState<4> m = standing();
  const auto& r = cf.compute(m, referenceAt(m), kAll, kDt);
  for (const auto& f : r.force) CHECK(f.z() == doctest::Approx(mg / 4).epsilon(2e-3));
}

TEST_CASE("contact forces: PD target uses Log on SO(3) and the heading frame") {
  ContactForcePlanner<4> cf;
  MeasuredState<4> m = standing();
  m.R = rotZ(1.2) * rotX(0.1);
  BodyReferenceState d = referenceAt(m);
  d.R = rotZ(1.2);
  const Vec6 a = cf.desiredAcceleration(m, d);
  // Error is a pure roll about the heading's x axis: acceleration -kp_roll * 0.1 about it.
  const Vec3 axis = rotZ(1.2) * Vec3::UnitX();
  CHECK((a.tail<3>() - (-cf.params().gains.kp[3] * 0.1) * axis).norm() < 1e-9);
  CHECK(a.head<3>().norm() < 1e-12);
  // Error through Log, valid near pi where Euler differences wrap.
  m.R = rotZ(M_PI - 0.05);
  d.R = rotZ(-M_PI + 0.05);
  const Vec6 b = cf.desiredAcceleration(m, d);
  CHECK(b[5] == doctest::Approx(cf.params().gains.kp[5] * 0.1).epsilon(1e-6));
}

TEST_CASE("contact forces: random states always give forces in the pyramid, zero in swing") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ContactForcePlanner<4> cf;
  const auto& p = cf.params();
  int qp_ok = 0, limited = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    MeasuredState<4> m = standing(Vec3(0.05 * u(rng), 0.05 * u(rng), kH + 0.05 * u(rng)));
    m.com_vel = Vec3(u(rng), u(rng), 0.5 * u(rng));
    m.R = expSO3(Vec3(0.3 * u(rng), 0.3 * u(rng), 3.0 * u(rng)));
    m.omega = 2.0 * Vec3(u(rng), u(rng), u(rng));
    for (auto& f : m.foot_pos) f += Vec3(0.08 * u(rng), 0.08 * u(rng), 0.0);
    BodyReferenceState d = referenceAt(standing());
    d.vel = Vec3(u(rng), u(rng), 0.0);
    d.acc = 5.0 * Vec3(u(rng), u(rng), u(rng));
    d.R = expSO3(Vec3(0.2 * u(rng), 0.2 * u(rng), 3.0 * u(rng)));
    std::array<bool, 4> stance{};
    for (auto& s : stance) s = u(rng) > -0.3;
    const auto& r = cf.compute(m, d, stance, kDt);
    qp_ok += r.source == ForceSource::Qp;
    if (r.source == ForceSource::Qp) CHECK(r.projection < 1e-6);  // the QP itself met the constraints
    limited += r.limits_active;
    for (int i = 0; i < 4; ++i) {
      if (stance[i]) {
        CHECK(insidePyramid(r.force[i], p));
      } else {
        CHECK(r.force[i] == Vec3::Zero());
      }
    }
    int ns = 0;
    for (bool s : stance) ns += s;
    if (ns == 0) CHECK(r.source == ForceSource::NoContact);
  }
  CHECK(qp_ok > 1700);   // the random sets include some flight
  CHECK(limited > 100);  // and exercise active limits
}

TEST_CASE("contact forces: swing feet get exactly zero (trot pair)") {
  ContactForcePlanner<4> cf;
  const MeasuredState<4> m = standing();
  const std::array<bool, 4> pair{true, false, false, true};  // FL + RR
  const auto& r = cf.compute(m, referenceAt(m), pair, kDt);
  REQUIRE(r.source == ForceSource::Qp);
  CHECK(r.force[1] == Vec3::Zero());
  CHECK(r.force[2] == Vec3::Zero());
  CHECK(r.force[0].z() + r.force[3].z() == doctest::Approx(cf.params().body.mass * 9.81).epsilon(5e-3));
}

TEST_CASE("contact forces: infeasible requests stay valid and are reported") {
  ContactForcePlanner<4> cf;
  const auto& p = cf.params();
  const MeasuredState<4> m = standing();
  SUBCASE("pull-up: 3 g downward acceleration needs negative normal forces") {
    BodyReferenceState d = referenceAt(m);
    d.acc = Vec3(0, 0, -30.0);
    const auto& r = cf.compute(m, d, kAll, kDt);
    CHECK(r.source == ForceSource::Qp);
    CHECK(r.limits_active);
    for (const auto& f : r.force) {
      CHECK(insidePyramid(f, p));
      CHECK(f.z() == doctest::Approx(p.f_min));
    }
    CHECK(r.acc_achieved[2] > d.acc.z() + 5.0);  // could not follow
  }
  SUBCASE("huge lateral acceleration saturates friction") {
    BodyReferenceState d = referenceAt(m);
    d.acc = Vec3(0, 50.0, 0.0);
    const auto& r = cf.compute(m, d, kAll, kDt);
    CHECK(r.limits_active);
    double fy = 0.0;
    for (const auto& f : r.force) {
      CHECK(insidePyramid(f, p));
      fy += f.y();
    }
    CHECK(fy > 0.0);
    CHECK(r.acc_achieved[1] < 50.0 * 0.8);
  }
}

TEST_CASE("contact forces: solver failure falls back to valid forces and says which") {
  ContactForcePlanner<4> cf;
  const auto& p = cf.params();
  const double mg = p.body.mass * 9.81;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MeasuredState<4> m = standing();
  MeasuredState<4> bad = m;
  bad.com_vel.x() = nan;

  // No good solution yet: static share of m g.
  const auto& r0 = cf.compute(bad, referenceAt(m), kAll, kDt);
  CHECK(r0.source == ForceSource::FallbackStatic);
  CHECK(r0.fallback());
  CHECK((r0.qp_status == qp::Status::InvalidInput));
  for (const auto& f : r0.force) CHECK(f == Vec3(0, 0, mg / 4));

  // A good solve, then a failure: the last good forces are reused...
  BodyReferenceState d = referenceAt(m);
  d.acc = Vec3(0.5, 0.0, 0.0);
  const std::array<Vec3, 4> good = cf.compute(m, d, kAll, kDt).force;
  const auto& r1 = cf.compute(bad, d, kAll, kDt);
  CHECK(r1.source == ForceSource::FallbackLastGood);
  for (int i = 0; i < 4; ++i) CHECK((r1.force[i] - good[i]).norm() < 1e-12);
  // ... and rescaled to the current stance set (FR and RL lift): same total normal force.
  const std::array<bool, 4> pair{true, false, false, true};
  const auto& r2 = cf.compute(bad, d, pair, kDt);
  CHECK(r2.source == ForceSource::FallbackLastGood);
  double fz_good = 0.0;
  for (const auto& f : good) fz_good += f.z();
  CHECK(r2.force[0].z() + r2.force[3].z() == doctest::Approx(fz_good));
  CHECK(r2.force[1] == Vec3::Zero());
  CHECK(r2.force[2] == Vec3::Zero());
  for (int i : {0, 3}) CHECK(insidePyramid(r2.force[i], p));
  // Too old: back to the static distribution.
  for (int k = 0; k < 100; ++k) cf.compute(bad, d, pair, kDt);
  CHECK(cf.result().source == ForceSource::FallbackStatic);
  CHECK(cf.result().force[0].z() == doctest::Approx(mg / 2));

  // The solver itself failing (iteration cap) takes the same path.
  cf.compute(m, d, kAll, kDt);  // good again
  cf.solver().settings.max_iterations = 1;
  cf.solver().settings.warm_start = false;
  cf.solver().resetWarmStart();
  BodyReferenceState hard = referenceAt(m);
  hard.acc = Vec3(40.0, 30.0, -5.0);  // needs many active pyramid rows
  const auto& r3 = cf.compute(m, hard, kAll, kDt);
  CHECK((r3.qp_status == qp::Status::MaxIterations));
  CHECK(r3.source == ForceSource::FallbackLastGood);
  for (const auto& f : r3.force) CHECK(insidePyramid(f, p));
}

TEST_CASE("contact forces: a known disturbance wrench is subtracted from what the feet provide") {
  ContactForcePlanner<4> cf;
  const double mg = cf.params().body.mass * 9.81;
  MeasuredState<4> m = standing(Vec3(0.01, 0.005, kH));
  m.R = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();  // yawed: the QP rows are in the heading frame
  const BodyReferenceState ref = referenceAt(m);
  Vec3 F0, T0, F1, T1;
  const auto r0 = cf.compute(m, ref, kAll, kDt);
  netWrench(m, r0, F0, T0);
  m.disturbance << 4.0, -3.0, -20.0, 1.5, -2.0, 0.8;  // e.g. a payload pulling down, a joint-friction moment
  const auto r1 = cf.compute(m, ref, kAll, kDt);
  REQUIRE(r1.source == ForceSource::Qp);
  CHECK_FALSE(r1.limits_active);
  netWrench(m, r1, F1, T1);
  // The feet provide the planned wrench minus d (to the regularisation's 0.1 % of m g).
  CHECK((F1 - F0 + m.disturbance.head<3>()).norm() < 2e-3 * mg);
  CHECK((T1 - T0 + m.disturbance.tail<3>()).norm() < 2e-3 * mg * 0.1);
  m.disturbance[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(m.valid());
}

}  // namespace contact_force_test
