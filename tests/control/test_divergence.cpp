// DivergenceMonitor (control/divergence_monitor.hpp): warning, forced
// stand and damping thresholds and timing; the Controller raises each on a
// tilted state, forces the stand gait, then damps; joint friction
// compensation of the hybrid joint command (joint_command.hpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

#include "quadctl/control/controller.hpp"
#include "quadctl/io/urdf.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::control;
using A1 = Model<4, 3>;
using Ctl = Controller<A1>;

namespace {
const A1& a1m() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}
}  // namespace

TEST_CASE("divergence monitor: levels, escalation time, recovery, missing contact") {
  DivergenceConfig c;
  DivergenceMonitor<4> mon;
  const std::array<bool, 4> all{true, true, true, true}, none{false, false, false, false};
  const double dt = 0.002;
  CHECK((mon.update(c, 0.1, 0.0, all, all, dt).level == DivergenceLevel::None));
  CHECK((mon.update(c, 0.3, 0.0, all, all, dt).level == DivergenceLevel::Warning));
  CHECK((mon.update(c, 0.0, 0.15, all, all, dt).level == DivergenceLevel::Warning));
  // Stand only after escalate_time above the stand threshold (15 ticks of 2 ms).
  int ticks = 0;
  while (mon.update(c, 0.5, 0.0, all, all, dt).level != DivergenceLevel::Stand && ticks < 100) ++ticks;
  CHECK(ticks == doctest::Approx(c.escalate_time / dt).epsilon(0.1));
  CHECK(mon.standing());
  // Stand holds while calm for less than recover_time, then releases.
  for (int k = 0; k < static_cast<int>(c.recover_time / dt) - 2; ++k) mon.update(c, 0.0, 0.0, all, all, dt);
  CHECK(mon.standing());
  for (int k = 0; k < 5; ++k) mon.update(c, 0.0, 0.0, all, all, dt);
  CHECK_FALSE(mon.standing());
  // Damping after escalate_time beyond damping_orientation.
  ticks = 0;
  while (mon.update(c, 0.8, 0.0, all, all, dt).level != DivergenceLevel::Damping && ticks < 100) ++ticks;
  CHECK(ticks < 20);
  // Missing contact: only after contact was ever measured, only after missing_contact_time.
  DivergenceMonitor<4> m2;
  for (int k = 0; k < 200; ++k) CHECK((m2.update(c, 0, 0, all, none, dt).level == DivergenceLevel::None));
  std::array<bool, 4> three{true, true, true, false};
  m2.update(c, 0, 0, all, all, dt);  // contact seen once
  int k = 0;
  while (m2.update(c, 0, 0, all, three, dt).level == DivergenceLevel::None && k < 1000) ++k;
  CHECK(k * dt == doctest::Approx(c.missing_contact_time).epsilon(0.05));
  CHECK(m2.status().missing_contact[3]);
  CHECK_FALSE(m2.status().missing_contact[0]);
  // Disabled: never raises.
  c.enabled = false;
  CHECK((m2.update(c, 2.0, 1.0, all, none, dt).level == DivergenceLevel::None));
}

TEST_CASE("Controller: a growing tilt warns, then forces the stand gait, then damps") {
  const A1& m = a1m();
  Ctl ctl(m);
  Ctl::State s;
  s.q = nominalConfiguration(m, ctl.config().base_height, ctl.config().q_nominal);
  s.contact = {true, true, true, true};
  MotionCommand trot;
  trot.gait = planner::GaitType::Trot;
  for (int k = 0; k < 10; ++k) {
    s.time = k * 0.002;
    ctl.tick(s, trot);
  }
  CHECK((ctl.diagnostics().divergence == DivergenceLevel::None));
  CHECK((ctl.diagnostics().reason == SafetyReason::None));
  auto tilt = [&](double roll) {
    Ctl::State t = s;
    setBaseQuaternion<A1>(t.q, Quat(Eigen::AngleAxisd(roll, Vec3::UnitX())));
    return t;
  };
  double time = 0.02;
  auto run = [&](double roll, int n) {
    for (int k = 0; k < n; ++k) {
      Ctl::State t = tilt(roll);
      t.time = (time += 0.002);
      ctl.tick(t, trot);
    }
  };
  run(0.3, 1);
  CHECK((ctl.diagnostics().divergence == DivergenceLevel::Warning));
  CHECK((ctl.diagnostics().reason == SafetyReason::DivergenceWarning));
  CHECK(ctl.diagnostics().orientation_error == doctest::Approx(0.3).epsilon(0.05));
  CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
  run(0.5, 30);
  CHECK((ctl.diagnostics().divergence == DivergenceLevel::Stand));
  CHECK((ctl.diagnostics().reason == SafetyReason::DivergenceStand));
  // The stand gait is forced despite the trot command; the scheduler
  // finishes the current trot step first (gait.hpp transition rule).
  run(0.5, 300);
  CHECK((ctl.diagnostics().divergence == DivergenceLevel::Stand));
  CHECK((ctl.diagnostics().gait == planner::GaitType::Stand));
  run(0.85, 30);
  CHECK((ctl.diagnostics().mode != SafetyMode::Normal));
  CHECK(ctl.output().kp.isZero());  // damping: Kp = 0
  CHECK(ctl.output().allFinite());
}

TEST_CASE("hybrid joint command: friction feed-forward D v_des + Fc tanh(v_des / v_c), clamped") {
  A1 m = a1m();
  m.damping.setConstant(1.5);
  m.friction.setConstant(0.25);
  JointGainConfig<3> g;
  A1::ConfigVector q = nominalConfiguration(m, 0.3, nominalPosture<A1>());
  A1::TangentVector v = A1::TangentVector::Zero(), vdot = A1::TangentVector::Zero();
  for (int i = 0; i < 12; ++i) v[6 + i] = 0.1 * (i - 6);
  A1::JointVector tau = A1::JointVector::Constant(1.0);
  tau[0] = 1e3;  // clamped
  std::array<bool, 4> st{true, true, true, true};
  JointCommand<12> cmd;
  hybridJointCommand(m, q, v, vdot, tau, st, g, 0.002, cmd);
  for (int i = 1; i < 12; ++i) {
    const double w = v[6 + i];
    CHECK(cmd.tau_ff[i] == doctest::Approx(1.0 + 1.5 * w + 0.25 * std::tanh(w / g.coulomb_velocity)));
  }
  CHECK(cmd.tau_ff[0] == doctest::Approx(m.tau_max[0]));
  g.friction_compensation = 0.0;
  hybridJointCommand(m, q, v, vdot, tau, st, g, 0.002, cmd);
  for (int i = 1; i < 12; ++i) CHECK(cmd.tau_ff[i] == doctest::Approx(1.0));
}

TEST_CASE("reference joint velocity: stance feet still, swing feet at their reference, under a base twist") {
  const A1& m = a1m();
  Data<A1> d(m);
  A1::ConfigVector q = nominalConfiguration(m, 0.3, nominalPosture<A1>());
  q.segment<4>(3) = Eigen::Vector4d(0.1, -0.05, 0.2, 0.97).normalized();  // a tilted, yawed base
  const A1::TangentVector v = A1::TangentVector::Zero();
  computeAllTerms(m, d, q, v);
  wbc::WbcReference<4> ref;
  ref.com_vel = Eigen::Vector3d(0.3, -0.1, 0.05);
  ref.omega = Eigen::Vector3d(0.2, -0.3, 0.5);
  ref.stance = {true, false, true, true};
  ref.foot_vel[1] = Eigen::Vector3d(0.5, 0.2, 0.4);
  A1::JointVector w;
  referenceJointVelocity(m, d, ref, 1e-9, w);
  A1::TangentVector vr;
  vr << ref.com_vel, ref.omega, w;
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d foot = d.J_foot[l] * vr;  // J_foot is linear in v: what these joint rates do
    const Eigen::Vector3d want = ref.stance[l] ? Eigen::Vector3d::Zero() : ref.foot_vel[l];
    CHECK((foot - want).norm() < 1e-6);
  }
  // The feed-forward uses w, not v_des: with v = vdot = 0 (v_des = 0) the damping term is D w.
  A1 md = m;
  md.damping.setConstant(1.5);
  md.friction.setZero();
  JointGainConfig<3> g;
  JointCommand<12> cmd;
  const A1::JointVector tau = A1::JointVector::Zero();
  hybridJointCommand(md, q, v, v, tau, ref.stance, g, 0.002, cmd, &w);
  for (int i = 0; i < 12; ++i) CHECK(cmd.tau_ff[i] == doctest::Approx(std::clamp(1.5 * w[i], -md.tau_max[i], md.tau_max[i])));
  CHECK(cmd.v_des.isZero());
}
