#pragma once
// The validation scenarios: the paper's Sect. 4 experiments (issue 6:
// twist, turn, gaits, push), stand, and the robustness probes of issue 9
// (stiffness: constant trunk torques; kick: one 0.1 s push of a given
// impulse and direction while standing, trotting in place or walking).
// A Scenario is data: command profiles, disturbances and its targets. The
// runner (runner.hpp) executes it, metrics.hpp measures it, gates.hpp
// decides pass / fail.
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

#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/push.hpp"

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

/// A constant world-frame torque on the trunk over [start, start + duration)
/// (scenario time); the stiffness is torque / deflection, the deflection
/// being the mean rotation over the last `measure` seconds of the step
/// relative to the attitude just before it.
struct TorqueStep {
  quadctl::Vec3 torque = quadctl::Vec3::Zero();
  double start = 0.0;
  double duration = 2.0;
  double measure = 0.5;
  int axis = 0;  ///< 0 roll, 1 pitch, 2 yaw (for the report)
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
  // Stiffness probe: constant world-frame trunk torques (scenario time).
  std::vector<TorqueStep> torques;
  double min_stiffness_roll_pitch = 30.0;  ///< N m/rad
  // Start-up (issue 10): start on the folded legs (the controller's
  // lyingJoints) instead of standing; the controller stands up within the
  // settle time and must be following commands by ts = 0.
  bool start_lying = false;
  double max_standup_height_error = 0.03;  ///< m, true trunk height vs nominal at the hand-over
  double max_standup_torque_step = 3.0;    ///< N m, largest tick-to-tick step of an applied joint torque
  /// The Pipeline's estimate is held to the RMS limits of gates.hpp; a kick
  /// probe measures survival only (a 25 N s kick makes the feet slip, and
  /// what the estimate does then is not the question).
  bool gate_estimate = true;
  double max_yaw_drift = -1.0;             ///< rad, estimated-yaw drift over the run (< 0: not gated)
  // Stale state (issue 10): the robot's state stops reaching the controller
  // over [outage_start, outage_start + outage_duration) (scenario time).
  double outage_start = -1.0;              ///< s, < 0: no outage
  double outage_duration = 0.05;           ///< s

  MotionCommand command(double ts) const {
    MotionCommand c;
    if (ts < 0) return c;
    c.lin_vel = quadctl::Vec3(vx(ts), vy(ts), 0.0);
    c.ang_vel = quadctl::Vec3(wx(ts), wy(ts), wz(ts));
    if (gait >= 0) c.gait = static_cast<quadctl::planner::GaitType>(gait);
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

/// Standing stiffness: 3 N m about x, then y, then z, 2 s each.
inline Scenario stiffnessScenario(double torque = 3.0) {
  Scenario s;
  s.name = "stiffness";
  s.description = "standing, constant trunk torque about x, y, z (2 s each): stiffness = torque / deflection";
  s.gait = 0;
  for (int a = 0; a < 3; ++a) {
    TorqueStep t;
    t.torque = quadctl::Vec3::Zero();
    t.torque[a] = torque;
    t.start = 0.5 + 3.0 * a;
    t.axis = a;
    s.torques.push_back(t);
  }
  s.duration = 9.0;
  return s;
}

/// One 0.1 s push of `impulse` N s towards `direction` (world, +y = left of
/// the start heading), 1.5 s into the run: mode "stand", "trot" (in place)
/// or "walk" (trot at 0.5 m/s). Passes if the robot neither falls nor
/// leaves the normal mode.
inline bool kickScenario(const std::string& mode, const std::string& direction, double impulse, Scenario& s) {
  s = Scenario();
  s.name = "kick";
  Push p;
  if (direction == "left") p.direction = quadctl::Vec3(0, 1, 0);
  else if (direction == "right") p.direction = quadctl::Vec3(0, -1, 0);
  else if (direction == "front") p.direction = quadctl::Vec3(1, 0, 0);
  else if (direction == "back") p.direction = quadctl::Vec3(-1, 0, 0);
  else return false;
  p.duration = 0.1;
  p.magnitude = impulse / p.duration;
  p.start = 1.5;
  s.pushes.push_back(p);
  if (mode == "stand") s.gait = 0;
  else if (mode == "trot") s.gait = 3;
  else if (mode == "walk") {
    s.gait = 3;
    s.vx.then(0.0, 0.0).then(0.5, 0.5);  // 0.5 m/s from 0.5 s on
  } else return false;
  s.duration = 4.0;
  s.min_impulse = 0.0;
  s.gate_estimate = false;
  s.description = "kick of " + std::to_string(impulse) + " N s towards " + direction + " (0.1 s) while " +
                  (mode == "walk" ? std::string("trotting at 0.5 m/s") : mode == "trot" ? std::string("trotting in place") : std::string("standing"));
  return true;
}

/// Stand up from lying on the folded legs (the Pipeline's start-up: gain
/// ramp, posture interpolation, hold, hand-over to the Controller, all in
/// the settle time), then trot in place for 3 s on the estimated state.
inline Scenario standupScenario() {
  Scenario s;
  s.name = "standup";
  s.description = "stand up from lying on the folded legs, hand over to the Controller, trot in place 3 s";
  s.start_lying = true;
  s.gait = 3;  // trot
  s.vx.then(0.0, 0.0);
  s.duration = 3.0;
  s.max_yaw_drift = 0.05;
  return s;
}

/// Trot in place; at 1.5 s the robot's state stops arriving for 50 ms (a
/// dead transport). The watchdog must latch damping (stale state) and keep
/// it, with zero feed-forward torque and zero stiffness, for the 0.5 s after.
inline Scenario outageScenario() {
  Scenario s;
  s.name = "outage";
  s.description = "trot in place; the state stops arriving for 50 ms at 1.5 s: latched damping, 0.5 s after";
  s.gait = 3;  // trot
  s.vx.then(0.0, 0.0);
  s.outage_start = 1.5;
  s.outage_duration = 0.05;
  s.duration = s.outage_start + s.outage_duration + 0.5;
  return s;
}

inline bool scenarioByName(const std::string& n, Scenario& s) {
  if (n == "twist") s = twistScenario();
  else if (n == "turn") s = turnScenario();
  else if (n == "gaits") s = gaitsScenario();
  else if (n == "push") s = pushScenario();
  else if (n == "stand") s = standScenario();
  else if (n == "stiffness") s = stiffnessScenario();
  else if (n == "standup") s = standupScenario();
  else if (n == "outage") s = outageScenario();
  else return false;
  return true;
}

}  // namespace quadctl_sim
