// joint_limit_task [path/to/a1.urdf]: adding a task to the whole-body
// controller without touching the library. joint_limit_task.hpp defines
// JointLimitAvoidance<Model> (one acceleration bound per joint); here it is
//
//   1. given to the WBC alone, on the A1 standing on three feet with the
//      front-left foot asked to rise 6 cm at once and its joints kept within
//      +-0.03 rad of where they are: without the task that leg accelerates
//      past what the range allows over the task's 50 ms look-ahead; with it
//      at priority 1 (above the motion tasks) it does not, and the swing-foot
//      task gives way;
//   2. run inside the Controller for 400 ticks with a 0.4 m/s command: the
//      tick works as before, with the task's rows in the hierarchy every
//      tick, no safe mode, and the gait the speed asks for (trot-walk).
//      There is no simulator here, so the base is moved along the planner's
//      reference (joints held): a state held in place falls 0.2 m behind
//      the reference within 0.8 s, and the divergence monitor
//      (control/divergence_monitor.hpp) then rightly forces the stand gait.
//
// Exit code 0 when all of that holds.
#include <cmath>
#include <cstdio>
#include <string>

#include "joint_limit_task.hpp"
#include "quadctl/control/controller.hpp"
#include "quadctl/io/urdf.hpp"

using namespace quadctl;
using A1 = Model<4, 3>;
using JL = JointLimitAvoidance<A1>;
using Wbc = wbc::WholeBodyController<A1, JL>;  // the paper's nine tasks + JL (task index 9)
using Ctl = control::Controller<A1, JL>;
constexpr int kJl = wbc::kTaskCount;

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf";
  A1 model;
  try {
    model = loadUrdf<4, 3>(path).model;
  } catch (const UrdfError& e) {
    std::fprintf(stderr, "joint_limit_task: %s\n", e.what());
    return 1;
  }
  bool ok = true;

  // ---- 1. the WBC alone ---------------------------------------------------------
  {
    static Wbc wbc(model, control::makeControllerConfig(model).wbc);  // large: not on the stack
    const auto cc = control::makeControllerConfig(model);
    const A1::ConfigVector q = control::nominalConfiguration(model, cc.base_height, cc.q_nominal);
    const A1::TangentVector v = A1::TangentVector::Zero();
    Data<A1> d;
    computeAllTerms(model, d, q, v);
    wbc::WbcReference<4> ref;
    ref.com_pos = d.com;
    ref.R = d.oMb.R;
    ref.stance = {false, true, true, true};  // front-left in swing
    ref.foot_pos = d.foot_pos;
    ref.foot_pos[0] += Vec3(0.0, 0.0, 0.06);  // lift it 6 cm
    for (int l = 1; l < 4; ++l) ref.force[l] = Vec3(0.0, 0.0, model.totalMass() * 9.81 / 3.0);

    JL& task = wbc.extraTask<0>();
    task.horizon = 0.05;
    for (int i = 0; i < 3; ++i) {  // front-left hip, thigh, calf within +-0.03 rad
      task.range_lo[i] = q[7 + i] - 0.03;
      task.range_hi[i] = q[7 + i] + 0.03;
    }
    // Off: the paper's tasks alone. On: priority 1, with the contact motion.
    BoundedVector<Wbc::kNZ> z_off;
    double swing_res[2] = {0.0, 0.0};
    for (int on = 0; on < 2; ++on) {
      wbc.config().extra_tasks[0] = {on ? 1 : -1, 1.0};
      if (!wbc.solve(d, q, v, ref).success) {
        std::printf("WBC failed (%s)\n", on ? "with the task" : "without it");
        return 1;
      }
      if (!on) z_off = wbc.solution().z;
      const auto rep = wbc.report();
      swing_res[on] = rep.tasks[static_cast<int>(wbc::TaskId::SwingFootPosition)].eq_residual;
      const auto& a = wbc.solution().vdot;
      std::printf("%s: front-left qdd %+7.1f %+7.1f %+7.1f rad/s^2, %d levels, swing-foot task residual %.2f m/s^2\n",
                  on ? "with the joint-limit task" : "without it              ", a[6], a[7], a[8],
                  rep.solver.num_levels, swing_res[on]);
    }
    // The task's rows (filled in the last solve) at both solutions.
    const double excess_off = wbc.taskRows(kJl).inequalityViolation(z_off);
    const double excess_on = wbc.taskRows(kJl).inequalityViolation(wbc.solution().z);
    std::printf("joint acceleration beyond the task's bound: %.2f rad/s^2 without it, %.2g with it\n", excess_off,
                excess_on);
    ok = ok && excess_off > 1.0 && excess_on < 1e-8 && swing_res[1] > swing_res[0];
  }

  // ---- 2. inside the Controller ------------------------------------------------
  {
    static Ctl ctl(model);
    ctl.config().wbc.extra_tasks[0] = {1, 1.0};
    ctl.extraTask<0>().margin = 0.05;
    const double dt = ctl.config().planner.dt;
    Ctl::State state;
    state.q = control::nominalConfiguration(model, ctl.config().base_height, ctl.config().q_nominal);
    state.contact = {true, true, true, true};
    Ctl::Command command;
    command.lin_vel = Vec3(0.4, 0.0, 0.0);
    int safe = 0, active = 0;
    for (int k = 0; k < 400; ++k, state.time += dt) {
      const auto& out = ctl.tick(state, command);
      safe += ctl.diagnostics().safe_mode || !out.allFinite();
      active += ctl.wholeBodyController().taskRows(kJl).rowsIn() == 12;
      const Vec3 v_ref = ctl.planner().output().com_vel;  // the base follows the plan (see the top)
      state.q.head<3>() += dt * v_ref;
      state.v.head<3>() = v_ref;
    }
    const auto& dg = ctl.diagnostics();
    std::printf("controller with the task: 400 ticks, gait %s, divergence %s, %d safe-mode ticks, task rows in %d "
                "ticks, %d levels, tick %.1f us\n",
                planner::gaitName(dg.gait), control::toString(dg.divergence), safe, active, dg.wbc.num_levels,
                dg.stage_us[static_cast<int>(control::Stage::Total)]);
    ok = ok && safe == 0 && active == 400 && dg.gait == planner::GaitType::TrotWalk &&
         dg.divergence == control::DivergenceLevel::None;
  }
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
