// control_loop [path/to/a1.urdf]: the shape of a real control loop around
// quadctl::control::Controller, without a simulator (simbody_demo/ closes
// the loop). The robot state here is the A1 standing still at the nominal
// stance; every tick would normally come from the state estimator.
//
//   1. standing: the WBC's feed-forward torques carry the robot's weight
//      (the four stance forces sum to m g);
//   2. a 0.4 m/s trot command: the gait scheduler leaves Stand, two legs
//      swing (Kp > 0 on them, 0 on the stance legs);
//   3. a NaN in the state: the tick still returns a finite command, the
//      diagnostics say why and the controller falls back to its safe mode.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "quadctl/control/controller.hpp"
#include "quadctl/io/urdf.hpp"

using namespace quadctl;
using A1 = Model<4, 3>;
using Ctl = control::Controller<A1>;

static void print(const char* title, const Ctl& ctl, const Ctl::Output& out) {
  const auto& dg = ctl.diagnostics();
  std::printf("%s\n  gait %s, stance %d%d%d%d, mode %s (reason: %s), tick %.1f us (WBC %.1f us)\n", title,
              planner::gaitName(dg.gait), dg.stance[0], dg.stance[1], dg.stance[2], dg.stance[3],
              control::toString(dg.mode), dg.reason_text, dg.stage_us[static_cast<int>(control::Stage::Total)],
              dg.stage_us[static_cast<int>(control::Stage::Wbc)]);
  std::printf("  %-6s %9s %9s %9s %7s %6s\n", "joint", "q_des", "v_des", "tau_ff", "Kp", "Kd");
  for (int i = 0; i < A1::nj; ++i)
    std::printf("  %-6d %9.4f %9.4f %9.3f %7.1f %6.2f\n", i, out.q_des[i], out.v_des[i], out.tau_ff[i], out.kp[i],
                out.kd[i]);
}

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf";
  A1 model;
  try {
    model = loadUrdf<4, 3>(path).model;  // allocates: once, before the loop
  } catch (const UrdfError& e) {
    std::fprintf(stderr, "control_loop: %s\n", e.what());
    return 1;
  }
  // A1 defaults: Table 3 hierarchy, inscribed friction pyramid. On the heap,
  // once: the fixed-size storage makes it ~470 KB, too much for a stack.
  const auto owner = std::make_unique<Ctl>(model);
  Ctl& ctl = *owner;
  const double dt = ctl.config().planner.dt;

  Ctl::State state;
  state.q = control::nominalConfiguration(model, ctl.config().base_height, ctl.config().q_nominal);
  state.contact = {true, true, true, true};
  Ctl::Command command;  // zero twist: stand

  const Ctl::Output* out = nullptr;
  for (int k = 0; k < 200; ++k, state.time += dt) out = &ctl.tick(state, command);
  print("1. standing, 200 ticks", ctl, *out);
  double fz = 0.0;
  for (const Vec3& f : ctl.wholeBodyController().solution().force) fz += f.z();
  std::printf("  stance forces sum to %.2f N; m g = %.2f N\n", fz, -model.totalMass() * model.gravity.z());

  command.lin_vel = Vec3(0.4, 0.0, 0.0);
  for (int k = 0; k < 200; ++k, state.time += dt) out = &ctl.tick(state, command);
  print("2. trot command 0.4 m/s, 200 more ticks (state held: no simulator here)", ctl, *out);

  state.v[7] = std::numeric_limits<double>::quiet_NaN();  // a broken encoder velocity
  out = &ctl.tick(state, command);
  print("3. NaN joint velocity", ctl, *out);
  return out->allFinite() && ctl.diagnostics().safe_mode ? 0 : 1;
}
