// Closed loop on the single-rigid-body simulator (rig.hpp: the simulated body
// differs from the planner's model and force tracking lags), feet land where
// planned.
//
// How errors are measured, after a settling time:
//  * height: the instantaneous |z_CoM - z_nominal|, every tick;
//  * speed: the CoM velocity averaged over the last gait period (the
//    stride-to-stride speed; a trotting body sways within a stride by
//    design), every tick, against the command (horizontal norm of the error);
//  * tilt: the angle between the body z axis and the vertical.
#include <doctest/doctest.h>

#include <deque>

#include "rig.hpp"

using namespace quadctl_test;

namespace {
struct Stats {
  double max_dz = 0.0, max_dv = 0.0, max_tilt = 0.0;
};

Stats run(PlannerRig& rig, double seconds, double settle, const Vec3& v_world_cmd) {
  const double dt = rig.params.dt;
  Stats s;
  std::deque<Vec3> window;
  Vec3 sum = Vec3::Zero();
  const int n = static_cast<int>(seconds / dt);
  for (int k = 0; k < n; ++k) {
    rig.tick();
    const double period = rig.planner.gaitScheduler().activeGait().period;
    const int w = std::max(1, static_cast<int>(std::lround(period / dt)));
    window.push_back(rig.sim.velocity());
    sum += rig.sim.velocity();
    while (static_cast<int>(window.size()) > w) {
      sum -= window.front();
      window.pop_front();
    }
    REQUIRE(rig.sim.position().allFinite());
    if ((k + 1) * dt < settle) continue;
    s.max_dz = std::max(s.max_dz, std::abs(rig.sim.position().z() - rig.height()));
    s.max_tilt = std::max(s.max_tilt, std::acos(std::min(1.0, rig.sim.rotation()(2, 2))));
    if (static_cast<int>(window.size()) == w) s.max_dv = std::max(s.max_dv, (sum / w - v_world_cmd).head<2>().norm());
  }
  return s;
}
}  // namespace

TEST_CASE("closed loop: standing recovers from a 0.3 m/s lateral kick") {
  PlannerRig rig;
  run(rig, 1.0, 0.0, Vec3::Zero());
  CHECK(rig.planner.output().gait == GaitType::Stand);
  const Vec3 p0 = rig.sim.position();
  rig.sim.kick(Vec3(0.0, 0.3, 0.0));
  double max_dz = 0.0, max_dy = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const auto& out = rig.tick();
    CHECK(out.gait == GaitType::Stand);
    max_dz = std::max(max_dz, std::abs(rig.sim.position().z() - rig.height()));
    max_dy = std::max(max_dy, std::abs(rig.sim.position().y() - p0.y()));
  }
  MESSAGE("stand kick: max |dz| " << max_dz << " m, max lateral excursion " << max_dy << " m, after 3 s |v| "
                                  << rig.sim.velocity().norm() << " m/s, offset "
                                  << (rig.sim.position() - p0).head<2>().norm() << " m");
  CHECK(max_dz < 0.02);
  CHECK(max_dy < 0.05);
  CHECK(rig.sim.velocity().norm() < 0.01);
  CHECK((rig.sim.position() - p0).head<2>().norm() < 0.01);
  for (int i = 0; i < 4; ++i) CHECK((rig.sim.feet()[i] - rig.planner.output().foot_pos[i]).norm() < 1e-12);
}

TEST_CASE("closed loop: trotting in place holds height and zero speed") {
  PlannerRig rig;
  rig.cmd.gait = GaitType::Trot;
  const Vec3 p0 = rig.sim.position();
  const Stats s = run(rig, 5.0, 1.0, Vec3::Zero());
  const double drift = (rig.sim.position() - p0).head<2>().norm();
  MESSAGE("trot in place (after 1 s): max |dz| " << s.max_dz << " m, max period-avg speed error " << s.max_dv
                                                 << " m/s, max tilt " << s.max_tilt << " rad, drift " << drift << " m");
  CHECK(rig.planner.output().gait == GaitType::Trot);
  CHECK(s.max_dz < 0.02);
  CHECK(s.max_dv < 0.05);
  CHECK(s.max_tilt < 0.05);
  CHECK(drift < 0.03);
}

TEST_CASE("closed loop: walking forward at 0.5 m/s (auto gait) tracks speed and height") {
  PlannerRig rig;
  rig.cmd.lin_vel = Vec3(0.5, 0.0, 0.0);
  const Stats s = run(rig, 7.0, 3.0, Vec3(0.5, 0.0, 0.0));
  MESSAGE("walk 0.5 m/s (after 3 s): max |dz| " << s.max_dz << " m, max period-avg speed error " << s.max_dv
                                                << " m/s, max tilt " << s.max_tilt << " rad");
  CHECK(rig.planner.output().gait == GaitType::Trot);
  CHECK(s.max_dz < 0.02);
  CHECK(s.max_dv < 0.05);
  CHECK(s.max_tilt < 0.05);
  CHECK(rig.sim.position().x() == doctest::Approx(rig.planner.output().com_pos.x()).epsilon(0.01));
}

TEST_CASE("closed loop: a lateral kick while trotting in place, side-step and walk back (Sect. 4.4)") {
  PlannerRig rig;
  rig.cmd.gait = GaitType::Trot;
  run(rig, 1.0, 0.0, Vec3::Zero());
  const Vec3 p0 = rig.sim.position();
  rig.sim.kick(Vec3(0.0, 0.6, 0.0));
  double max_dy = 0.0, max_dz = 0.0;
  bool recovery = false;  // a forced moving gait is never overridden by step recovery
  for (int k = 0; k < 2000; ++k) {
    recovery = recovery || rig.tick().status.recovery_step;
    max_dy = std::max(max_dy, std::abs(rig.sim.position().y() - p0.y()));
    max_dz = std::max(max_dz, std::abs(rig.sim.position().z() - rig.height()));
  }
  const double back = (rig.sim.position() - p0).head<2>().norm();
  MESSAGE("trot kick 0.6 m/s: max excursion " << max_dy << " m, max |dz| " << max_dz << " m, offset after 4 s "
                                              << back << " m");
  CHECK(max_dy > 0.02);  // it was pushed ...
  // ... and walked back: to within the reference's leash (the reference is
  // dragged along beyond reanchor_position, so it stops that far short of
  // the start at most, and not short of the excursion).
  const double leash = rig.planner.bodyReference().params().reanchor_position;
  CHECK(back < leash + 0.01);
  CHECK(back < max_dy - 0.05);
  CHECK_FALSE(recovery);
  CHECK(max_dz < 0.02);
  CHECK_FALSE(rig.planner.output().status.reference_reanchored);
}

TEST_CASE("closed loop: multi-gait speed profile up to trot-run and back, with a turn (Sect. 4.3)") {
  PlannerRig rig;
  const double dt = rig.params.dt;
  std::array<int, kGaitCount> seen{};
  double max_dz = 0.0, max_tilt = 0.0;
  const int n = static_cast<int>(16.0 / dt);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double v = t < 8.0 ? 1.2 * t / 6.0 : std::max(0.0, 1.2 * (14.0 - t) / 6.0);
    rig.cmd.lin_vel = Vec3(std::min(v, 1.2), 0.0, 0.0);
    rig.cmd.ang_vel = Vec3(0.0, 0.0, (t > 6.0 && t < 8.0) ? 1.0 : 0.0);
    const auto& out = rig.tick();
    seen[static_cast<int>(out.gait)]++;
    REQUIRE(rig.sim.position().allFinite());
    max_dz = std::max(max_dz, std::abs(rig.sim.position().z() - rig.height()));
    max_tilt = std::max(max_tilt, std::acos(std::min(1.0, rig.sim.rotation()(2, 2))));
  }
  MESSAGE("multi-gait 0 -> 1.2 -> 0 m/s: max |dz| " << max_dz << " m, max tilt " << max_tilt << " rad");
  for (int g = 0; g < kGaitCount; ++g) CHECK(seen[g] > 0);
  CHECK(max_dz < 0.05);  // trot-run has flight phases: looser than the 2 cm of walking
  CHECK(max_tilt < 0.1);
  CHECK(rig.planner.output().gait == GaitType::Stand);
}

TEST_CASE("closed loop: Table 2 gains tilt badly on the same rig, the tuned defaults do not") {
  PlannerParams<4> p;
  p.force.gains = PdGains::table2();
  PlannerRig paper(p), tuned;
  paper.cmd.lin_vel = tuned.cmd.lin_vel = Vec3(0.5, 0.0, 0.0);
  const Stats a = run(paper, 6.0, 3.0, Vec3(0.5, 0.0, 0.0));
  const Stats b = run(tuned, 6.0, 3.0, Vec3(0.5, 0.0, 0.0));
  MESSAGE("walk 0.5 m/s max tilt: Table 2 " << a.max_tilt << " rad, tuned " << b.max_tilt << " rad");
  CHECK(a.max_tilt > 0.2);  // roll/pitch Kd = 0.05: nearly undamped against the force lag
  CHECK(b.max_tilt < 0.05);
}

TEST_CASE("closed loop: a push while standing steps out of the stand gait, then stands again (step recovery)") {
  auto push = [](PlannerRig& rig, double dv, bool& stepped, bool& swung) {
    rig.cmd.gait = GaitType::Stand;
    run(rig, 0.5, 0.0, Vec3::Zero());
    REQUIRE((rig.planner.output().gait == GaitType::Stand));
    REQUIRE_FALSE(rig.planner.output().status.recovery_step);
    rig.sim.kick(Vec3(0.0, dv, 0.0));
    stepped = swung = false;
    for (int k = 0; k < 3000; ++k) {
      const auto& out = rig.tick();
      stepped = stepped || out.status.recovery_step;
      for (int i = 0; i < 4; ++i) swung = swung || !out.stance[i];
    }
  };
  bool stepped = false, swung = false;
  {
    PlannerRig rig;
    push(rig, 0.6, stepped, swung);  // well above recovery.speed (0.3 m/s)
    CHECK(stepped);
    CHECK(swung);
    // Calm again: back in the requested stand gait, four feet down.
    CHECK_FALSE(rig.planner.output().status.recovery_step);
    CHECK((rig.planner.output().gait == GaitType::Stand));
    for (int i = 0; i < 4; ++i) CHECK(rig.planner.output().stance[i]);
  }
  {
    PlannerRig rig;
    push(rig, 0.15, stepped, swung);  // below the threshold: the stance absorbs it
    CHECK_FALSE(stepped);
    CHECK_FALSE(swung);
  }
  {
    PlannerParams<4> p;
    p.recovery.speed = 0.0;  // disabled
    PlannerRig rig(p);
    push(rig, 0.6, stepped, swung);
    CHECK_FALSE(stepped);
    CHECK_FALSE(swung);
  }
}
