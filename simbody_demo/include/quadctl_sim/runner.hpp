#pragma once
// runScenario: executes one Scenario (scenarios.hpp) on the simulated plant
// (simulation.hpp, plant.hpp) with one controller: settle, command profile,
// pushes and trunk torques, the control loop, fall detection; metrics come
// from metrics.hpp, pass / fail from gates.hpp, files from run_log.hpp
// (log.csv) and metricsJson (metrics.json).
//
// Time: the robot starts standing at t = 0 and settles for `settle` s with
// a zero command; the scenario clock ts = t - settle starts after that and
// every metric is taken over ts >= 0.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/model/data.hpp"
#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/gates.hpp"
#include "quadctl_sim/logger.hpp"
#include "quadctl_sim/metrics.hpp"
#include "quadctl_sim/push.hpp"
#include "quadctl_sim/run_log.hpp"
#include "quadctl_sim/scenarios.hpp"
#include "quadctl_sim/sensor.hpp"
#include "quadctl_sim/simulation.hpp"

namespace quadctl_sim {

struct RunOptions {
  SimConfig sim;
  double settle = 0.5;        ///< s standing before the scenario clock starts
  double duration = -1.0;     ///< s, < 0: the scenario's own
  bool noise = false;         ///< IMU-like noise and one tick of latency
  unsigned seed = 1;
  std::string out_dir;        ///< empty: no files
  int log_every = 1;          ///< log one row every N ticks
  bool verbose = true;
  bool strict_modes = true;   ///< gates.hpp: fail on QP failures and safe-mode ticks
  /// > 0: fall height = this times the controller's nominal standing height
  /// (instead of sim.fall_height), so it follows the robot.
  double fall_height_ratio = 0.0;
  std::string robot = "a1";   ///< for metrics.json
};

struct RunResult {
  std::string scenario;
  bool pass = false;
  bool fell = false;
  std::string fall_reason;
  std::vector<std::string> failures;  ///< which targets were missed
  std::map<std::string, double> m;    ///< numeric metrics (also in metrics.json)
  std::vector<std::string> gaits_seen;
  std::string final_mode;     ///< the controller's mode at the end (ModeStatus; empty: none)
  std::string latched_fault;  ///< its latched fault at the end
  std::string collapse;       ///< outage: how the damped robot came down (not a failure)
  double sim_time = 0, wall_time = 0, rtf = 0;
};

namespace detail {

/// Unwraps an angle sequence (yaw) across +-pi.
struct Unwrap {
  bool init = false;
  double prev = 0, value = 0;
  double operator()(double a) {
    if (!init) {
      prev = value = a;
      init = true;
    }
    value += std::remainder(a - prev, 2 * M_PI);
    prev = a;
    return value;
  }
};

template <class ModelT>
void writeMetricsJson(const std::string& path, const Scenario& sc, const ControllerBase<ModelT>& ctrl,
                      const RunResult& res, const RunOptions& opt, const Simulation<ModelT>& sim) {
  JsonWriter j;
  j.str("scenario", sc.name);
  j.str("robot", opt.robot);
  j.str("description", sc.description);
  j.str("controller", ctrl.name());
  j.boolean("pass", res.pass);
  j.boolean("fell", res.fell);
  j.str("fall_reason", res.fall_reason);
  j.strList("failures", res.failures);
  j.strList("gaits_seen", res.gaits_seen);
  if (!res.final_mode.empty()) {
    j.str("final_mode", res.final_mode);
    j.str("latched_fault", res.latched_fault);
  }
  if (sc.outage_start >= 0) j.str("collapse_after_damping", res.collapse);
  for (const auto& kv : res.m) {
    const std::string& k = kv.first;
    if (k == "ticks" || k == "qp_failures" || k == "pushes" || k == "pushes_evaluated" || k == "safe_mode_ticks" ||
        k == "non_finite_commands" || k == "outage_held_ticks" || k == "outage_ticks_not_damping_after_latch" ||
        k == "outage_final_damping" || k == "outage_stale_latched")
      j.integer(k, static_cast<long>(kv.second));
    else
      j.num(k, kv.second);
  }
  j.num("settle_s", opt.settle);  // plus the controller's startupTime()
  j.num("control_dt_s", opt.sim.control_dt);
  j.str("integrator", toString(opt.sim.integrator));
  j.num("integrator_accuracy", opt.sim.accuracy);
  j.integer("integrator_steps", sim.integrator().getNumStepsTaken());
  j.integer("integrator_error_test_failures", sim.integrator().getNumErrorTestFailures());
  j.integer("integrator_realizations", sim.integrator().getNumRealizations());
  j.num("contact_stiffness_Pa", opt.sim.contact.stiffness);
  j.num("contact_dissipation_s_per_m", opt.sim.contact.dissipation);
  j.num("friction_transition_velocity_mps", opt.sim.contact.transition_velocity);
  j.num("mu", opt.sim.contact.mu_static);
  j.boolean("noise", opt.noise);
  j.boolean("advance_q_des", opt.sim.advance_q_des);
  const PlantConfig& p = opt.sim.plant;
  j.str("plant", p.name);
  j.num("plant_damping_Nms_per_rad", p.damping);
  j.num("plant_coulomb_Nm", p.coulomb);
  j.num("plant_rotor_inertia_kgm2", p.rotor_inertia);
  j.num("plant_trunk_mass_scale", p.trunk_mass_scale);
  j.num("plant_leg_mass_scale", p.leg_mass_scale);
  j.num("plant_payload_kg", p.payload_mass);
  j.num("plant_payload_offset_x_m", p.payload_offset.x());
  j.num("plant_payload_offset_y_m", p.payload_offset.y());
  j.integer("plant_latency_ticks", p.latency_ticks);
  j.integer("plant_seed", p.seed);
  j.num("plant_mass_kg", sim.plantMass());
  j.num("model_mass_kg", sim.model().totalMass());
  j.num("fall_height_m", sim.config().fall_height);
  j.numList("tau_max_Nm", [&] {
    std::vector<double> v;
    for (int i = 0; i < ModelT::nj; ++i) v.push_back(sim.model().tau_max[i]);
    return v;
  }());
  j.numList("plant_reduction", std::vector<double>(p.reduction.begin(), p.reduction.end()));
  j.num("plant_gear_ratio", p.gear_ratio);
  j.num("plant_speed_knee_radps", p.speed_knee);
  j.num("plant_speed_max_radps", p.speed_max);
  j.num("plant_stop_stiffness_Nm_per_rad", p.stop_stiffness);
  j.num("plant_stop_dissipation_s_per_rad", p.stop_dissipation);
  j.numList("push_times_s", [&] {
    std::vector<double> v;
    for (const auto& q : sc.pushes) v.push_back(q.start);
    return v;
  }());
  j.save(path);
}

}  // namespace detail

template <class ModelT>
RunResult runScenario(const ModelT& model, ControllerBase<ModelT>& ctrl, const Scenario& sc, const RunOptions& opt) {
  using Cfg = typename ModelT::ConfigVector;
  using Tan = typename ModelT::TangentVector;
  constexpr int L = ModelT::kLegs;
  constexpr int nj = ModelT::nj;
  using quadctl::Mat3;
  using quadctl::Vec3;

  RunResult res;
  res.scenario = sc.name;
  const double duration = opt.duration > 0 ? std::min(opt.duration, sc.duration) : sc.duration;
  const double dt = opt.sim.control_dt;
  // A controller with a start-up (the Pipeline stands up first) gets that
  // much more settle time before the scenario clock starts.
  const double settle = opt.settle + ctrl.startupTime();

  SimConfig simcfg = opt.sim;
  if (opt.fall_height_ratio > 0.0) simcfg.fall_height = opt.fall_height_ratio * ctrl.nominalHeight();
  Simulation<ModelT> sim(model, simcfg);
  Sensor<ModelT> sensor(opt.noise, SensorNoise(), opt.seed);
  quadctl::Data<ModelT> data(model);

  // Initial state: nominal standing posture, feet just touching; or lying on
  // the folded legs (Scenario::start_lying).
  Cfg q0 = quadctl::neutralConfiguration(model);
  q0.template tail<nj>() = ctrl.nominalJoints();
  if (sc.start_lying) {
    typename ModelT::JointVector q_lie;
    if (!ctrl.lyingJoints(q_lie))
      throw std::runtime_error("scenario " + sc.name + " starts lying: controller '" + ctrl.name() +
                               "' has no stand-up (use --controller pipeline)");
    q0.template tail<nj>() = q_lie;
  }
  if (sc.outage_start >= 0 && !ctrl.setStateDelivery(true))
    throw std::runtime_error("scenario " + sc.name + ": controller '" + ctrl.name() +
                             "' has no robot interface whose state could stop (use --controller pipeline)");
  q0[2] = sim.standingBaseHeight(q0);
  sim.initialize(q0, Tan::Zero(), JointCommand<nj>());
  {
    ControllerInput<ModelT> in0 = sensor.read(sim.measure());
    in0.contact.fill(true);
    ctrl.reset(in0);
  }

  // Pushes in simulation time, snapped to the tick grid so the held force
  // delivers exactly magnitude * duration.
  std::vector<Push> pushes = sc.pushes;
  for (auto& p : pushes) {
    p.start = std::round((p.start + settle) / dt) * dt;
    p.duration = std::round(p.duration / dt) * dt;
  }

  RunLog<ModelT> log(opt.out_dir.empty() ? std::string() : opt.out_dir + "/log.csv", ctrl.stageNames());
  const double mg = sim.plantMass() * std::abs(model.gravity.z());  // what the ground carries
  ScenarioMetrics<L> metrics(sc, pushes, mg);

  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  const long n_ticks = static_cast<long>(std::llround((settle + duration) / dt));
  JointCommand<nj> last_cmd;
  bool have_cmd = false;
  Mat3 R_own = Mat3::Identity();
  bool own_init = false;
  detail::Unwrap yaw_unwrap, yaw_ref_unwrap;
  typename ModelT::JointVector tau_prev = sim.measure().tau_applied;  // the first command's step counts
  bool outage_on = false;

  for (long k = 0; k <= n_ticks; ++k) {
    const double t = sim.measure().t;
    const double ts = t - settle;
    const FallStatus fs = sim.checkFall();
    if (fs.fell) {
      // Lying before the stand-up has handed over, the trunk is low and the
      // folded legs are near the ground: that posture is not a fall (a tilt
      // or a non-finite state still is). After a latched damping in the
      // outage scenario, coming down is the stated safe outcome: recorded.
      const bool posture = fs.reason.rfind("trunk height", 0) == 0 || fs.reason.find("touches the ground") != std::string::npos;
      if (sc.start_lying && ts < 0 && !metrics.standupDone() && posture) {
      } else if (metrics.outageLatched() && fs.reason != "non-finite state") {
        if (res.collapse.empty()) res.collapse = fs.reason + " at t = " + std::to_string(ts) + " s (scenario time)";
      } else {
        res.fell = true;
        res.fall_reason = fs.reason + " at t = " + std::to_string(ts) + " s (scenario time)";
        break;
      }
    }
    if (k == n_ticks) break;
    if (sc.outage_start >= 0) {  // the state stops arriving (Scenario::outage_start)
      const bool off = ts >= sc.outage_start - 1e-9 && ts < sc.outage_start + sc.outage_duration - 1e-9;
      if (off != outage_on) ctrl.setStateDelivery(!off);
      outage_on = off;
    }
    const ControllerInput<ModelT>& in = sensor.read(sim.measure());
    const MotionCommand vc = sc.command(ts);

    const auto tc0 = std::chrono::steady_clock::now();
    const ControllerOutput<ModelT>& out = ctrl.tick(in, vc);
    const double tctrl = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc0).count();
    TickSample<L> s;
    s.estimates = out.estimates;
    s.has_est = out.has_state_estimate;
    s.est_pos = out.est_base_pos;
    s.est_vel = out.est_base_vel;
    s.est_R = out.est_R;
    s.command_finite = out.cmd.allFinite();
    if (s.command_finite) {
      last_cmd = out.cmd;
      have_cmd = true;
    }  // else hold the previous command (a driver ignores a corrupt packet)
    if (have_cmd) sim.setCommand(last_cmd);
    sim.setPushForce(pushForceAt(pushes, t));
    Vec3 trunk_torque = Vec3::Zero();
    for (const auto& st : sc.torques)
      if (ts >= st.start - 1e-9 && ts < st.start + st.duration - 1e-9) trunk_torque += st.torque;
    sim.setTrunkTorque(trunk_torque);

    // ---- measurement-derived quantities --------------------------------------
    const auto& mm = sim.measure();  // same state, torques of the new command
    const Mat3 R = quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(mm.q));
    Vec3 rpy = quadctl::rpyFromRotation(R);
    const Vec3 w_body = R.transpose() * mm.v.template segment<3>(3);
    rpy.z() = yaw_unwrap(rpy.z());
    const double psi = rpy.z();
    const Vec3 vw = mm.v.template head<3>();
    quadctl::forwardKinematics(model, data, mm.q, mm.v);
    const Vec3 com = quadctl::centerOfMass(model, data);
    const Vec3 com_vel = quadctl::centerOfMassVelocity(model, data);

    // Reference: the controller's, or the command integrated here.
    if (!own_init || ts < 0) {
      R_own = R;
      own_init = true;
    } else {
      R_own = R_own * quadctl::expSO3(vc.ang_vel * dt);
    }
    const Mat3 R_ref = out.has_reference ? out.R_ref : R_own;
    Vec3 rpy_ref = quadctl::rpyFromRotation(R_ref);
    rpy_ref.z() = yaw_ref_unwrap(rpy_ref.z());
    const Vec3 w_ref_body = out.has_reference ? Vec3(R_ref.transpose() * out.omega_ref) : vc.ang_vel;

    s.t = t;
    s.ts = ts;
    s.base_pos = mm.q.template head<3>();
    s.base_vel = vw;
    s.R = R;
    s.rpy = rpy;
    s.rpy_ref = rpy_ref;
    s.e_ori = quadctl::logSO3(R_ref.transpose() * R);
    s.v_fwd = std::cos(psi) * vw.x() + std::sin(psi) * vw.y();
    s.v_lat = -std::sin(psi) * vw.x() + std::cos(psi) * vw.y();
    s.yaw_rate = w_body.z();
    s.height_ref = out.has_reference ? out.com_ref.z() : ctrl.nominalHeight();
    s.height = out.has_reference ? com.z() : mm.q[2];
    for (int l = 0; l < L; ++l) s.fz_sum += mm.foot_force[l].z();
    for (int i = 0; i < nj; ++i) {
      const double r = std::abs(mm.tau_demanded[i]) / model.tau_max[i];
      s.torque_ratio = std::max(s.torque_ratio, r);
      s.saturated = s.saturated || r > 1.0;
    }
    s.foot_pos = mm.foot_pos;
    s.nominal_height = ctrl.nominalHeight();
    s.tau_abs_max = mm.tau_applied.cwiseAbs().maxCoeff();
    s.tau_step_max = (mm.tau_applied - tau_prev).cwiseAbs().maxCoeff();
    tau_prev = mm.tau_applied;
    s.cmd_tau_ff_max = out.cmd.tau_ff.cwiseAbs().maxCoeff();
    s.cmd_kp_max = out.cmd.kp.maxCoeff();
    s.modes = out.modes;
    s.command = vc;
    s.gait = out.gait;
    s.qp_failed = out.qp_failed;
    s.safe_mode = out.safe_mode;
    s.ctrl_time = tctrl;
    s.stage_time = out.stage_time;
    metrics.add(s);

    // ---- log row -------------------------------------------------------------
    if (log.isOpen() && k % std::max(1, opt.log_every) == 0) {
      const Vec3 pref = out.has_reference ? out.com_ref : Vec3(q0.x(), q0.y(), ctrl.nominalHeight());
      log.set("t", t);
      log.set("ts", ts);
      log.set("cmd_vx", vc.lin_vel.x());
      log.set("cmd_vy", vc.lin_vel.y());
      log.set("cmd_wx", vc.ang_vel.x());
      log.set("cmd_wy", vc.ang_vel.y());
      log.set("cmd_wz", vc.ang_vel.z());
      log.set("cmd_gait", vc.gait ? static_cast<int>(*vc.gait) : -1);
      log.set("has_ref", out.has_reference);
      log.set("ref_x", pref.x());
      log.set("ref_y", pref.y());
      log.set("ref_z", pref.z());
      log.set("ref_roll", rpy_ref.x());
      log.set("ref_pitch", rpy_ref.y());
      log.set("ref_yaw", rpy_ref.z());
      log.set("ref_vx", out.com_vel_ref.x());
      log.set("ref_vy", out.com_vel_ref.y());
      log.set("ref_vz", out.com_vel_ref.z());
      log.set("ref_wx", w_ref_body.x());
      log.set("ref_wy", w_ref_body.y());
      log.set("ref_wz", w_ref_body.z());
      log.set("x", mm.q[0]);
      log.set("y", mm.q[1]);
      log.set("z", mm.q[2]);
      log.set("roll", rpy.x());
      log.set("pitch", rpy.y());
      log.set("yaw", rpy.z());
      log.set("vx", vw.x());
      log.set("vy", vw.y());
      log.set("vz", vw.z());
      for (int a = 0; a < 3; ++a)  // the state estimate's base velocity (NaN on ground truth)
        log.set(a == 0 ? "est_vx" : a == 1 ? "est_vy" : "est_vz", s.has_est ? s.est_vel[a] : NAN);
      log.set("v_fwd", s.v_fwd);
      log.set("v_lat", s.v_lat);
      log.set("wx", w_body.x());
      log.set("wy", w_body.y());
      log.set("wz", w_body.z());
      log.set("com_x", com.x());
      log.set("com_y", com.y());
      log.set("com_z", com.z());
      log.set("com_vx", com_vel.x());
      log.set("com_vy", com_vel.y());
      log.set("com_vz", com_vel.z());
      log.set("ori_err", s.e_ori.norm());
      log.set("gait", out.gait);
      log.set("qp_failed", out.qp_failed);
      log.set("safe_mode", out.safe_mode);
      log.set("push_fx", mm.push_force.x());
      log.set("push_fy", mm.push_force.y());
      log.set("push_fz", mm.push_force.z());
      log.set("ctrl_time", tctrl);
      log.set("ctrl_total_time", out.total_time);
      log.set("fz_sum", s.fz_sum);
      log.set("integ_steps", sim.integrator().getNumStepsTaken());
      log.set("integ_realizations", sim.integrator().getNumRealizations());
      log.set("safety_reason", out.safety_reason);
      log.finishRow(mm, out);
    }
    sim.step();
  }
  log.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;

  // ---- metrics -------------------------------------------------------------
  res.sim_time = sim.time();
  res.wall_time = wall;
  res.rtf = wall > 0 ? res.sim_time / wall : 0;
  auto& M = res.m;
  M["sim_time_s"] = res.sim_time;
  M["scenario_time_s"] = std::max(0.0, res.sim_time - settle);
  M["wall_time_s"] = wall;
  M["real_time_factor"] = res.rtf;
  M["cpu_time_s"] = cpu;
  M["real_time_factor_cpu"] = cpu > 0 ? res.sim_time / cpu : 0;
  M["ticks"] = static_cast<double>(sim.ticks());
  metrics.finish(M, settle, duration);
  const std::vector<std::string> stages = ctrl.stageNames();
  const double nw = std::max<long>(1, metrics.samples());
  for (size_t i = 0; i < stages.size() && i < static_cast<size_t>(kMaxStages); ++i)
    M["stage_" + stages[i] + "_mean_ms"] = 1e3 * metrics.stageSum()[i] / nw;
  const std::vector<std::string> gn = ctrl.gaitNames();
  for (int g : metrics.gaitsSeen())
    res.gaits_seen.push_back(g >= 0 && g < static_cast<int>(gn.size()) ? gn[g] : std::to_string(g));

  // ---- pass / fail ---------------------------------------------------------
  GateInput gi;
  gi.fell = res.fell;
  gi.fall_reason = res.fall_reason;
  gi.full = opt.duration <= 0 || opt.duration >= sc.duration;
  gi.m = &M;
  gi.gaits_seen = &metrics.gaitsSeen();
  gi.strict_modes = opt.strict_modes;
  res.failures = evaluateGates(sc, gi);
  res.pass = res.failures.empty();
  if (metrics.lastModes().has_modes) {
    res.final_mode = metrics.lastModes().mode;
    res.latched_fault = metrics.lastModes().latched;
  }

  if (!opt.out_dir.empty()) detail::writeMetricsJson(opt.out_dir + "/metrics.json", sc, ctrl, res, opt, sim);
  return res;
}

}  // namespace quadctl_sim
