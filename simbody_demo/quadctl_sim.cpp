// quadctl_sim: the paper's Sect. 4 experiments on a simulated Unitree A1
// or Go2 (--robot, robots.hpp).
//
//   quadctl_sim [--robot {a1,go2}] --scenario {twist,turn,gaits,push,stand,stiffness,standup,outage,all} --out DIR
//               [--duration S] [--no-plots] [--noise] [--mu MU]
//               [--controller {quadctl,pipeline,planner-jt,stand,limp}] [--integrator {cpodes,cpodes-functional,cpodes-adams,rk,rk3,verlet,euler,euler-ec}]
//               [--accuracy A] [--settle S] [--log-every N] [--hold-qdes]
//               [--preset {default,paper,table2,table1,weighted}] [--ctrl-mu MU]
//               [--sensors {realistic,ideal}] [--imu-attitude-filter] [--no-foot-force] [--contact-estimate]
//               [--plant NAME] [plant overrides, see usage()] [--kick MODE DIR IMPULSE]
//
// The controller defaults to `pipeline`: quadctl's Pipeline (LowState ->
// contact and state estimation -> Controller -> LowCommand) on simulated
// sensors (robot_io.hpp: IMU noise and bias, yaw drift, encoder
// quantisation, foot-force noise and offset, one tick of latency); ground
// truth is used for the metrics only. `--controller quadctl` feeds the
// Controller the true state instead.
//
// The plant defaults to `realistic` (plant.hpp): joint friction, damping,
// rotor inertia and mass errors the controller's model does not have, scaled
// to the robot's actuators (adaptToRobot). Plant overrides are absolute, for
// a reduction-1 joint (every A1 joint; the Go2's hip and thigh).
//
// Each scenario writes DIR/log.csv, DIR/metrics.json and (unless --no-plots)
// PNG plots made by plot.py; with `all`, DIR/<scenario>/ for each and a
// summary table.  Exit code: 0 every scenario passed, 1 a target was
// missed or the robot fell, 2 usage or runtime error.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "quadctl/io/urdf.hpp"
#include "quadctl_sim/robots.hpp"
#include "quadctl_sim/runner.hpp"
#include "quadctl_sim/planner_jt_controller.hpp"
#include "quadctl_sim/stand_controller.hpp"
#include "quadctl_sim/quadctl_controller.hpp"
#include "quadctl_sim/pipeline_controller.hpp"

// The control stack is compiled in its own translation unit (a1_stack.cpp),
// in parallel with this one.
#include "quadctl/control/instantiate.hpp"
QUADCTL_EXTERN_CONTROL_STACK(4, 3)

#ifndef QUADCTL_SIM_PLOT_SCRIPT
#define QUADCTL_SIM_PLOT_SCRIPT "plot.py"
#endif

using namespace quadctl_sim;
// Both robots are Model<4, 3>; the name is historical.
using A1 = quadctl::Model<4, 3>;

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: quadctl_sim [--robot {a1,go2}] --scenario {twist,turn,gaits,push,stand,stiffness,standup,outage,all} --out DIR [--duration S]\n"
               "                   [--no-plots] [--noise] [--mu MU] [--controller {quadctl,pipeline,planner-jt,stand,limp}]\n"
               "                   [--integrator {cpodes,cpodes-functional,cpodes-adams,rk,rk3,verlet,euler,euler-ec}] [--accuracy A] [--settle S]\n"
               "                   [--log-every N] [--hold-qdes] [--seed N] [--quiet]\n"
               "                   [--stiffness PA] [--dissipation S_PER_M] [--vt M_PER_S]\n"
               "                   [--preset {default,paper,table2,table1,weighted}] [--ctrl-mu MU] (quadctl controller)\n"
               "                   [--sensors {realistic,ideal}] [--imu-attitude-filter] [--no-foot-force] [--contact-estimate]\n"
               "                   [--slip-gate SIGMA] [--guard-q-margin RAD] (pipeline controller: LowState from simulated sensors, estimator in the loop)\n"
               "                   [--plant {realistic,ideal,envelope-low,envelope-high}] [--damping NMS] [--coulomb NM]\n"
               "                   [--rotor-inertia KGM2] [--trunk-mass-scale F] [--leg-mass-scale F] [--payload KG]\n"
               "                   [--payload-x M] [--payload-y M] [--latency TICKS] [--plant-seed N] [--link-sigma F]\n"
               "                   [--tau-scale F] [--stop-stiffness NM_PER_RAD] [--stop-dissipation S_PER_RAD] [--kick {stand,trot,walk} {left,right,front,back} IMPULSE_NS]\n"
               "                   [--lenient-modes] [--set KEY=VALUE ...] (quadctl controller, see quadctl_controller.hpp)\n"
               "                   [--ctrl-damping NMS] [--ctrl-friction NM] [--ctrl-armature KGM2] (controller's actuator model)\n"
               "scenarios: twist, turn, gaits, push, stand, stiffness, standup, outage (and kick via --kick)\n"
               "  standup, outage: the pipeline controller's stand-up from lying and its stale-state watchdog\n");
}

bool makeDir(const std::string& d) {
  std::string cur;
  for (size_t i = 0; i <= d.size(); ++i) {
    if (i == d.size() || d[i] == '/') {
      if (!cur.empty()) mkdir(cur.c_str(), 0755);
    }
    if (i < d.size()) cur += d[i];
  }
  struct stat st;
  return stat(d.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string fmt(double x, const char* f = "%.3f") {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::vector<std::string> g_settings;  // --set key=value (quadctl and pipeline controllers)

// The pipeline's robot side (--sensors, --imu-attitude-filter, --no-foot-force).
struct SensorOptions {
  std::string name = "realistic";
  bool attitude_filter = false;
  bool foot_force = true;
  bool contact_estimate = false;
  double slip_gate = -1.0;      // --slip-gate: the estimator's Settings::slip_gate (< 0: the default)
  double guard_q_margin = -1.0;  // --guard-q-margin: GuardConfig::q_margin (< 0: the default)
};
SensorOptions g_sensors;

bool sensorNoise(const SensorOptions& o, RobotIoNoise& n) {
  n = RobotIoNoise();
  if (o.name == "ideal") {
    n.gyro_noise = n.gyro_bias_walk = n.accel_noise = n.accel_bias_walk = 0.0;
    n.gyro_bias0.setZero();
    n.accel_bias0.setZero();
    n.yaw_drift_rate = n.quat_noise = n.encoder_resolution = n.dq_noise = n.tau_noise = n.foot_force_noise = 0.0;
    n.foot_force_offset.fill(0.0);
    n.latency_ticks = 0;
  } else if (o.name != "realistic") {
    return false;
  }
  n.has_quaternion = !o.attitude_filter;
  n.has_foot_force = o.foot_force;
  return true;
}

std::unique_ptr<ControllerBase<A1>> makeController(const std::string& name, const A1& model,
                                                   const std::string& preset, double ctrl_mu) {
  if (name == "stand") return std::make_unique<StandController<A1>>(model);
  if (name == "planner-jt") return std::make_unique<PlannerJtController<A1>>(model);
  if (name == "limp") return std::make_unique<StandController<A1>>(model, StandController<A1>::limp());
  if (name == "quadctl" || name == "pipeline") {
    QuadctlController<A1>::Config cfg;
    if (!QuadctlController<A1>::presetConfig(model, preset, cfg, ctrl_mu)) return nullptr;
    std::string label = "quadctl::control::Controller (preset " + preset;
    for (const auto& kv : g_settings) {
      std::string err;
      if (!QuadctlController<A1>::applySetting(cfg, kv, err)) {
        std::fprintf(stderr, "--set: %s\n", err.c_str());
        return nullptr;
      }
      label += ", " + kv;
    }
    if (ctrl_mu > 0) label += ", controller mu " + std::to_string(ctrl_mu);
    if (name == "pipeline") {
      // The scenarios start standing and the simulated trunk has no contact
      // geometry: the Pipeline stands up from there at once (no IMU bias
      // calibration in Passive, a short gain ramp); --scenario standup starts lying.
      using PC = PipelineController<A1>;
      auto pcfg = PC::Pipe::defaultConfig(model, cfg);
      pcfg.calibrate_at_start = false;
      pcfg.startup.ramp_time = 0.05;
      pcfg.use_contact_estimate = g_sensors.contact_estimate;
      if (g_sensors.slip_gate >= 0.0) pcfg.state.kf.slip_gate = g_sensors.slip_gate;
      if (g_sensors.guard_q_margin >= 0.0) pcfg.guards.q_margin = g_sensors.guard_q_margin;
      RobotIoNoise noise;
      if (!sensorNoise(g_sensors, noise)) {
        std::fprintf(stderr, "unknown --sensors %s (realistic, ideal)\n", g_sensors.name.c_str());
        return nullptr;
      }
      label = "quadctl::control::Pipeline (sensors " + g_sensors.name + (g_sensors.attitude_filter ? ", attitude filter" : "") +
              (g_sensors.foot_force ? "" : ", no foot force") + (g_sensors.contact_estimate ? ", estimated contacts" : "") +
              (g_sensors.slip_gate >= 0.0 ? ", slip gate " + std::to_string(g_sensors.slip_gate) : "") +
              (g_sensors.guard_q_margin >= 0.0 ? ", guard q margin " + std::to_string(g_sensors.guard_q_margin) : "") +
              "; " + label.substr(label.find('(') + 1);
      return std::make_unique<PC>(model, cfg, pcfg, noise, 7, label + ")");
    }
    return std::make_unique<QuadctlController<A1>>(model, cfg, label + ")");
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, out, controller_name, preset = "default";
  double ctrl_mu = 0.0;
  RunOptions opt;
  std::string robot_name = "a1", plant_name = "realistic";  // the default plant (plant.hpp)
  std::vector<std::pair<std::string, std::string>> plant_overrides;
  std::string kick_mode, kick_dir;
  double kick_impulse = 0.0;
  double ctrl_damping = -1, ctrl_friction = -1, ctrl_armature = -1;  // < 0: the URDF's / the default
  bool plots = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenario") scenario = next();
    else if (a == "--robot") robot_name = next();
    else if (a == "--out") out = next();
    else if (a == "--duration") opt.duration = std::atof(next().c_str());
    else if (a == "--no-plots") plots = false;
    else if (a == "--noise") opt.noise = true;
    else if (a == "--mu") opt.sim.setFriction(std::atof(next().c_str()));
    else if (a == "--controller") controller_name = next();
    else if (a == "--sensors") g_sensors.name = next();
    else if (a == "--imu-attitude-filter") g_sensors.attitude_filter = true;
    else if (a == "--no-foot-force") g_sensors.foot_force = false;
    else if (a == "--contact-estimate") g_sensors.contact_estimate = true;
    else if (a == "--slip-gate") g_sensors.slip_gate = std::atof(next().c_str());
    else if (a == "--guard-q-margin") g_sensors.guard_q_margin = std::atof(next().c_str());
    else if (a == "--preset") preset = next();
    else if (a == "--ctrl-mu") ctrl_mu = std::atof(next().c_str());
    else if (a == "--settle") opt.settle = std::atof(next().c_str());
    else if (a == "--log-every") opt.log_every = std::atoi(next().c_str());
    else if (a == "--hold-qdes") opt.sim.advance_q_des = false;
    else if (a == "--seed") opt.seed = static_cast<unsigned>(std::atoi(next().c_str()));
    else if (a == "--cpodes-order") opt.sim.cpodes_order_limit = std::atoi(next().c_str());
    else if (a == "--fixed-step") opt.sim.fixed_step = std::atof(next().c_str());
    else if (a == "--accuracy") opt.sim.accuracy = std::atof(next().c_str());
    else if (a == "--quiet") opt.verbose = false;
    else if (a == "--plant") plant_name = next();
    else if (a == "--damping" || a == "--coulomb" || a == "--rotor-inertia" || a == "--trunk-mass-scale" ||
               a == "--leg-mass-scale" || a == "--payload" || a == "--payload-x" || a == "--payload-y" ||
               a == "--latency" || a == "--plant-seed" || a == "--link-sigma" || a == "--tau-scale" ||
               a == "--stop-stiffness" || a == "--stop-dissipation")
      plant_overrides.emplace_back(a, next());
    else if (a == "--kick") {  // --kick MODE DIRECTION IMPULSE
      kick_mode = next();
      kick_dir = next();
      kick_impulse = std::atof(next().c_str());
    } else if (a == "--lenient-modes") opt.strict_modes = false;
    else if (a == "--set") g_settings.push_back(next());
    else if (a == "--ctrl-damping") ctrl_damping = std::atof(next().c_str());
    else if (a == "--ctrl-friction") ctrl_friction = std::atof(next().c_str());
    else if (a == "--ctrl-armature") ctrl_armature = std::atof(next().c_str());
    else if (a == "--stiffness") opt.sim.contact.stiffness = std::atof(next().c_str());
    else if (a == "--dissipation") opt.sim.contact.dissipation = std::atof(next().c_str());
    else if (a == "--vt") opt.sim.contact.transition_velocity = std::atof(next().c_str());
    else if (a == "--integrator") {
      const std::string n = next();
      if (n == "cpodes") opt.sim.integrator = IntegratorType::CPodes;
      else if (n == "cpodes-functional") opt.sim.integrator = IntegratorType::CPodesFunctional;
      else if (n == "cpodes-adams") opt.sim.integrator = IntegratorType::CPodesAdams;
      else if (n == "rk") opt.sim.integrator = IntegratorType::RungeKuttaMerson;
      else if (n == "rk3") opt.sim.integrator = IntegratorType::RungeKutta3;
      else if (n == "verlet") opt.sim.integrator = IntegratorType::Verlet;
      else if (n == "euler") opt.sim.integrator = IntegratorType::SemiExplicitEuler2;
      else if (n == "euler-ec") opt.sim.integrator = IntegratorType::SemiExplicitEuler2ErrorControlled;
      else {
        usage();
        return 2;
      }
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      usage();
      return 2;
    }
  }
  RobotProfile robot;
  if (!robotProfile(robot_name, robot)) {
    std::fprintf(stderr, "unknown robot %s (a1, go2)\n", robot_name.c_str());
    return 2;
  }
  std::unique_ptr<A1> model_storage;
  try {
    model_storage = std::make_unique<A1>(quadctl::loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/" + robot.urdf).model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadctl_sim: %s\n", e.what());
    return 2;
  }
  const ActuatorFigures actuators = actuatorsFor(robot, *model_storage);
  if (!plantPreset(plant_name, opt.sim.plant)) {
    std::fprintf(stderr, "unknown plant preset %s (ideal, realistic, envelope-low, envelope-high)\n", plant_name.c_str());
    return 2;
  }
  adaptToRobot(opt.sim.plant, actuators);
  opt.sim.fall_geometry = robot.fall;
  opt.fall_height_ratio = 0.5;  // of the controller's nominal standing height (A1 0.149 m, Go2 0.159 m)
  opt.robot = robot.name;
  // Per-parameter plant overrides apply on top of the preset, in order.
  for (const auto& [k, v] : plant_overrides) {
    PlantConfig& p = opt.sim.plant;
    const double x = std::atof(v.c_str());
    if (k == "--damping") p.damping = x;
    else if (k == "--coulomb") p.coulomb = x;
    else if (k == "--rotor-inertia") p.rotor_inertia = x;
    else if (k == "--trunk-mass-scale") p.trunk_mass_scale = x;
    else if (k == "--leg-mass-scale") p.leg_mass_scale = x;
    else if (k == "--payload") p.payload_mass = x;
    else if (k == "--payload-x") p.payload_offset.x() = x;
    else if (k == "--payload-y") p.payload_offset.y() = x;
    else if (k == "--latency") p.latency_ticks = std::atoi(v.c_str());
    else if (k == "--plant-seed") p.seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else if (k == "--link-sigma") {
      p.link_mass_sigma = x;
      p.link_inertia_sigma = 2 * x;
      p.link_com_sigma = 0.06 * x;
    } else if (k == "--tau-scale") p.tau_scale = x;
    else if (k == "--stop-stiffness") p.stop_stiffness = x;
    else if (k == "--stop-dissipation") p.stop_dissipation = x;
    if (!std::isfinite(x) || x < 0.0 || (k == "--trunk-mass-scale" && x <= 0.0)) {
      std::fprintf(stderr, "%s: expected a finite value >= 0, got '%s'\n", k.c_str(), v.c_str());
      return 2;
    }
    if (p.name.find('+') == std::string::npos) p.name += "+";
  }
  if (!kick_mode.empty()) scenario = "kick";
  if (scenario.empty() || out.empty()) {
    usage();
    return 2;
  }
  // The default runs from simulated sensors through quadctl's Pipeline
  // (contact and state estimation in the loop); "quadctl" feeds the
  // Controller ground truth.
  if (controller_name.empty()) controller_name = "pipeline";

  std::vector<std::string> names;
  if (scenario == "all") names = {"twist", "turn", "gaits", "push"};
  else names = {scenario};

  try {
    // The controller's actuator model: the URDF's <dynamics> (damping,
    // friction) and the robot's reflected rotor inertia (robots.hpp) unless
    // overridden.
    for (int i = 0; i < A1::nj; ++i)
      model_storage->armature[i] = ctrl_armature >= 0 ? ctrl_armature
                                                      : actuators.rotor_inertia * std::pow(actuators.reduction[i % 3], 2);
    if (ctrl_damping >= 0) model_storage->damping.setConstant(ctrl_damping);
    if (ctrl_friction >= 0) model_storage->friction.setConstant(ctrl_friction);
    const A1& model = *model_storage;
    std::vector<RunResult> results;
    std::vector<std::string> dirs;
    bool all_pass = true;
    for (const auto& n : names) {
      Scenario sc;
      if (n == "kick") {
        if (!kickScenario(kick_mode, kick_dir, kick_impulse, sc)) {
          std::fprintf(stderr, "--kick MODE DIRECTION IMPULSE: MODE stand|trot|walk, DIRECTION left|right|front|back\n");
          return 2;
        }
      } else if (!scenarioByName(n, sc)) {
        std::fprintf(stderr, "unknown scenario %s\n", n.c_str());
        usage();
        return 2;
      }
      auto ctrl = makeController(controller_name, model, preset, ctrl_mu);
      if (!ctrl) {
        std::fprintf(stderr, "controller '%s' (preset '%s') is not available in this build\n", controller_name.c_str(),
                     preset.c_str());
        return 2;
      }
      const std::string dir = names.size() > 1 ? out + "/" + n : out;
      if (!makeDir(dir)) {
        std::fprintf(stderr, "cannot create %s\n", dir.c_str());
        return 2;
      }
      RunOptions o = opt;
      o.out_dir = dir;
      if (o.verbose)
        std::printf("[%s] %s (robot: %s, controller: %s, plant: %s, %.1f s)\n", n.c_str(), sc.description.c_str(),
                    robot.name.c_str(), ctrl->name().c_str(), o.sim.plant.name.c_str(),
                    o.duration > 0 ? std::min(o.duration, sc.duration) : sc.duration);
      std::fflush(stdout);
      RunResult r = runScenario(model, *ctrl, sc, o);
      if (o.verbose) {
        std::printf("[%s] %s in %.1f s wall (%.1fx real time)%s%s\n", n.c_str(), r.pass ? "PASS" : "FAIL",
                    r.wall_time, r.rtf, r.fell ? ", FELL: " : "", r.fell ? r.fall_reason.c_str() : "");
        for (const auto& f : r.failures) std::printf("    missed: %s\n", f.c_str());
      }
      std::fflush(stdout);
      if (plots) {
        const std::string cmd = std::string("/usr/bin/python3 ") + QUADCTL_SIM_PLOT_SCRIPT + " --dir '" + dir + "'";
        if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "[%s] plotting failed (%s)\n", n.c_str(), cmd.c_str());
      }
      all_pass = all_pass && r.pass;
      results.push_back(r);
      dirs.push_back(dir);
    }

    // Summary table.
    std::printf("\n%-6s %-5s %-5s %8s %8s %8s %8s %8s %8s %6s %7s\n", "scen.", "pass", "fell", "ori_max", "v_rms",
                "yaw_rms", "h_err", "tau_rat", "return", "qpfail", "RTF");
    std::printf("%-6s %-5s %-5s %8s %8s %8s %8s %8s %8s %6s %7s\n", "", "", "", "rad", "m/s", "rad/s", "m", "", "m",
                "", "x");
    for (const auto& r : results) {
      auto g = [&](const char* k) {
        auto it = r.m.find(k);
        return it == r.m.end() ? NAN : it->second;
      };
      std::printf("%-6s %-5s %-5s %8s %8s %8s %8s %8s %8s %6.0f %7.2f\n", r.scenario.c_str(), r.pass ? "yes" : "NO",
                  r.fell ? "YES" : "no", fmt(g("max_orientation_error_rad")).c_str(),
                  fmt(g("rms_forward_speed_error_mps")).c_str(), fmt(g("rms_yaw_rate_error_radps")).c_str(),
                  fmt(g("max_height_error_m")).c_str(), fmt(g("max_torque_ratio"), "%.2f").c_str(),
                  fmt(g("return_distance_m")).c_str(), g("qp_failures"), r.rtf);
    }
    // The start-up and stale-state scenarios' own figures.
    for (const auto& r : results) {
      auto g = [&](const char* k) {
        auto it = r.m.find(k);
        return it == r.m.end() ? NAN : it->second;
      };
      if (r.m.count("standup_handover_time_s"))
        std::printf("%-6s stand-up from %s m: hand-over at %s s, height error %s m, peak |tau| %s N m, "
                    "max torque step %s N m/tick\n",
                    r.scenario.c_str(), fmt(g("standup_start_height_m")).c_str(), fmt(g("standup_handover_time_s"), "%.2f").c_str(),
                    fmt(g("standup_height_error_m"), "%.4f").c_str(), fmt(g("standup_peak_torque_Nm"), "%.1f").c_str(),
                    fmt(g("standup_max_torque_step_Nm")).c_str());
      if (r.m.count("outage_start_s"))
        std::printf("%-6s outage %s s at %s s: held %s ticks, damping after %s s, final mode %s (latched: %s), "
                    "after it max |tau_ff| %s N m, max Kp %s, max |tau applied| %s N m, height %s m%s%s\n",
                    r.scenario.c_str(), fmt(g("outage_duration_s"), "%.3f").c_str(), fmt(g("outage_start_s"), "%.2f").c_str(),
                    fmt(g("outage_held_ticks"), "%.0f").c_str(), fmt(g("outage_latch_delay_s")).c_str(),
                    r.final_mode.c_str(), r.latched_fault.c_str(), fmt(g("outage_max_tau_ff_after_latch_Nm"), "%g").c_str(),
                    fmt(g("outage_max_kp_after_latch"), "%g").c_str(), fmt(g("outage_max_applied_torque_after_latch_Nm"), "%.1f").c_str(),
                    fmt(g("outage_final_height_m")).c_str(), r.collapse.empty() ? "" : "; came down: ", r.collapse.c_str());
    }
    std::printf("\n");
    for (size_t i = 0; i < results.size(); ++i) {
      std::printf("%s: %s/metrics.json, %s/log.csv", results[i].scenario.c_str(), dirs[i].c_str(), dirs[i].c_str());
      if (plots) std::printf(", %s/*.png", dirs[i].c_str());
      std::printf("\n");
    }
    return all_pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadctl_sim: %s\n", e.what());
    return 2;
  }
}
