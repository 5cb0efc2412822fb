#pragma once
// The validation scenarios of issue 6 (the paper's Sect. 4 experiments) and
// the runner that executes one: settle, command profile, pushes, control
// loop, fall detection, log.csv, metrics.json, pass/fail.
//
// Time: the robot starts standing at t = 0 and settles for `settle` s with
// a zero command; the scenario clock ts = t - settle starts after that and
// every metric is taken over ts >= 0.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/model/data.hpp"
#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/logger.hpp"
#include "quadctl_sim/push.hpp"
#include "quadctl_sim/sensor.hpp"
#include "quadctl_sim/simulation.hpp"

namespace quadctl_sim {

/// Piecewise-linear profile through (t, value) knots, constant outside.
struct Profile {
  std::vector<std::pair<double, double>> k;
  double operator()(double t) const {
    if (k.empty()) return 0.0;
    if (t <= k.front().first) return k.front().second;
    for (size_t i = 1; i < k.size(); ++i)
      if (t <= k[i].first) {
        const double a = (t - k[i - 1].first) / std::max(1e-12, k[i].first - k[i - 1].first);
        return k[i - 1].second + a * (k[i].second - k[i - 1].second);
      }
    return k.back().second;
  }
  double maxAbs() const {
    double m = 0;
    for (const auto& p : k) m = std::max(m, std::abs(p.second));
    return m;
  }
  /// Append a knot `dt` after the last one.
  Profile& then(double dt, double v) {
    k.emplace_back((k.empty() ? 0.0 : k.back().first) + dt, v);
    return *this;
  }
};

struct Scenario {
  std::string name;
  std::string description;
  double duration = 5.0;  ///< s of scenario time (after the settle)
  Profile vx, vy, wx, wy, wz;
  int gait = -1;                ///< forced gait (GaitType value), -1 = the scheduler's speed rule
  std::vector<Push> pushes;     ///< start times in scenario time
  double return_window = 3.0;   ///< s after a push to be back near the start
  // Targets (issue 6).
  double max_orientation_error = 0.06;
  std::array<double, 3> min_amplitude{0.3, 0.3, 0.4};  ///< twist: roll, pitch, yaw reference amplitude
  double max_rms_yaw_rate_error = 0.15;
  double max_rms_forward_error = 0.1;
  double max_height_error = 0.04;
  double max_return_distance = 0.15;
  double min_impulse = 8.0;
  double max_force_sum_error = 0.02;  ///< stand: |sum Fz - m g| / m g

  VelocityCommand command(double ts) const {
    VelocityCommand c;
    if (ts < 0) return c;
    c.lin = quadctl::Vec3(vx(ts), vy(ts), 0.0);
    c.ang = quadctl::Vec3(wx(ts), wy(ts), wz(ts));
    c.gait = gait;
    return c;
  }
};

/// Triangle-wave angular velocity about one axis: peak W, reversal -W -> +W
/// in T/2, reference angle swinging between +-A = +-W T / 8; a half-height
/// lead-in lobe takes the angle from 0 to +A and a lead-out lobe back to 0,
/// so the motion is centred on the start attitude.  Peak acceleration 4 W / T.
inline void appendTwist(Profile& p, double W, double A, int cycles) {
  const double T = 8.0 * A / W;
  const double a = 4.0 * W / T;          // rad/s^2
  const double Wl = W / std::sqrt(2.0);  // lead-in: area Wl^2 / a = A
  const double Tl = 2.0 * Wl / a;
  p.then(Tl / 2, Wl).then(Tl / 2, 0.0);
  for (int c = 0; c < cycles; ++c) p.then(T / 4, -W).then(T / 4, 0.0).then(T / 4, W).then(T / 4, 0.0);
  p.then(Tl / 2, -Wl).then(Tl / 2, 0.0);
}

inline Scenario twistScenario() {
  Scenario s;
  s.name = "twist";
  s.description = "standing body twist about x, y, z: triangle angular-velocity commands, peak 2 rad/s";
  const double W = 2.0, A_rp = 0.33, A_y = 0.45, pause = 0.5;
  s.wx.then(0.0, 0.0).then(pause, 0.0);
  appendTwist(s.wx, W, A_rp, 2);
  const double t1 = s.wx.k.back().first;
  s.wy.then(t1, 0.0).then(pause, 0.0);
  appendTwist(s.wy, W, A_rp, 2);
  const double t2 = s.wy.k.back().first;
  s.wz.then(t2, 0.0).then(pause, 0.0);
  appendTwist(s.wz, W, A_y, 2);
  s.duration = s.wz.k.back().first + pause;
  s.gait = 0;  // stand
  return s;
}

inline Scenario turnScenario() {
  Scenario s;
  s.name = "turn";
  s.description = "trot-run at 0.8 m/s, S-turn with yaw rate +-1.8 rad/s, straight again";
  s.vx.then(0.0, 0.0).then(0.8, 0.8).then(7.2, 0.8);
  s.wz.then(0.0, 0.0).then(2.5, 0.0).then(0.5, 1.8).then(0.6, 1.8).then(1.0, -1.8).then(0.6, -1.8).then(0.5, 0.0).then(2.3, 0.0);
  s.duration = 8.0;
  s.gait = 4;  // trot-run
  return s;
}

inline Scenario gaitsScenario() {
  Scenario s;
  s.name = "gaits";
  s.description = "speed 0 -> 1.3 m/s -> 0 with plateaus; gait chosen by the scheduler's speed rule";
  // Plateaus inside each gait's band (static-walk < 0.15 < trot-walk < 0.45 < trot < 0.9 < trot-run).
  s.vx.then(0.0, 0.0).then(1.0, 0.1).then(2.5, 0.1).then(1.0, 0.3).then(2.0, 0.3).then(1.0, 0.7).then(2.0, 0.7)
      .then(1.0, 1.3).then(2.0, 1.3).then(1.0, 0.7).then(2.0, 0.7).then(1.0, 0.3).then(2.0, 0.3).then(1.0, 0.1)
      .then(2.5, 0.1).then(1.0, 0.0).then(1.5, 0.0);
  s.duration = s.vx.k.back().first;
  s.gait = -1;
  return s;
}

inline Scenario pushScenario() {
  Scenario s;
  s.name = "push";
  s.description = "trotting in place, two lateral kicks from the left, 160 N for 50 ms (8 N s) each";
  s.gait = 3;  // trot
  s.vx.then(0.0, 0.0);
  Push p;
  p.direction = quadctl::Vec3(0.0, -1.0, 0.0);  // from the left: pushes towards -y
  p.magnitude = 160.0;
  p.duration = 0.05;
  p.start = 1.5;
  s.pushes.push_back(p);
  p.start = 5.0;
  s.pushes.push_back(p);
  s.duration = 8.5;
  return s;
}

inline Scenario standScenario() {
  Scenario s;
  s.name = "stand";
  s.description = "stand still (zero command)";
  s.duration = 5.0;
  s.gait = 0;
  return s;
}

inline bool scenarioByName(const std::string& n, Scenario& s) {
  if (n == "twist") s = twistScenario();
  else if (n == "turn") s = turnScenario();
  else if (n == "gaits") s = gaitsScenario();
  else if (n == "push") s = pushScenario();
  else if (n == "stand") s = standScenario();
  else return false;
  return true;
}

struct RunOptions {
  SimConfig sim;
  double settle = 0.5;        ///< s standing before the scenario clock starts
  double duration = -1.0;     ///< s, < 0: the scenario's own
  bool noise = false;         ///< IMU-like noise and one tick of latency
  unsigned seed = 1;
  std::string out_dir;        ///< empty: no files
  int log_every = 1;          ///< log one row every N ticks
  bool verbose = true;
};

struct RunResult {
  std::string scenario;
  bool pass = false;
  bool fell = false;
  std::string fall_reason;
  std::vector<std::string> failures;  ///< which targets were missed
  std::map<std::string, double> m;    ///< numeric metrics (also in metrics.json)
  std::vector<std::string> gaits_seen;
  double sim_time = 0, wall_time = 0, rtf = 0;
};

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

  Simulation<ModelT> sim(model, opt.sim);
  Sensor<ModelT> sensor(opt.noise, SensorNoise(), opt.seed);
  quadctl::Data<ModelT> data(model);

  // Initial state: nominal standing posture, feet just touching.
  Cfg q0 = quadctl::neutralConfiguration(model);
  q0.template tail<nj>() = ctrl.nominalJoints();
  q0[2] = sim.standingBaseHeight(q0);
  sim.initialize(q0, Tan::Zero(), MotorCommand<nj>());
  {
    const auto& m0 = sim.measure();
    ControllerInput<ModelT> in0 = sensor.read(m0);
    in0.contact.fill(true);
    ctrl.reset(in0);
  }

  // Pushes in simulation time.
  std::vector<Push> pushes = sc.pushes;
  double impulse_min = 1e10;
  for (auto& p : pushes) {
    // Snap to the tick grid so the held force delivers exactly magnitude * duration.
    p.start = std::round((p.start + opt.settle) / dt) * dt;
    p.duration = std::round(p.duration / dt) * dt;
    impulse_min = std::min(impulse_min, p.impulse());
  }

  // ---- log columns ---------------------------------------------------------
  CsvLogger log;
  std::map<std::string, int> c;
  auto col = [&](const std::string& n) { c[n] = log.addColumn(n); };
  for (const char* n : {"t", "ts", "cmd_vx", "cmd_vy", "cmd_wx", "cmd_wy", "cmd_wz", "cmd_gait", "has_ref",
                        "ref_x", "ref_y", "ref_z", "ref_roll", "ref_pitch", "ref_yaw", "ref_vx", "ref_vy", "ref_vz",
                        "ref_wx", "ref_wy", "ref_wz", "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz",
                        "v_fwd", "v_lat", "wx", "wy", "wz", "com_x", "com_y", "com_z", "com_vx", "com_vy", "com_vz",
                        "ori_err", "gait", "qp_failed", "safe_mode", "push_fx", "push_fy", "push_fz", "ctrl_time",
                        "ctrl_total_time", "fz_sum", "integ_steps", "integ_realizations", "safety_reason"})
    col(n);
  static const char* legn[4] = {"FL", "FR", "RL", "RR"};
  for (int l = 0; l < L; ++l) {
    const std::string p = L == 4 ? legn[l] : ("L" + std::to_string(l));
    for (const char* f : {"_ref_x", "_ref_y", "_ref_z", "_x", "_y", "_z", "_fref_x", "_fref_y", "_fref_z", "_f_x",
                          "_f_y", "_f_z", "_stance_ref", "_contact", "_phase", "_fwbc_x", "_fwbc_y", "_fwbc_z"})
      col(p + f);
  }
  for (int i = 0; i < nj; ++i) col("tau_" + std::to_string(i));
  for (int i = 0; i < nj; ++i) col("taudem_" + std::to_string(i));
  for (int i = 0; i < nj; ++i) col("q_" + std::to_string(i));
  const std::vector<std::string> stages = ctrl.stageNames();
  for (size_t i = 0; i < stages.size() && i < static_cast<size_t>(kMaxStages); ++i) col("stage_" + stages[i]);
  if (!opt.out_dir.empty()) log.open(opt.out_dir + "/log.csv");

  // ---- accumulators ----------------------------------------------------------
  double ori_err_max = 0, ori_err_sq = 0;
  std::array<double, 3> ori_err_axis_max{0, 0, 0};
  std::array<double, 3> amp_ref{0, 0, 0}, amp_meas{0, 0, 0};
  double fwd_sq = 0, lat_sq = 0, vel_sq = 0, yaw_sq = 0;
  long n_win = 0;
  double height_err_max = 0, height_err_max_all = 0;
  double torque_ratio_max = 0;
  long sat_ticks = 0;
  std::set<int> gaits_seen;
  long qp_fail = 0, safe_ticks = 0, bad_cmd = 0;
  double fz_err_max = 0, fz_err_sum = 0;
  long fz_n = 0;
  double ctrl_time_sum = 0, ctrl_time_max = 0;
  std::array<double, kMaxStages> stage_sum{};
  Vec3 p_start = Vec3::Zero();
  bool have_start = false;
  std::vector<double> dist_at_return(pushes.size(), NAN), last_far(pushes.size(), NAN);
  double max_dev = 0;
  Mat3 R_own = Mat3::Identity();
  bool own_init = false;
  double yaw_prev = 0, yaw_unwrap = 0, yaw_ref_prev = 0, yaw_ref_unwrap = 0;
  bool yaw_init = false;
  std::array<Vec3, L> foot_start;
  for (auto& f : foot_start) f.setZero();
  double foot_slip_max = 0;

  const double mg = model.totalMass() * std::abs(model.gravity.z());
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  const long n_ticks = static_cast<long>(std::llround((opt.settle + duration) / dt));
  MotorCommand<nj> last_cmd;
  bool have_cmd = false;

  for (long k = 0; k <= n_ticks; ++k) {
    const auto& m = sim.measure();
    const double t = m.t;
    const double ts = t - opt.settle;
    const FallStatus fs = sim.checkFall();
    if (fs.fell) {
      res.fell = true;
      res.fall_reason = fs.reason + " at t = " + std::to_string(ts) + " s (scenario time)";
      break;
    }
    if (k == n_ticks) break;
    const ControllerInput<ModelT>& in = sensor.read(m);
    const VelocityCommand vc = sc.command(ts);

    const auto tc0 = std::chrono::steady_clock::now();
    const ControllerOutput<ModelT>& out = ctrl.tick(in, vc);
    const double tctrl = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc0).count();
    if (out.cmd.allFinite()) {
      last_cmd = out.cmd;
      have_cmd = true;
    } else {
      ++bad_cmd;  // hold the previous command (a driver ignores a corrupt packet)
    }
    if (have_cmd) sim.setCommand(last_cmd);
    sim.setPushForce(pushForceAt(pushes, t));

    // ---- measurement-derived quantities --------------------------------------
    const auto& mm = sim.measure();  // same state, torques of the new command
    const Mat3 R = quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(mm.q));
    const Vec3 rpy = quadctl::rpyFromRotation(R);
    const Vec3 w_body = R.transpose() * mm.v.template segment<3>(3);
    const double yaw = rpy.z();
    if (!yaw_init) {
      yaw_prev = yaw_unwrap = yaw;
    }
    yaw_unwrap += std::remainder(yaw - yaw_prev, 2 * M_PI);
    yaw_prev = yaw;
    const double psi = yaw_unwrap;
    const Vec3 vw = mm.v.template head<3>();
    const double v_fwd = std::cos(psi) * vw.x() + std::sin(psi) * vw.y();
    const double v_lat = -std::sin(psi) * vw.x() + std::cos(psi) * vw.y();
    quadctl::forwardKinematics(model, data, mm.q, mm.v);
    const Vec3 com = quadctl::centerOfMass(model, data);
    const Vec3 com_vel = quadctl::centerOfMassVelocity(model, data);

    // Reference: the controller's, or the command integrated here.
    if (!own_init || ts < 0) {
      R_own = R;
      own_init = true;
    } else {
      R_own = R_own * quadctl::expSO3(vc.ang * dt);
    }
    const Mat3 R_ref = out.has_reference ? out.R_ref : R_own;
    const Vec3 rpy_ref = quadctl::rpyFromRotation(R_ref);
    const Vec3 w_ref_body = out.has_reference ? Vec3(R_ref.transpose() * out.omega_ref) : vc.ang;
    if (!yaw_init) {
      yaw_ref_prev = yaw_ref_unwrap = rpy_ref.z();
      yaw_init = true;
    }
    yaw_ref_unwrap += std::remainder(rpy_ref.z() - yaw_ref_prev, 2 * M_PI);
    yaw_ref_prev = rpy_ref.z();
    const Vec3 e_ori = quadctl::logSO3(R_ref.transpose() * R);
    const double ori_err = e_ori.norm();

    double fz = 0;
    for (int l = 0; l < L; ++l) fz += mm.foot_force[l].z();

    double tr = 0;
    bool sat = false;
    for (int i = 0; i < nj; ++i) {
      const double r = std::abs(mm.tau_demanded[i]) / model.tau_max[i];
      tr = std::max(tr, r);
      sat = sat || r > 1.0;
    }

    if (ts >= -1e-9) {
      if (!have_start) {
        p_start = mm.q.template head<3>();
        for (int l = 0; l < L; ++l) foot_start[l] = mm.foot_pos[l];
        have_start = true;
      }
      ++n_win;
      ori_err_max = std::max(ori_err_max, ori_err);
      ori_err_sq += ori_err * ori_err;
      for (int a = 0; a < 3; ++a) {
        ori_err_axis_max[a] = std::max(ori_err_axis_max[a], std::abs(e_ori[a]));
        const double ref_a = a < 2 ? rpy_ref[a] : yaw_ref_unwrap;
        const double meas_a = a < 2 ? rpy[a] : yaw_unwrap;
        amp_ref[a] = std::max(amp_ref[a], std::abs(ref_a));
        amp_meas[a] = std::max(amp_meas[a], std::abs(meas_a));
      }
      const double ef = vc.lin.x() - v_fwd, el = vc.lin.y() - v_lat, ey = vc.ang.z() - w_body.z();
      fwd_sq += ef * ef;
      lat_sq += el * el;
      vel_sq += ef * ef + el * el;
      yaw_sq += ey * ey;
      const double z_ref = out.has_reference ? out.com_ref.z() : ctrl.nominalHeight();
      const double z_meas = out.has_reference ? com.z() : mm.q[2];
      const double he = std::abs(z_meas - z_ref);
      height_err_max_all = std::max(height_err_max_all, he);
      if (out.gait != 4) height_err_max = std::max(height_err_max, he);
      torque_ratio_max = std::max(torque_ratio_max, tr);
      sat_ticks += sat ? 1 : 0;
      gaits_seen.insert(out.gait);
      qp_fail += out.qp_failed ? 1 : 0;
      safe_ticks += out.safe_mode ? 1 : 0;
      if (ts >= 0.5) {
        const double e = std::abs(fz - mg) / mg;
        fz_err_max = std::max(fz_err_max, e);
        fz_err_sum += e;
        ++fz_n;
      }
      ctrl_time_sum += tctrl;
      ctrl_time_max = std::max(ctrl_time_max, tctrl);
      for (int i = 0; i < kMaxStages; ++i) stage_sum[i] += out.stage_time[i];
      const double dist = (mm.q.template head<2>() - p_start.template head<2>()).norm();
      max_dev = std::max(max_dev, dist);
      for (size_t i = 0; i < pushes.size(); ++i) {
        const double tk = pushes[i].start;
        const double tend = i + 1 < pushes.size() ? pushes[i + 1].start : 1e10;
        if (t >= tk && t < tend && dist > sc.max_return_distance) last_far[i] = t - tk;
        if (std::isnan(dist_at_return[i]) && t >= tk + sc.return_window - 1e-9) dist_at_return[i] = dist;
      }
      for (int l = 0; l < L; ++l)
        if (sc.gait == 0) foot_slip_max = std::max(foot_slip_max, (mm.foot_pos[l] - foot_start[l]).template head<2>().norm());
    }

    // ---- log row -------------------------------------------------------------
    if (log.isOpen() && k % std::max(1, opt.log_every) == 0) {
      auto S = [&](const char* n, double v) { log.set(c[n], v); };
      S("t", t);
      S("ts", ts);
      S("cmd_vx", vc.lin.x());
      S("cmd_vy", vc.lin.y());
      S("cmd_wx", vc.ang.x());
      S("cmd_wy", vc.ang.y());
      S("cmd_wz", vc.ang.z());
      S("cmd_gait", vc.gait);
      S("has_ref", out.has_reference);
      const Vec3 pref = out.has_reference ? out.com_ref : Vec3(p_start.x(), p_start.y(), ctrl.nominalHeight());
      S("ref_x", pref.x());
      S("ref_y", pref.y());
      S("ref_z", pref.z());
      S("ref_roll", rpy_ref.x());
      S("ref_pitch", rpy_ref.y());
      S("ref_yaw", yaw_ref_unwrap);
      S("ref_vx", out.com_vel_ref.x());
      S("ref_vy", out.com_vel_ref.y());
      S("ref_vz", out.com_vel_ref.z());
      S("ref_wx", w_ref_body.x());
      S("ref_wy", w_ref_body.y());
      S("ref_wz", w_ref_body.z());
      S("x", mm.q[0]);
      S("y", mm.q[1]);
      S("z", mm.q[2]);
      S("roll", rpy.x());
      S("pitch", rpy.y());
      S("yaw", yaw_unwrap);
      S("vx", vw.x());
      S("vy", vw.y());
      S("vz", vw.z());
      S("v_fwd", v_fwd);
      S("v_lat", v_lat);
      S("wx", w_body.x());
      S("wy", w_body.y());
      S("wz", w_body.z());
      S("com_x", com.x());
      S("com_y", com.y());
      S("com_z", com.z());
      S("com_vx", com_vel.x());
      S("com_vy", com_vel.y());
      S("com_vz", com_vel.z());
      S("ori_err", ori_err);
      S("gait", out.gait);
      S("qp_failed", out.qp_failed);
      S("safe_mode", out.safe_mode);
      S("push_fx", mm.push_force.x());
      S("push_fy", mm.push_force.y());
      S("push_fz", mm.push_force.z());
      S("ctrl_time", tctrl);
      S("ctrl_total_time", out.total_time);
      S("fz_sum", fz);
      S("integ_steps", sim.integrator().getNumStepsTaken());
      S("integ_realizations", sim.integrator().getNumRealizations());
      S("safety_reason", out.safety_reason);
      for (int l = 0; l < L; ++l) {
        const std::string p = L == 4 ? legn[l] : ("L" + std::to_string(l));
        int base = c[p + "_ref_x"];
        for (int a = 0; a < 3; ++a) {
          log.set(base + a, out.foot_ref[l][a]);
          log.set(base + 3 + a, mm.foot_pos[l][a]);
          log.set(base + 6 + a, out.force_ref[l][a]);
          log.set(base + 9 + a, mm.foot_force[l][a]);
        }
        log.set(base + 12, out.stance_ref[l]);
        log.set(base + 13, mm.contact[l]);
        log.set(base + 14, out.phase[l]);
        for (int a = 0; a < 3; ++a) log.set(base + 15 + a, out.force_wbc[l][a]);
      }
      for (int i = 0; i < nj; ++i) {
        log.set(c["tau_" + std::to_string(i)], mm.tau_applied[i]);
        log.set(c["taudem_" + std::to_string(i)], mm.tau_demanded[i]);
        log.set(c["q_" + std::to_string(i)], mm.q[7 + i]);
      }
      for (size_t i = 0; i < stages.size() && i < static_cast<size_t>(kMaxStages); ++i)
        log.set(c["stage_" + stages[i]], out.stage_time[i]);
      log.writeRow();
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
  const double nw = std::max<long>(1, n_win);
  auto& M = res.m;
  M["sim_time_s"] = res.sim_time;
  M["scenario_time_s"] = std::max(0.0, res.sim_time - opt.settle);
  M["wall_time_s"] = wall;
  M["real_time_factor"] = res.rtf;
  M["cpu_time_s"] = cpu;
  M["real_time_factor_cpu"] = cpu > 0 ? res.sim_time / cpu : 0;
  M["ticks"] = static_cast<double>(sim.ticks());
  M["max_orientation_error_rad"] = ori_err_max;
  M["rms_orientation_error_rad"] = std::sqrt(ori_err_sq / nw);
  M["max_orientation_error_x_rad"] = ori_err_axis_max[0];
  M["max_orientation_error_y_rad"] = ori_err_axis_max[1];
  M["max_orientation_error_z_rad"] = ori_err_axis_max[2];
  M["ref_amplitude_roll_rad"] = amp_ref[0];
  M["ref_amplitude_pitch_rad"] = amp_ref[1];
  M["ref_amplitude_yaw_rad"] = amp_ref[2];
  M["amplitude_roll_rad"] = amp_meas[0];
  M["amplitude_pitch_rad"] = amp_meas[1];
  M["amplitude_yaw_rad"] = amp_meas[2];
  M["rms_velocity_error_mps"] = std::sqrt(vel_sq / nw);
  M["rms_forward_speed_error_mps"] = std::sqrt(fwd_sq / nw);
  M["rms_lateral_speed_error_mps"] = std::sqrt(lat_sq / nw);
  M["rms_yaw_rate_error_radps"] = std::sqrt(yaw_sq / nw);
  M["max_height_error_m"] = height_err_max;
  M["max_height_error_all_gaits_m"] = height_err_max_all;
  M["max_torque_ratio"] = torque_ratio_max;
  M["saturated_tick_fraction"] = sat_ticks / nw;
  M["qp_failures"] = static_cast<double>(qp_fail);
  M["safe_mode_ticks"] = static_cast<double>(safe_ticks);
  M["non_finite_commands"] = static_cast<double>(bad_cmd);
  M["max_force_sum_error"] = fz_n ? fz_err_max : NAN;
  M["mean_force_sum_error"] = fz_n ? fz_err_sum / fz_n : NAN;
  M["ctrl_time_mean_ms"] = 1e3 * ctrl_time_sum / nw;
  M["ctrl_time_max_ms"] = 1e3 * ctrl_time_max;
  M["max_deviation_m"] = max_dev;
  M["base_drift_m"] = have_start ? (sim.measure().q.template head<2>() - p_start.template head<2>()).norm() : NAN;
  if (sc.gait == 0) M["max_foot_slip_m"] = foot_slip_max;
  for (size_t i = 0; i < stages.size() && i < static_cast<size_t>(kMaxStages); ++i)
    M["stage_" + stages[i] + "_mean_ms"] = 1e3 * stage_sum[i] / nw;
  if (!pushes.empty()) {
    // A kick whose return window ends after a run shortened by --duration is
    // not evaluated; in a full run every kick is (NaN, e.g. after a fall, fails).
    double rd = 0, rt = 0;
    int evaluated = 0;
    for (size_t i = 0; i < pushes.size(); ++i) {
      if (pushes[i].start + sc.return_window > opt.settle + duration + 1e-9) continue;
      ++evaluated;
      rd = std::max(rd, std::isnan(dist_at_return[i]) ? INFINITY : dist_at_return[i]);
      rt = std::max(rt, std::isnan(last_far[i]) ? 0.0 : last_far[i]);
    }
    M["return_distance_m"] = evaluated ? rd : NAN;
    M["pushes_evaluated"] = evaluated;
    M["return_time_s"] = rt;
    M["push_impulse_Ns"] = impulse_min;
    M["pushes"] = static_cast<double>(pushes.size());
  }
  const std::vector<std::string> gn = ctrl.gaitNames();
  for (int g : gaits_seen) res.gaits_seen.push_back(g >= 0 && g < static_cast<int>(gn.size()) ? gn[g] : std::to_string(g));

  // ---- pass / fail ---------------------------------------------------------
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) res.failures.push_back(what);
  };
  need(!res.fell, "no fall (" + res.fall_reason + ")");
  const bool full = opt.duration <= 0 || opt.duration >= sc.duration;
  need(bad_cmd == 0, "finite controller output");
  char buf[200];
  if (sc.name == "twist") {
    std::snprintf(buf, sizeof buf, "max orientation error %.4f <= %.2f rad", ori_err_max, sc.max_orientation_error);
    need(ori_err_max <= sc.max_orientation_error, buf);
    if (full) {
      std::snprintf(buf, sizeof buf, "reference amplitude %.2f/%.2f/%.2f >= %.2f/%.2f/%.2f rad", amp_ref[0], amp_ref[1],
                    amp_ref[2], sc.min_amplitude[0], sc.min_amplitude[1], sc.min_amplitude[2]);
      need(amp_ref[0] >= sc.min_amplitude[0] && amp_ref[1] >= sc.min_amplitude[1] && amp_ref[2] >= sc.min_amplitude[2],
           buf);
    }
  } else if (sc.name == "turn") {
    std::snprintf(buf, sizeof buf, "yaw-rate RMS error %.3f <= %.2f rad/s", M["rms_yaw_rate_error_radps"],
                  sc.max_rms_yaw_rate_error);
    need(M["rms_yaw_rate_error_radps"] <= sc.max_rms_yaw_rate_error, buf);
    std::snprintf(buf, sizeof buf, "forward-speed RMS error %.3f <= %.2f m/s", M["rms_forward_speed_error_mps"],
                  sc.max_rms_forward_error);
    need(M["rms_forward_speed_error_mps"] <= sc.max_rms_forward_error, buf);
  } else if (sc.name == "gaits") {
    std::snprintf(buf, sizeof buf, "height error outside trot-run %.3f <= %.2f m", height_err_max, sc.max_height_error);
    need(height_err_max <= sc.max_height_error, buf);
    if (full) need(gaits_seen.count(1) && gaits_seen.count(2) && gaits_seen.count(3) && gaits_seen.count(4),
                   "every moving gait appears");
  } else if (sc.name == "push") {
    std::snprintf(buf, sizeof buf, "return distance %.3f <= %.2f m within %.0f s", M["return_distance_m"],
                  sc.max_return_distance, sc.return_window);
    if (full || M["pushes_evaluated"] > 0) need(M["return_distance_m"] <= sc.max_return_distance, buf);
    std::snprintf(buf, sizeof buf, "impulse %.2f >= %.1f N s", impulse_min, sc.min_impulse);
    need(impulse_min >= sc.min_impulse - 1e-9, buf);
  } else if (sc.name == "stand") {
    std::snprintf(buf, sizeof buf, "contact force sum error %.4f <= %.2f", M["max_force_sum_error"], sc.max_force_sum_error);
    need(M["max_force_sum_error"] <= sc.max_force_sum_error, buf);
  }
  res.failures.erase(std::remove(res.failures.begin(), res.failures.end(), std::string()), res.failures.end());
  res.pass = res.failures.empty();

  if (!opt.out_dir.empty()) {
    JsonWriter j;
    j.str("scenario", sc.name);
    j.str("description", sc.description);
    j.str("controller", ctrl.name());
    j.boolean("pass", res.pass);
    j.boolean("fell", res.fell);
    j.str("fall_reason", res.fall_reason);
    j.strList("failures", res.failures);
    j.strList("gaits_seen", res.gaits_seen);
    for (const auto& kv : M) {
      if (kv.first == "ticks" || kv.first == "qp_failures" || kv.first == "pushes" || kv.first == "pushes_evaluated" || kv.first == "safe_mode_ticks" ||
          kv.first == "non_finite_commands")
        j.integer(kv.first, static_cast<long>(kv.second));
      else
        j.num(kv.first, kv.second);
    }
    j.num("settle_s", opt.settle);
    j.num("control_dt_s", dt);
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
    j.numList("push_times_s", [&] {
      std::vector<double> v;
      for (const auto& p : sc.pushes) v.push_back(p.start);
      return v;
    }());
    j.save(opt.out_dir + "/metrics.json");
  }
  return res;
}

}  // namespace quadctl_sim
