// The planner is generic in the leg count: a hexapod with a tripod gait.
#include <doctest/doctest.h>

#include "quadctl/planner/planner_all.hpp"
#include "quadctl/planner/srb_simulator.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::planner;

TEST_CASE("planner: six legs, tripod gait, closed loop on the SRB") {
  PlannerParams<6> p;
  // Legs 0..5: front, middle, rear on the left (even) and right (odd).
  p.foothold.hip_offset = {Vec3(0.25, 0.15, 0), Vec3(0.25, -0.15, 0), Vec3(0.0, 0.2, 0),
                           Vec3(0.0, -0.2, 0),  Vec3(-0.25, 0.15, 0), Vec3(-0.25, -0.15, 0)};
  Gait<6> tripod;
  tripod.type = GaitType::Trot;
  tripod.period = 0.5;
  tripod.duty = 0.5;
  tripod.offset = {0.0, 0.5, 0.5, 0.0, 0.0, 0.5};  // {0, 3, 4} and {1, 2, 5}
  tripod.min_stance_legs = 3;
  p.gait.gaits[static_cast<int>(GaitType::Trot)] = tripod;

  MotionPlanner<6> planner(p);
  SrbSimulator<6> sim(p.force.body);
  std::array<Vec3, 6> feet;
  for (int i = 0; i < 6; ++i) feet[i] = p.foothold.hip_offset[i];
  sim.reset(Vec3(0, 0, p.body.nominal_height), Mat3::Identity(), feet);
  planner.reset(sim.measured());
  MotionCommand cmd;
  cmd.gait = GaitType::Trot;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  int min_down = 6, lifts = 0;
  double max_dz = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const auto& out = planner.update(sim.measured(), cmd);
    sim.step(p.dt, out.stance, out.foot_pos, out.force);
    int down = 0;
    for (bool s : out.stance) down += s;
    if (k > 100) min_down = std::min(min_down, down);
    for (int i = 0; i < 6; ++i) lifts += planner.gaitScheduler().leg(i).lifted_off;
    if (k > 500) max_dz = std::max(max_dz, std::abs(sim.position().z() - p.body.nominal_height));
  }
  CHECK(min_down == 3);
  CHECK(lifts >= 6 * 7);
  CHECK(max_dz < 0.02);
  CHECK(sim.velocity().x() == doctest::Approx(0.3).epsilon(0.2));
}
