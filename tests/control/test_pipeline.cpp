// Pipeline<A1>: LowState -> guards -> attitude -> contact -> state
// estimation -> Controller -> safety -> LowCommand. Start-up without a
// torque spike, hand-over and lie-down, watchdog timing, plausibility,
// heap freedom with 4, 2 and 0 estimated stance feet.
#include <doctest/doctest.h>

#include <string>

#include "alloc_counter.hpp"
#include "quadctl/control/pipeline.hpp"
#include "quadctl/io/urdf.hpp"
#include "a1_stack.hpp"

using namespace quadctl;
using namespace quadctl::control;
using A1 = Model<4, 3>;
using Pipe = Pipeline<A1>;

namespace {

const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

/// A kinematic stand-in for the robot: the base level and still, joints
/// following the command through a first-order lag (time constant tau_lag),
/// feet loaded with `force`, IMU at rest.
struct FakeRobot {
  Pipe::LowState s;
  double tau_lag = 0.02;
  FakeRobot(const A1::JointVector& q0, double force = 30.0) {
    s.q = q0;
    s.foot_force = {force, force, force, force};
  }
  void advance(const Pipe::LowCommand& c, double dt) {
    const A1::JointVector q_prev = s.q;
    s.q += (dt / tau_lag) * (c.q_des - s.q);
    s.dq = (s.q - q_prev) / dt;
    ++s.sequence;
    s.time += dt;
  }
};

A1::JointVector lyingJoints() {
  A1::JointVector q;
  for (int l = 0; l < 4; ++l) q.segment<3>(3 * l) = StartupConfig<3>().q_lie;
  return q;
}

/// Ticks until the pipeline is Active (stand-up + hand-over); returns the largest torque step.
double standUp(Pipe& p, FakeRobot& r, const MotionCommand& cmd, int* ticks = nullptr) {
  double step = 0.0;
  int k = 0;
  p.requestStandUp();
  for (; k < 5000 && p.mode() != PipelineMode::Active; ++k) {
    const auto& out = p.tick(r.s, cmd);
    step = std::max(step, p.diagnostics().max_torque_step);
    if (p.mode() == PipelineMode::Passive) p.requestStandUp();  // calibration finishing
    r.advance(out, 0.002);
  }
  if (ticks) *ticks = k;
  return step;
}

}  // namespace

TEST_CASE("pipeline: stand up from lying with ramped gains and no torque spike, hand over, lie down") {
  Pipe p(a1());
  FakeRobot r(lyingJoints());
  MotionCommand stand;
  stand.gait = planner::GaitType::Stand;
  // Passive first: damping only.
  const auto& o0 = p.tick(r.s, stand);
  CHECK((p.mode() == PipelineMode::Passive));
  CHECK(o0.kp.maxCoeff() == 0.0);
  CHECK(o0.kd.minCoeff() > 0.0);
  int ticks = 0;
  double first_tau = -1.0, max_step = 0.0, max_tau = 0.0;
  p.requestStandUp();
  bool saw_standing = false, saw_handover = false;
  for (ticks = 0; ticks < 5000 && p.mode() != PipelineMode::Active; ++ticks) {
    const auto& out = p.tick(r.s, stand);
    const auto& dg = p.diagnostics();
    if (p.mode() == PipelineMode::StandingUp && !saw_standing) {
      saw_standing = true;
      first_tau = dg.max_torque;
    }
    saw_handover = saw_handover || p.mode() == PipelineMode::Handover;
    if (saw_standing) max_step = std::max(max_step, dg.max_torque_step);
    max_tau = std::max(max_tau, dg.max_torque);
    if (p.mode() == PipelineMode::Passive) p.requestStandUp();
    r.advance(out, 0.002);
  }
  MESSAGE("stand-up + hand-over: " << ticks << " ticks, first torque " << first_tau << " N m, max torque step "
                                   << max_step << " N m/tick, max torque " << max_tau << " N m");
  CHECK(saw_standing);
  CHECK(saw_handover);
  CHECK((p.mode() == PipelineMode::Active));
  CHECK(first_tau < 0.1);   // the motors start at zero torque
  CHECK(max_step < 1.5);    // no spike (users report 35 N m with other stacks)
  CHECK((r.s.q - p.controller().config().q_nominal).cwiseAbs().maxCoeff() < 0.05);
  // The estimator sees the standing height.
  CHECK(std::abs(p.stateEstimator().q()[2] - 0.30) < 0.03);
  // Active: the controller runs, four feet in contact.
  for (int k = 0; k < 50; ++k) r.advance(p.tick(r.s, stand), 0.002);
  CHECK(p.diagnostics().controller_ran);
  CHECK_FALSE(p.diagnostics().controller_safe_mode);
  // Lie down: back through the hand-over to the posture PD, then passive.
  CHECK(p.requestLieDown());
  max_step = 0.0;
  int k = 0;
  for (; k < 5000 && p.mode() != PipelineMode::Passive; ++k) {
    const auto& out = p.tick(r.s, stand);
    max_step = std::max(max_step, p.diagnostics().max_torque_step);
    r.advance(out, 0.002);
  }
  MESSAGE("lie-down: " << k << " ticks, max torque step " << max_step << " N m/tick");
  CHECK((p.mode() == PipelineMode::Passive));
  CHECK(max_step < 1.5);
  CHECK((r.s.q - lyingJoints()).cwiseAbs().maxCoeff() < 0.05);
  CHECK(p.output().kp.maxCoeff() == 0.0);
}

TEST_CASE("watchdog: a repeated state ages by the tick period; stale after the stated timeout") {
  StateWatchdog w(0.02);
  CHECK(w.update(1, 0.0, 0.002));
  for (int k = 1; k <= 10; ++k) {
    CHECK_FALSE(w.update(1, 0.0, 0.002));
    CHECK(w.age() == doctest::Approx(0.002 * k));
    CHECK_FALSE(w.stale());  // 20 ms is still within the timeout
  }
  CHECK_FALSE(w.update(1, 0.0, 0.002));
  CHECK(w.stale());
  CHECK(w.update(2, 0.024, 0.002));  // a new sample clears it
  CHECK_FALSE(w.stale());
  CHECK(w.age() == 0.0);
}

TEST_CASE("pipeline: state stops arriving while active -> last command held for 20 ms, then latched damping") {
  Pipe p(a1());
  FakeRobot r(lyingJoints());
  MotionCommand stand;
  stand.gait = planner::GaitType::Stand;
  standUp(p, r, stand);
  REQUIRE((p.mode() == PipelineMode::Active));
  for (int k = 0; k < 20; ++k) r.advance(p.tick(r.s, stand), 0.002);
  p.tick(r.s, stand);  // the last new sample
  CHECK(p.diagnostics().new_state);
  const Pipe::LowCommand before = p.output();
  // The transport delivers the same sample again and again.
  int held = 0;
  for (int k = 1; k <= 10; ++k) {
    const auto& out = p.tick(r.s, stand);
    CHECK((p.diagnostics().fault == GuardFault::StateStale));
    CHECK(p.diagnostics().held_last);
    CHECK((p.mode() == PipelineMode::Active));
    CHECK(out.tau_ff == before.tau_ff);
    ++held;
  }
  const auto& out = p.tick(r.s, stand);  // 22 ms without a new state
  CHECK((p.mode() == PipelineMode::Damping));
  CHECK((p.diagnostics().latched == GuardFault::StateStale));
  CHECK(out.kp.maxCoeff() == 0.0);
  CHECK(out.kd.minCoeff() > 0.0);
  CHECK(out.tau_ff.cwiseAbs().maxCoeff() == 0.0);
  // New states do not un-latch it; rearm() goes to Passive.
  r.advance(out, 0.002);
  p.tick(r.s, stand);
  CHECK((p.mode() == PipelineMode::Damping));
  p.rearm();
  r.advance(p.output(), 0.002);
  p.tick(r.s, stand);
  CHECK((p.mode() == PipelineMode::Passive));
  MESSAGE("held " << held << " ticks (" << 2 * held << " ms), then " << std::string(p.diagnostics().mode_text));
}

TEST_CASE("plausibility: joints against the model's limits, velocities, IMU, non-finite values") {
  const A1& m = a1();
  Pipe::LowState s;
  s.q = nominalPosture<A1>();
  GuardConfig g;
  int j = -2;
  CHECK((checkPlausibility(m, s, g, &j) == GuardFault::None));
  CHECK(j == -1);
  s.q[4] = 50.0;  // a thigh at 50 rad
  CHECK((checkPlausibility(m, s, g, &j) == GuardFault::JointPositionImplausible));
  CHECK(j == 4);
  s.q[4] = m.q_max[4] + 0.5 * g.q_margin;  // within the margin
  CHECK((checkPlausibility(m, s, g, &j) == GuardFault::None));
  s.q = nominalPosture<A1>();
  s.dq[8] = -2.0 * m.v_max[8];
  CHECK((checkPlausibility(m, s, g, &j) == GuardFault::JointVelocityImplausible));
  CHECK(j == 8);
  s.dq.setZero();
  s.gyro = Vec3(0, 50, 0);
  CHECK((checkPlausibility(m, s, g) == GuardFault::ImuImplausible));
  s.gyro.setZero();
  s.quat = Eigen::Vector4d(0, 0, 0, 1.2);
  CHECK((checkPlausibility(m, s, g) == GuardFault::ImuImplausible));
  s.has_quaternion = false;  // then it is not looked at
  CHECK((checkPlausibility(m, s, g) == GuardFault::None));
  s.tau_est[3] = std::nan("");
  CHECK((checkPlausibility(m, s, g) == GuardFault::StateNotFinite));
  s.tau_est[3] = 0.0;
  s.foot_force[2] = 1e5;
  CHECK((checkPlausibility(m, s, g) == GuardFault::FootForceImplausible));

  // In the pipeline: hold for hold_ticks, then damping, the joint reported.
  Pipe p(m);
  FakeRobot r(lyingJoints());
  MotionCommand stand;
  stand.gait = planner::GaitType::Stand;
  standUp(p, r, stand);
  REQUIRE((p.mode() == PipelineMode::Active));
  r.s.q[7] = 50.0;
  for (int k = 1; k <= g.hold_ticks; ++k) {
    r.s.sequence++;
    r.s.time += 0.002;
    p.tick(r.s, stand);
    CHECK((p.diagnostics().fault == GuardFault::JointPositionImplausible));
    CHECK(p.diagnostics().fault_joint == 7);
    CHECK((p.mode() == PipelineMode::Active));
  }
  r.s.sequence++;
  r.s.time += 0.002;
  const auto& out = p.tick(r.s, stand);
  CHECK((p.mode() == PipelineMode::Damping));
  CHECK((p.diagnostics().latched == GuardFault::JointPositionImplausible));
  CHECK(out.allFinite());
  CHECK(out.q_des[7] <= m.q_max[7]);  // q_des held at the last plausible joints, clamped to the limits
}

TEST_CASE("pipeline: a whole tick is heap-free with 4, 2 and 0 feet in stance (contact estimate in the WBC)") {
  auto cfg = Pipe::defaultConfig(a1(), makeControllerConfig(a1()));
  cfg.use_contact_estimate = true;
  cfg.contact.w_force = 5.0;  // the force sensor decides between the sets below
  Pipe p(a1(), makeControllerConfig(a1()), cfg);
  FakeRobot r(lyingJoints(), 60.0);
  MotionCommand stand;
  stand.gait = planner::GaitType::Stand;
  standUp(p, r, stand);
  REQUIRE((p.mode() == PipelineMode::Active));
  const std::array<std::array<bool, 4>, 3> sets{{{true, true, true, true}, {true, false, false, true}, {false, false, false, false}}};
  for (const auto& c : sets) {
    int nc = 0;
    for (int l = 0; l < 4; ++l) nc += c[l];
    for (int l = 0; l < 4; ++l) r.s.foot_force[l] = c[l] ? 60.0 : 0.0;
    for (int k = 0; k < 5; ++k) r.advance(p.tick(r.s, stand), 0.002);  // the estimate settles
    long allocs = 0;
    int seen = -1;
    bool ok = true;
    {
      quadctl_test::NoHeapScope scope;
      for (int k = 0; k < 20; ++k) {
        const auto& out = p.tick(r.s, stand);
        ok = ok && out.allFinite() && p.diagnostics().controller_ran;
        seen = p.controller().wholeBodyController().summary().num_contacts;
        r.advance(out, 0.002);
      }
      allocs = scope.allocations();
    }
    CHECK(allocs == 0);
    CHECK(ok);
    CHECK(seen == nc);
    CHECK(p.contactEstimator().numContacts() == nc);
  }
  // Without foot sensors (forces from joint torques) and with the attitude filter: still heap-free.
  r.s.has_foot_force = false;
  r.s.has_quaternion = false;
  long allocs = 0;
  {
    quadctl_test::NoHeapScope scope;
    for (int k = 0; k < 20; ++k) r.advance(p.tick(r.s, stand), 0.002);
    allocs = scope.allocations();
  }
  CHECK(allocs == 0);
}
