#pragma once
// Guards on the low-level state before anything trusts it:
//   * StateWatchdog: a state is NEW when its (sequence, time) stamp differs
//     from the last one; otherwise the transport repeated it (or delivered
//     nothing). The age of the newest state grows by the control period per
//     tick without a new one; above GuardConfig::stale_timeout the state is
//     STALE (the Pipeline then damps). Counted in control ticks, not on the
//     robot's clock, which stops with the state.
//   * checkPlausibility: every value finite; joint positions within the
//     model's limits plus a margin (encoder offsets, compliance); joint
//     speeds within a factor of the model's velocity limits; gyro and
//     accelerometer within their sensor ranges; the quaternion (when given)
//     unit within a tolerance. The first failing check is reported with the
//     joint index when there is one.
#include <cmath>
#include <cstdint>

#include "quadctl/robot/low_state.hpp"

namespace quadctl::control {

/// Watchdog timeout and plausibility ranges of the low-level state (file comment).
struct GuardConfig {
  double stale_timeout = 0.02;   ///< s without a new state -> stale (10 ticks at 500 Hz)
  double q_margin = 0.1;         ///< rad beyond [q_min, q_max]
  double dq_factor = 1.5;        ///< |dq| <= dq_factor * v_max
  double max_gyro = 35.0;        ///< rad/s (2000 deg/s IMU range)
  double max_accel = 160.0;      ///< m/s^2 (16 g range)
  double quat_tolerance = 0.05;  ///< | |quat| - 1 |
  double max_foot_force = 2000.0;  ///< N
  int hold_ticks = 10;           ///< implausible ticks served by the last command before damping
};

/// The first check a LowState failed (file comment).
enum class GuardFault : int {
  None = 0,  ///< every check passed
  StateStale,                ///< no new state for longer than stale_timeout
  StateNotFinite,            ///< NaN / Inf anywhere in the LowState
  JointPositionImplausible,  ///< outside the model's limits + margin
  JointVelocityImplausible,  ///< above dq_factor * v_max
  ImuImplausible,            ///< gyro / accel out of range, quaternion not unit
  FootForceImplausible,      ///< negative beyond noise, or above max_foot_force
};

/// Description of a fault for logs.
inline const char* toString(GuardFault f) {
  switch (f) {
    case GuardFault::None: return "none";
    case GuardFault::StateStale: return "state stale (watchdog)";
    case GuardFault::StateNotFinite: return "low-level state not finite";
    case GuardFault::JointPositionImplausible: return "joint position outside limits";
    case GuardFault::JointVelocityImplausible: return "joint velocity implausible";
    case GuardFault::ImuImplausible: return "IMU implausible";
    case GuardFault::FootForceImplausible: return "foot force implausible";
  }
  return "unknown";
}

/// Tells a new LowState from a repeated one and measures the newest state's age
/// in control ticks (file comment).
class StateWatchdog {
 public:
  explicit StateWatchdog(double timeout = 0.02) : timeout_(timeout) {}  ///< timeout in s (GuardConfig::stale_timeout)
  void setTimeout(double t) { timeout_ = t; }  ///< s, age above which the state is stale
  /// Forget the last stamp: the next state is new.
  void reset() {
    have_ = false;
    age_ = 0.0;
  }
  /// One control tick of period dt with the state delivered now. Returns
  /// true when it is a new state.
  bool update(std::uint64_t sequence, double time, double dt) {
    const bool fresh = !have_ || sequence != seq_ || time != time_;
    if (fresh) {
      seq_ = sequence;
      time_ = time;
      have_ = true;
      age_ = 0.0;
    } else {
      age_ += dt;
    }
    repeated_ = !fresh;
    return fresh;
  }
  double age() const { return age_; }        ///< s since the newest state arrived
  bool repeated() const { return repeated_; }  ///< the last update() saw the previous stamp again
  bool stale() const { return age_ > timeout_ + 1e-12; }  ///< age() above the timeout

 private:
  double timeout_;
  bool have_ = false;
  bool repeated_ = false;
  std::uint64_t seq_ = 0;
  double time_ = 0.0;
  double age_ = 0.0;
};

/// First implausible value of s against the model's limits (see the header).
template <class ModelT, int Legs, int J>
GuardFault checkPlausibility(const ModelT& model, const robot::LowState<Legs, J>& s, const GuardConfig& c,
                             int* joint = nullptr) {
  static_assert(ModelT::kLegs == Legs && ModelT::kJointsPerLeg == J, "LowState shape differs from the model's");
  if (joint) *joint = -1;
  if (!s.q.allFinite() || !s.dq.allFinite() || !s.tau_est.allFinite() || !s.gyro.allFinite() ||
      !s.accel.allFinite() || !std::isfinite(s.time) || (s.has_quaternion && !s.quat.allFinite()))
    return GuardFault::StateNotFinite;
  for (int l = 0; l < Legs; ++l)
    if (s.has_foot_force && !std::isfinite(s.foot_force[l])) return GuardFault::StateNotFinite;
  for (int i = 0; i < ModelT::nj; ++i) {
    if (s.q[i] < model.q_min[i] - c.q_margin || s.q[i] > model.q_max[i] + c.q_margin) {
      if (joint) *joint = i;
      return GuardFault::JointPositionImplausible;
    }
  }
  for (int i = 0; i < ModelT::nj; ++i) {
    if (std::abs(s.dq[i]) > c.dq_factor * model.v_max[i]) {
      if (joint) *joint = i;
      return GuardFault::JointVelocityImplausible;
    }
  }
  if (s.gyro.cwiseAbs().maxCoeff() > c.max_gyro || s.accel.cwiseAbs().maxCoeff() > c.max_accel)
    return GuardFault::ImuImplausible;
  if (s.has_quaternion && std::abs(s.quat.norm() - 1.0) > c.quat_tolerance) return GuardFault::ImuImplausible;
  if (s.has_foot_force)
    for (int l = 0; l < Legs; ++l)
      if (s.foot_force[l] < -0.1 * c.max_foot_force || s.foot_force[l] > c.max_foot_force)
        return GuardFault::FootForceImplausible;
  return GuardFault::None;
}

}  // namespace quadctl::control
