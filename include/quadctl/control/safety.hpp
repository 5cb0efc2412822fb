#pragma once
// Input validation and the safe-mode state machine of the Controller.
//
// Faults (the tick cannot produce a trustworthy WBC solution):
//   StateNotFinite, QuaternionNotUnit, BaseTiltExceeded, WbcFailed,
//   OutputNotFinite, ConfigInvalid (control/controller_config.hpp).
// On a fault tick the controller returns the last valid joint command for
// at most SafetyConfig::hold_ticks consecutive fault ticks, then the damping
// command (Kp = 0, Kd > 0, tau_ff = leg gravity compensation or zero). After
// damping it needs recovery_ticks consecutive good ticks to resume (and
// re-anchors the planner).
// Warnings (the tick runs normally, the diagnostics say so):
//   CommandNotFinite (replaced by zero), CommandClamped (out of range, clamped),
//   ConstraintsRelaxed (priority-0 rows infeasible: the slacks of eq. 48 were used).
#include "quadctl/control/divergence_monitor.hpp"
#include <algorithm>
#include <cmath>

#include "quadctl/spatial/so3.hpp"

namespace quadctl::control {

/// Why a tick is a fault or carries a warning (isFault() tells which).
enum class SafetyReason : int {
  None = 0,  ///< nothing to report
  StateNotFinite,      ///< NaN/Inf in q, v or time
  QuaternionNotUnit,   ///< | |quat| - 1 | > quaternion_tolerance
  BaseTiltExceeded,    ///< the base is tilted more than max_tilt (fallen)
  WbcFailed,           ///< a level's QP failed (status in the diagnostics)
  OutputNotFinite,     ///< the joint command came out non-finite
  CommandNotFinite,    ///< warning: the command was not finite, zero used
  CommandClamped,      ///< warning: the command was out of range, clamped
  ConstraintsRelaxed,  ///< warning: hard rows infeasible, least-violating solution (eq. 48)
  ConfigInvalid,       ///< a live config field is out of range, or a construction-time one changed
  DivergenceWarning,   ///< warning: tracking error or missing contact beyond DivergenceConfig's warning level
  DivergenceStand,     ///< warning: tracking error beyond the stand level, stand gait forced
  Diverged,            ///< orientation error beyond DivergenceConfig::damping_orientation
};

/// Description of a reason for logs.
inline const char* toString(SafetyReason r) {
  switch (r) {
    case SafetyReason::None: return "none";
    case SafetyReason::StateNotFinite: return "state not finite";
    case SafetyReason::QuaternionNotUnit: return "quaternion not unit";
    case SafetyReason::BaseTiltExceeded: return "base tilt exceeded";
    case SafetyReason::WbcFailed: return "whole-body QP failed";
    case SafetyReason::OutputNotFinite: return "joint command not finite";
    case SafetyReason::CommandNotFinite: return "command not finite (zero used)";
    case SafetyReason::CommandClamped: return "command out of range (clamped)";
    case SafetyReason::ConstraintsRelaxed: return "hard constraints relaxed (eq. 48 slacks)";
    case SafetyReason::ConfigInvalid: return "configuration invalid (Controller::configIssue())";
    case SafetyReason::DivergenceWarning: return "diverging: tracking error or missing contact (warning)";
    case SafetyReason::DivergenceStand: return "diverging: stand gait forced";
    case SafetyReason::Diverged: return "diverged: orientation error beyond the damping level";
  }
  return "unknown";
}

/// True for the reasons that put the Controller in safe mode (the rest are warnings).
inline bool isFault(SafetyReason r) {
  return r == SafetyReason::StateNotFinite || r == SafetyReason::QuaternionNotUnit ||
         r == SafetyReason::BaseTiltExceeded || r == SafetyReason::WbcFailed || r == SafetyReason::OutputNotFinite ||
         r == SafetyReason::ConfigInvalid || r == SafetyReason::Diverged;
}

/// What the Controller's output is this tick.
enum class SafetyMode : int {
  Normal = 0,  ///< the WBC's command
  HoldLast,    ///< fault: the last valid command, repeated
  Damping,     ///< fault for longer than hold_ticks (or no valid command yet)
};

/// Name of a mode for logs.
inline const char* toString(SafetyMode m) {
  switch (m) {
    case SafetyMode::Normal: return "normal";
    case SafetyMode::HoldLast: return "hold-last";
    case SafetyMode::Damping: return "damping";
  }
  return "unknown";
}

/// Feed-forward of the damping command: Zero, or LegGravity (each leg's gravity
/// torque at the measured state).
enum class DampingTorque : int { Zero = 0, LegGravity };

/// Safe-mode timing, fault thresholds and command limits (file comment).
struct SafetyConfig {
  int hold_ticks = 10;                ///< fault ticks served by the last valid command (20 ms at 500 Hz)
  int recovery_ticks = 5;             ///< good ticks needed to leave Damping
  double quaternion_tolerance = 1e-3; ///< larger deviations are a fault; smaller ones are renormalised
  double max_tilt = 1.3;              ///< rad, angle of the base z axis from vertical
  DampingTorque damping_torque = DampingTorque::LegGravity;  ///< with a valid state; else zero
  Vec3 max_lin_cmd = Vec3(1.5, 0.6, 0.0);  ///< m/s, limit of the linear command per axis (x forward, y left, heading frame; z ignored)
  Vec3 max_ang_cmd = Vec3(2.5, 2.5, 2.5);  ///< rad/s, limit of the angular command per body axis
  DivergenceConfig divergence;             ///< divergence_monitor.hpp
};

/// The state machine; one call per tick.
class SafetySupervisor {
 public:
  explicit SafetySupervisor(const SafetyConfig& c = SafetyConfig()) : cfg_(c) {}  ///< Normal, no fault counted.
  SafetyConfig& config() { return cfg_; }  ///< settings (hold_ticks, recovery_ticks apply at the next call)
  const SafetyConfig& config() const { return cfg_; }  ///< settings

  /// A fault tick: returns the mode to serve it with.
  SafetyMode onFault(bool have_last_valid) {
    good_ = 0;
    ++faults_;
    mode_ = (mode_ != SafetyMode::Damping && have_last_valid && faults_ <= cfg_.hold_ticks) ? SafetyMode::HoldLast
                                                                                            : SafetyMode::Damping;
    return mode_;
  }
  /// A good tick (valid inputs and WBC solution): Normal unless still recovering
  /// from Damping. `resumed` is set on the tick Normal operation resumes after Damping.
  SafetyMode onGood(bool& resumed) {
    resumed = false;
    faults_ = 0;
    if (mode_ == SafetyMode::Damping) {
      if (++good_ < cfg_.recovery_ticks) return mode_;
      resumed = true;
    }
    good_ = 0;
    mode_ = SafetyMode::Normal;
    return mode_;
  }
  SafetyMode mode() const { return mode_; }  ///< the mode of the last call
  int faultTicks() const { return faults_; }  ///< consecutive fault ticks so far
  void reset() {  ///< Back to Normal, counters cleared.
    mode_ = SafetyMode::Normal;
    faults_ = 0;
    good_ = 0;
  }

 private:
  SafetyConfig cfg_;
  SafetyMode mode_ = SafetyMode::Normal;
  int faults_ = 0;
  int good_ = 0;
};

}  // namespace quadctl::control
