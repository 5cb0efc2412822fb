#pragma once
// Closed-loop rig for the planner tests: MotionPlanner + SrbSimulator.
//
// With `mismatch` (the default) the simulated body is not the planner's
// model: mass +10 %, inertia +30 %, and the contact forces reach the body
// through a 10 ms first-order lag with per-leg gain errors of up to 10 %
// (standing in for the whole-body controller's force tracking). Without it
// the loop is exact and the errors are at round-off level, which tests little.
#include "quadctl/planner/planner_all.hpp"
#include "quadctl/planner/srb_simulator.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

namespace quadctl_test {
using namespace quadctl;
using namespace quadctl::planner;

struct PlannerRig {
  PlannerParams<4> params;
  MotionPlanner<4> planner;
  SrbSimulator<4> sim;
  MotionCommand cmd;

  static SrbInertia trueBody(const SrbInertia& model, bool mismatch) {
    SrbInertia b = model;
    if (mismatch) {
      b.mass *= 1.1;
      b.inertia *= 1.3;
    }
    return b;
  }

  explicit PlannerRig(const PlannerParams<4>& p = PlannerParams<4>(), bool mismatch = true)
      : params(p), planner(p), sim(trueBody(p.force.body, mismatch)) {
    std::array<Vec3, 4> feet;
    for (int i = 0; i < 4; ++i) {
      feet[i] = p.foothold.hip_offset[i];
      feet[i].z() = p.foothold.ground_height;
    }
    sim.reset(Vec3(0.0, 0.0, p.body.ground_height + p.body.nominal_height), Mat3::Identity(), feet);
    if (mismatch) {
      SrbImperfections<4> imp;
      imp.force_time_constant = 0.01;
      imp.force_gain = {1.1, 0.9, 0.92, 1.08};
      sim.setImperfections(imp);
    }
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
