// One full planner tick allocates nothing: stand, trot (two feet) and flight.
#include <doctest/doctest.h>

#include "alloc_counter.hpp"
#include "rig.hpp"

using namespace quadctl_test;

TEST_CASE("planner tick is heap-free in stand, trot and flight") {
  PlannerRig rig;
  SUBCASE("stand") {
    for (int k = 0; k < 100; ++k) rig.tick();
    REQUIRE(rig.planner.output().gait == GaitType::Stand);
    const MeasuredState<4> m = rig.sim.measured();
    NoHeapScope scope;
    const auto& out = rig.planner.update(m, rig.cmd);
    CHECK(scope.allocations() == 0);
    CHECK(out.status.force_source == ForceSource::Qp);
  }
  SUBCASE("trot, two feet down") {
    rig.cmd.gait = GaitType::Trot;
    rig.cmd.lin_vel = Vec3(0.4, 0.0, 0.0);
    for (int k = 0; k < 600; ++k) rig.tick();
    while (rig.planner.gaitScheduler().stanceCount() != 2) rig.tick();
    const MeasuredState<4> m = rig.sim.measured();
    NoHeapScope scope;
    const auto& out = rig.planner.update(m, rig.cmd);
    CHECK(scope.allocations() == 0);
    CHECK(out.status.force_source == ForceSource::Qp);
  }
  SUBCASE("trot-run flight phase") {
    rig.cmd.gait = GaitType::TrotRun;
    rig.cmd.lin_vel = Vec3(1.0, 0.0, 0.0);
    for (int k = 0; k < 600; ++k) rig.tick();
    MeasuredState<4> m = rig.sim.measured();
    int guard = 0;
    // Tick until the NEXT planner tick will be a flight tick, then measure that tick.
    while (true) {
      PlannerRig copy = rig;  // cheap: all fixed-size
      copy.tick();
      if (copy.planner.gaitScheduler().stanceCount() == 0) break;
      rig.tick();
      REQUIRE(++guard < 1000);
    }
    m = rig.sim.measured();
    NoHeapScope scope;
    const auto& out = rig.planner.update(m, rig.cmd);
    CHECK(scope.allocations() == 0);
    CHECK(out.status.force_source == ForceSource::NoContact);
  }
}
