// Closed loop on the single-rigid-body simulator: planner forces drive the
// SRB, feet land where planned.
//
// Speed tracking is measured on the moving average of the CoM velocity over
// one gait period (the stride-to-stride speed; within a stride a trotting
// body sways by design), sampled every tick after the settling time, against
// the commanded speed. Height error is the instantaneous |z - z_nominal|.
#include <doctest/doctest.h>

#include <cstdio>
#include <deque>

#include "rig.hpp"

using namespace quadctl_test;

namespace {
struct Stats {
  double max_dz = 0.0, max_dv = 0.0, max_tilt = 0.0, max_dvy = 0.0;
};

// Runs `seconds`; after `settle` s records height and period-averaged speed errors.
Stats run(PlannerRig& rig, double seconds, double settle, const Vec3& v_world_cmd) {
  const double dt = rig.params.dt;
  Stats s;
  std::deque<Vec3> window;
  Vec3 sum = Vec3::Zero();
  const int n = static_cast<int>(seconds / dt);
  for (int k = 0; k < n; ++k) {
    const PlannerOutput<4>& out = rig.tick();
    const double period = rig.planner.gaitScheduler().activeGait().period;
    const int w = std::max(1, static_cast<int>(std::lround(period / dt)));
    window.push_back(rig.sim.velocity());
    sum += rig.sim.velocity();
    while (static_cast<int>(window.size()) > w) {
      sum -= window.front();
      window.pop_front();
    }
    const double t = (k + 1) * dt;
    REQUIRE(rig.sim.position().allFinite());
    if (t < settle) continue;
    (void)out;
    s.max_dz = std::max(s.max_dz, std::abs(rig.sim.position().z() - rig.height()));
    s.max_tilt = std::max(s.max_tilt, std::acos(std::min(1.0, rig.sim.rotation()(2, 2))));
    if (static_cast<int>(window.size()) == w) {
      const Vec3 avg = sum / w;
      s.max_dv = std::max(s.max_dv, (avg - v_world_cmd).head<2>().norm());
      s.max_dvy = std::max(s.max_dvy, std::abs(avg.y() - v_world_cmd.y()));
    }
  }
  return s;
}
}  // namespace

TEST_CASE("closed loop: standing recovers from a 0.3 m/s lateral kick") {
  PlannerRig rig;
  run(rig, 0.5, 0.0, Vec3::Zero());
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
  MESSAGE("stand kick: max |dz| " << max_dz << " m, max lateral excursion " << max_dy << " m, final |v| "
                                  << rig.sim.velocity().norm() << " m/s, final offset "
                                  << (rig.sim.position() - p0).norm() << " m");
  CHECK(max_dz < 0.02);
  CHECK(max_dy < 0.10);
  CHECK(rig.sim.velocity().norm() < 0.01);
  CHECK((rig.sim.position() - p0).head<2>().norm() < 0.01);
  for (int i = 0; i < 4; ++i) CHECK((rig.sim.feet()[i] - rig.planner.output().foot_pos[i]).norm() < 1e-12);
}

TEST_CASE("closed loop: trotting in place holds height and zero speed") {
  PlannerRig rig;
  rig.cmd.gait = GaitType::Trot;
  const Vec3 p0 = rig.sim.position();
  const Stats s = run(rig, 5.0, 1.0, Vec3::Zero());
  MESSAGE("trot in place: max |dz| " << s.max_dz << " m, max period-avg speed error " << s.max_dv
                                     << " m/s, max tilt " << s.max_tilt << " rad, drift "
                                     << (rig.sim.position() - p0).head<2>().norm() << " m");
  CHECK(rig.planner.output().gait == GaitType::Trot);
  CHECK(s.max_dz < 0.02);
  CHECK(s.max_dv < 0.05);
  CHECK((rig.sim.position() - p0).head<2>().norm() < 0.05);
}

TEST_CASE("closed loop: walking forward at 0.5 m/s (auto gait) tracks speed and height") {
  PlannerRig rig;
  rig.cmd.v_cmd = Vec3(0.5, 0.0, 0.0);
  const Stats s = run(rig, 7.0, 3.0, Vec3(0.5, 0.0, 0.0));
  MESSAGE("walk 0.5 m/s: max |dz| " << s.max_dz << " m, max period-avg speed error " << s.max_dv
                                    << " m/s (lateral " << s.max_dvy << "), max tilt " << s.max_tilt << " rad");
  CHECK(rig.planner.output().gait == GaitType::Trot);
  CHECK(s.max_dz < 0.02);
  CHECK(s.max_dv < 0.05);
  CHECK(rig.sim.position().x() > 2.5);
}

TEST_CASE("closed loop: multi-gait speed profile up to trot-run and back, and a turn") {
  PlannerRig rig;
  const double dt = rig.params.dt;
  std::array<int, kGaitCount> seen{};
  double max_dz = 0.0, max_tilt = 0.0;
  const int n = static_cast<int>(16.0 / dt);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double v = t < 8.0 ? 1.2 * t / 6.0 : std::max(0.0, 1.2 * (14.0 - t) / 6.0);
    rig.cmd.v_cmd = Vec3(std::min(v, 1.2), 0.0, 0.0);
    rig.cmd.w_cmd = Vec3(0.0, 0.0, (t > 6.0 && t < 8.0) ? 1.0 : 0.0);
    const auto& out = rig.tick();
    seen[static_cast<int>(out.gait)]++;
    REQUIRE(rig.sim.position().allFinite());
    max_dz = std::max(max_dz, std::abs(rig.sim.position().z() - rig.height()));
    max_tilt = std::max(max_tilt, std::acos(std::min(1.0, rig.sim.rotation()(2, 2))));
  }
  MESSAGE("multi-gait: max |dz| " << max_dz << " m, max tilt " << max_tilt << " rad");
  for (int g = 0; g < kGaitCount; ++g) CHECK(seen[g] > 0);
  CHECK(max_dz < 0.05);
  CHECK(max_tilt < 0.2);
  CHECK(rig.planner.output().gait == GaitType::Stand);
}
