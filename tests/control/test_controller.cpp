// Controller<A1>: a whole tick (planner -> WBC -> joint commands), heap
// freedom for 4, 2 and 0 stance feet, the hybrid command of eqs. 59-61,
// bad inputs and the safe mode, run-time reconfiguration.
#include <doctest/doctest.h>

#include <memory>
#include <random>
#include <string>

#include "alloc_counter.hpp"
#include "quadctl/control/controller.hpp"
#include "quadctl/io/urdf.hpp"
#include "synthetic_trot.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::control;
using A1 = Model<4, 3>;
using Ctl = Controller<A1>;

namespace {

const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

Ctl::State standingState(const A1& m) {
  Ctl::State s;
  s.q = nominalConfiguration(m, 0.30, nominalPosture<A1>());
  s.v.setZero();
  s.contact = {true, true, true, true};
  return s;
}

bool bounded(const A1& m, const Ctl::Output& o) {
  if (!o.allFinite()) return false;
  for (int i = 0; i < A1::nj; ++i)
    if (std::abs(o.tau_ff[i]) > m.tau_max[i] * (1 + 1e-12) || o.kp[i] < 0 || o.kd[i] < 0) return false;
  return true;
}

}  // namespace

TEST_CASE("configuration from the model: mass, composite inertia, hip offsets, heights") {
  const A1& m = a1();
  const auto cfg = makeControllerConfig(m);
  CHECK(cfg.planner.force.body.mass == doctest::Approx(m.totalMass()));
  const Mat3 I = cfg.planner.force.body.inertia;
  CHECK((I - I.transpose()).norm() < 1e-12);
  CHECK(I.eigenvalues().real().minCoeff() > 0.0);
  // Feet at the nominal stance: the foot points sit near foot_radius above the ground.
  Data<A1> d;
  forwardKinematics(m, d, nominalConfiguration(m, cfg.base_height, cfg.q_nominal));
  for (int l = 0; l < 4; ++l) CHECK(std::abs(d.foot_pos[l].z() - m.foot_radius) < 0.02);
  CHECK(cfg.planner.foothold.ground_height == doctest::Approx(m.foot_radius));
  // Friction pyramid inscribed in the cone of mu = 0.6, the same in the planner and the WBC.
  CHECK(cfg.planner.force.mu == doctest::Approx(0.6 / std::sqrt(2.0)));
  CHECK(cfg.wbc.mu == cfg.planner.force.mu);
  for (int l = 0; l < 4; ++l) {
    const Vec3 hip = m.hipPosition(l);
    CHECK(std::abs(cfg.planner.foothold.hip_offset[l].x() - hip.x()) < 0.05);
    CHECK(std::abs(cfg.planner.foothold.hip_offset[l].y()) > std::abs(hip.y()));  // plus the thigh offset
  }
  // A1 joint limits: the nominal posture is inside them.
  for (int i = 0; i < 12; ++i) {
    CHECK(cfg.q_nominal[i] > m.q_min[i]);
    CHECK(cfg.q_nominal[i] < m.q_max[i]);
  }
  MESSAGE("SRB mass " << cfg.planner.force.body.mass << " kg, composite inertia diag "
                      << I.diagonal().transpose() << " kg m^2, CoM height " << cfg.planner.body.nominal_height);
}

TEST_CASE("hybrid joint command, eqs. 59-61") {
  const A1& m = a1();
  A1::ConfigVector q = nominalConfiguration(m, 0.3, nominalPosture<A1>());
  A1::TangentVector v = A1::TangentVector::Constant(0.5), a = A1::TangentVector::Constant(-3.0);
  A1::JointVector tau = A1::JointVector::Constant(5.0);
  tau[2] = 100.0;  // beyond the limit: clamped
  JointGainConfig<3> g;
  g.stance = LegGains<3>::constant(0.0, 1.5);
  g.swing = LegGains<3>::constant(30.0, 0.7);
  g.friction_compensation = 0.0;  // eqs. 59-61 alone; the friction feed-forward: test_divergence.cpp
  JointCommand<12> c;
  const double dt = 0.002;
  hybridJointCommand(m, q, v, a, tau, {true, false, true, false}, g, dt, c);
  for (int i = 0; i < 12; ++i) {
    CHECK(c.v_des[i] == doctest::Approx(0.5 - 3.0 * dt));
    CHECK(c.q_des[i] == doctest::Approx(q[7 + i] + 0.5 * dt - 0.5 * 3.0 * dt * dt));
    const bool stance = (i / 3) % 2 == 0;
    CHECK(c.kp[i] == (stance ? 0.0 : 30.0));
    CHECK(c.kd[i] == (stance ? 1.5 : 0.7));
  }
  CHECK(c.tau_ff[2] == m.tau_max[2]);
  CHECK(c.tau_ff[0] == 5.0);
  // Eq. 61 at the measured state: the feed-forward plus the PD on the
  // one-tick prediction (q_des - q = qd dt + a dt^2 / 2, v_des - qd = a dt),
  // written out here rather than through c's fields.
  const A1::JointVector t61 = c.torque(q.tail<12>(), v.tail<12>());
  for (int i = 0; i < 12; ++i) {
    const bool stance = (i / 3) % 2 == 0;
    const double kp = stance ? 0.0 : 30.0, kd = stance ? 1.5 : 0.7;
    const double ff = i == 2 ? m.tau_max[2] : 5.0;
    CHECK(t61[i] == doctest::Approx(kp * (0.5 * dt - 1.5 * dt * dt) + kd * (-3.0 * dt) + ff).epsilon(1e-12));
  }
  // At the predicted state the PD terms vanish: eq. 61 is the feed-forward.
  CHECK((c.torque(c.q_des, c.v_des) - c.tau_ff).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("controller: standing, normal ticks, forces carry the weight") {
  const A1& m = a1();
  // The state is frozen (no physics answers the forces), so the base-wrench
  // disturbance observer is off: it would read the unanswered force request
  // as a disturbance and integrate it (disturbance_observer.hpp).
  auto cfg = makeControllerConfig(m);
  cfg.disturbance.bandwidth = 0.0;
  Ctl ctl(m, cfg);
  Ctl::State s = standingState(m);
  Ctl::Command cmd;
  for (int k = 0; k < 100; ++k) {
    s.time = k * 0.002;
    const auto& out = ctl.tick(s, cmd);
    REQUIRE(bounded(m, out));
    const auto& dg = ctl.diagnostics();
    CHECK((dg.mode == SafetyMode::Normal));
    CHECK(!dg.safe_mode);
    CHECK(dg.wbc.success);
  }
  const auto& sol = ctl.wholeBodyController().solution();
  double fz = 0.0;
  for (const auto& f : sol.force) fz += f.z();
  // 8 %: this state stands 1.3 mm above the derived base height (0.30 against
  // 0.2987 m), so the planner asks for a downward acceleration (measured 5.4 %
  // below m g); test_config.cpp checks the zero-error stance to 0.1 %.
  CHECK(fz == doctest::Approx(m.totalMass() * 9.81).epsilon(0.08));
  const auto& dg = ctl.diagnostics();
  MESSAGE("standing: sum f_z " << fz << " N (m g " << m.totalMass() * 9.81 << "), stage us: input "
                               << dg.stage_us[0] << ", terms " << dg.stage_us[1] << ", planner " << dg.stage_us[2]
                               << ", wbc " << dg.stage_us[3] << ", total " << dg.stage_us[5]);
  CHECK(dg.stage_us[static_cast<int>(Stage::Total)] > 0.0);
}

TEST_CASE("controller: a whole tick is heap-free with 4, 2 and 0 stance feet") {
  const A1& m = a1();
  quadctl_bench::SyntheticTrot<A1> trot;
  for (int mode = 0; mode < 2; ++mode) {
    auto cfg = makeControllerConfig(m);
    cfg.contact_source = ContactSource::PlannedAndMeasured;  // measured flags pick the contact set
    cfg.wbc.mode = mode ? wbc::WbcMode::Weighted : wbc::WbcMode::Hierarchical;
    Ctl ctl(m, cfg);
    Ctl::State s = standingState(m);
    Ctl::Command cmd;
    for (int k = 0; k < 20; ++k) ctl.tick(s, cmd);  // warm up outside the scope
    const std::array<std::array<bool, 4>, 3> sets{{{true, true, true, true}, {true, false, false, true}, {false, false, false, false}}};
    for (const auto& c : sets) {
      s.contact = c;
      int nc = 0;
      for (bool b : c) nc += b;
      long allocs = 0;
      int stance_seen = -1;
      bool all_ok = true;
      {
        quadctl_test::NoHeapScope scope;
        for (int k = 0; k < 20; ++k) {
          s.time += 0.002;
          const auto& out = ctl.tick(s, cmd);
          all_ok = all_ok && out.allFinite() && !ctl.diagnostics().safe_mode;
          stance_seen = ctl.wholeBodyController().summary().num_contacts;
        }
        allocs = scope.allocations();
      }
      CHECK(allocs == 0);
      CHECK(all_ok);
      CHECK(stance_seen == nc);
    }
    // The planner's own trot on the synthetic trotting states (Planned contacts).
    auto cfg2 = makeControllerConfig(m);
    cfg2.wbc.mode = cfg.wbc.mode;
    Ctl ctl2(m, cfg2);
    Ctl::Command walk;
    walk.lin_vel = Vec3(0.3, 0.0, 0.0);
    walk.gait = planner::GaitType::Trot;
    Ctl::State st;
    for (int k = 0; k < 50; ++k) {
      trot.stateAt(m, k * 0.002, st.q, st.v, st.contact);
      st.time = k * 0.002;
      ctl2.tick(st, walk);
    }
    long allocs = 0;
    std::array<int, 5> seen{};
    {
      quadctl_test::NoHeapScope scope;
      for (int k = 50; k < 600; ++k) {
        trot.stateAt(m, k * 0.002, st.q, st.v, st.contact);
        st.time = k * 0.002;
        const auto& out = ctl2.tick(st, walk);
        CHECK(out.allFinite());
        ++seen[ctl2.wholeBodyController().summary().num_contacts];
      }
      allocs = scope.allocations();
    }
    CHECK(allocs == 0);
    CHECK(seen[2] > 0);  // the planner trotted: two feet in stance
    MESSAGE("mode " << mode << ": ticks with 4/3/2 stance feet under the planner's trot: " << seen[4] << "/"
                    << seen[3] << "/" << seen[2]);
  }
}

TEST_CASE("controller: bad inputs give a clear status and safe, bounded commands") {
  const A1& m = a1();
  auto cfg = makeControllerConfig(m);
  cfg.safety.hold_ticks = 3;
  cfg.safety.recovery_ticks = 2;
  Ctl ctl(m, cfg);
  Ctl::State s = standingState(m);
  Ctl::Command cmd;
  for (int k = 0; k < 10; ++k) ctl.tick(s, cmd);
  const Ctl::Output last = ctl.output();

  SUBCASE("NaN in the state: hold the last valid command, then damping") {
    Ctl::State bad = s;
    bad.v[7] = std::nan("");
    for (int k = 1; k <= 6; ++k) {
      const auto& out = ctl.tick(bad, cmd);
      const auto& dg = ctl.diagnostics();
      CHECK((dg.reason == SafetyReason::StateNotFinite));
      CHECK(dg.safe_mode);
      CHECK(bounded(m, out));
      if (k <= 3) {
        CHECK((dg.mode == SafetyMode::HoldLast));
        CHECK(out.tau_ff == last.tau_ff);
        CHECK(out.q_des == last.q_des);
      } else {
        CHECK((dg.mode == SafetyMode::Damping));
        CHECK(out.kp.isZero());
        CHECK(out.kd.minCoeff() > 0.0);
        CHECK(out.v_des.isZero());
      }
    }
    CHECK(std::string(ctl.diagnostics().reason_text) == "state not finite");
    // Recovery after recovery_ticks good ticks.
    ctl.tick(s, cmd);
    CHECK((ctl.diagnostics().mode == SafetyMode::Damping));
    ctl.tick(s, cmd);
    CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
    ctl.tick(s, cmd);
    CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
    CHECK(ctl.diagnostics().wbc.success);
  }
  SUBCASE("non-unit quaternion") {
    Ctl::State bad = s;
    bad.q.segment<4>(3) *= 1.1;
    const auto& out = ctl.tick(bad, cmd);
    CHECK((ctl.diagnostics().reason == SafetyReason::QuaternionNotUnit));
    CHECK((ctl.diagnostics().mode == SafetyMode::HoldLast));
    CHECK(bounded(m, out));
    // A tiny deviation is renormalised, not a fault.
    Ctl::State ok = s;
    ok.q.segment<4>(3) *= 1.0 + 1e-5;
    ctl.tick(ok, cmd);
    CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
    CHECK(ctl.diagnostics().quaternion_renormalised);
  }
  SUBCASE("out-of-range and non-finite commands: clamped / rejected and flagged, control continues") {
    Ctl::Command big;
    big.lin_vel = Vec3(10.0, -5.0, 0.0);
    big.ang_vel = Vec3(0.0, 0.0, 40.0);
    const auto& out = ctl.tick(s, big);
    CHECK(ctl.diagnostics().command_clamped);
    CHECK((ctl.diagnostics().reason == SafetyReason::CommandClamped));
    CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
    CHECK(bounded(m, out));
    Ctl::Command nan;
    nan.lin_vel.x() = std::nan("");
    ctl.tick(s, nan);
    CHECK(ctl.diagnostics().command_rejected);
    CHECK((ctl.diagnostics().reason == SafetyReason::CommandNotFinite));
    CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
  }
  SUBCASE("contradictory limits (f_min > f_max) are a configuration fault, not a QP to relax") {
    // With valid limits priority 0 is always feasible (vdot is free); the
    // slack path of eq. 48 is tested on the WBC itself (tests/wbc).
    ctl.config().wbc.f_min = 100.0;
    ctl.config().wbc.f_max = 50.0;
    const auto& out = ctl.tick(s, cmd);
    const auto& dg = ctl.diagnostics();
    CHECK((dg.reason == SafetyReason::ConfigInvalid));
    CHECK(std::string(ctl.configIssue().field) == "wbc.f_max");
    CHECK(bounded(m, out));
  }
  SUBCASE("a failing QP: hold, then damping, the status says which level") {
    ctl.config().wbc.f_min = 60.0;           // 4 x 60 N > m g: a new active set ...
    ctl.config().wbc.qp.max_iterations = 1;  // ... that one iteration cannot reach
    for (int k = 1; k <= 5; ++k) {
      const auto& out = ctl.tick(s, cmd);
      const auto& dg = ctl.diagnostics();
      CHECK((dg.reason == SafetyReason::WbcFailed));
      CHECK(!dg.wbc.success);
      CHECK(dg.wbc.failed_level >= 0);
      CHECK(bounded(m, out));
      CHECK((dg.mode == (k <= 3 ? SafetyMode::HoldLast : SafetyMode::Damping)));
    }
  }
  SUBCASE("fallen robot (base upside down): damping after the hold") {
    Ctl::State bad = s;
    setBaseQuaternion<A1>(bad.q, Quat(rotX(3.0)));
    for (int k = 0; k < 5; ++k) ctl.tick(bad, cmd);
    CHECK((ctl.diagnostics().reason == SafetyReason::BaseTiltExceeded));
    CHECK((ctl.diagnostics().mode == SafetyMode::Damping));
    CHECK(bounded(m, ctl.output()));
  }
  SUBCASE("no valid command yet: damping straight away") {
    Ctl fresh(m, cfg);
    Ctl::State bad = s;
    bad.q[0] = std::numeric_limits<double>::infinity();
    const auto& out = fresh.tick(bad, cmd);
    CHECK((fresh.diagnostics().mode == SafetyMode::Damping));
    CHECK(out.allFinite());
    CHECK(out.kp.isZero());
  }
}

TEST_CASE("controller: weights, priorities and the mode change at run time without allocation") {
  const A1& m = a1();
  Ctl ctl(m);
  Ctl::State s = standingState(m);
  Ctl::Command cmd;
  for (int k = 0; k < 5; ++k) ctl.tick(s, cmd);
  quadctl_test::NoHeapScope scope;
  ctl.config().wbc.mode = wbc::WbcMode::Weighted;
  ctl.tick(s, cmd);
  CHECK((ctl.diagnostics().wbc.mode == wbc::WbcMode::Weighted));
  CHECK(ctl.diagnostics().wbc.success);
  ctl.config().wbc.mode = wbc::WbcMode::Hierarchical;
  ctl.config().wbc.task(wbc::TaskId::Posture).priority = 2;  // posture joins level 2
  ctl.config().wbc.task(wbc::TaskId::BaseOrientation).weight = 2.0;
  ctl.config().wbc.gains.com_kp = Vec3(10.0, 10.0, 10.0);
  ctl.config().gains.stance = LegGains<3>::constant(5.0, 0.5);
  ctl.tick(s, cmd);
  const auto& dg = ctl.diagnostics();
  CHECK(dg.wbc.success);
  CHECK(dg.wbc.num_levels == 3);
  CHECK(ctl.wholeBodyController().report().tasks[static_cast<int>(wbc::TaskId::Posture)].priority == 2);
  CHECK(ctl.output().kp[0] == 5.0);
  CHECK(scope.allocations() == 0);
}

TEST_CASE("controller heap scope: a hierarchical slack QP (eq. 48) inside the tick") {
  // Force tracking, contact motion and the torque limits all at priority 0,
  // with 5 % of the torque: the planner's forces on fixed feet need more
  // torque than allowed, so level 0 is solved with the slacks of eq. 48.
  const A1& m = a1();
  auto cfg = makeControllerConfig(m);
  cfg.wbc.task(wbc::TaskId::ContactMotion).priority = 0;
  cfg.wbc.task(wbc::TaskId::ContactForceRegularisation).priority = 0;
  cfg.wbc.torque_limit_scale = 0.05;
  Ctl ctl(m, cfg);
  Ctl::State s = standingState(m);
  Ctl::Command cmd;
  for (int k = 0; k < 5; ++k) ctl.tick(s, cmd);  // warm up outside the scope
  int relaxed = 0, ok = 0;
  long allocs = 0;
  {
    quadctl_test::NoHeapScope scope;
    for (int k = 0; k < 20; ++k) {
      s.time += 0.002;
      const auto& out = ctl.tick(s, cmd);
      relaxed += ctl.diagnostics().wbc.hard_relaxed;
      ok += ctl.diagnostics().wbc.success && bounded(m, out);
    }
    allocs = scope.allocations();
  }
  CHECK(allocs == 0);
  CHECK(relaxed == 20);  // every tick took the slack path
  CHECK(ok == 20);
  CHECK((ctl.diagnostics().reason == SafetyReason::ConstraintsRelaxed));
}

TEST_CASE("controller size: one WBC solver, bounded storage (construct it once, off the stack)") {
  // Every matrix is fixed-size, so the object is large: the README's pattern
  // is std::make_unique or static storage, never a local in a loop or on a
  // real-time thread's small stack. 692,304 bytes before issue 11's
  // shrinking (both WBC solvers kept, two QR workspaces in the null-space
  // step); 477,264 bytes after (GCC 12 / clang 14, x86-64).
  CHECK(sizeof(Ctl) < 480u * 1024u);
  // The WBC keeps only the solver of its mode (a variant, not both).
  CHECK(sizeof(Ctl::Wbc) < sizeof(Ctl::Wbc::Hierarchy) + sizeof(Ctl::Wbc::Weighted));
  auto heap = std::make_unique<Ctl>(a1());  // the documented pattern
  CHECK(heap->tick(standingState(a1()), Ctl::Command()).allFinite());
}
