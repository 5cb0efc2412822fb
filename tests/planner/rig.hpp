#pragma once
// Closed-loop rig for the planner tests: MotionPlanner + SrbSimulator.
#include "quadctl/planner/planner_all.hpp"

namespace quadctl_test {
using namespace quadctl;
using namespace quadctl::planner;

struct PlannerRig {
  PlannerParams<4> params;
  MotionPlanner<4> planner;
  SrbSimulator<4> sim;
  MotionCommand cmd;

  explicit PlannerRig(const PlannerParams<4>& p = PlannerParams<4>())
      : params(p), planner(p), sim(p.force.body) {
    std::array<Vec3, 4> feet;
    for (int i = 0; i < 4; ++i) {
      feet[i] = p.foothold.hip_offset[i];
      feet[i].z() = p.foothold.ground_height;
    }
    sim.reset(Vec3(0.0, 0.0, p.body.ground_height + p.body.nominal_height), Mat3::Identity(), feet);
    planner.reset(sim.measured());
  }
  const PlannerOutput<4>& tick() {
    const PlannerOutput<4>& out = planner.update(sim.measured(), cmd);
    sim.step(params.dt, out.stance, out.foot_pos, out.force);
    return out;
  }
  double height() const { return params.body.ground_height + params.body.nominal_height; }
};
}  // namespace quadctl_test
