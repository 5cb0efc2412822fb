#pragma once
// DivergenceMonitor: warns before a fall and escalates (issue 9).
//
// Every tick the Controller feeds it the tracking errors between the
// planner's reference and the measured state, e_R = |Log(R_ref^T R)| and
// e_c = |c_ref - c|, and, per foot, whether a planned stance foot is
// without measured contact. The level is the most severe of:
//   Warning  e_R > warn_orientation or e_c > warn_com, or a planned stance
//            foot without measured contact for longer than
//            missing_contact_time (only once any contact was ever measured:
//            a robot without contact sensing is not flagged);
//   Stand    e_R > stand_orientation or e_c > stand_com for escalate_time:
//            the Controller forces the stand gait (four feet down, the
//            widest support it has) until every error has stayed below the
//            warning thresholds for recover_time;
//   Damping  e_R > damping_orientation for escalate_time: a fault
//            (SafetyReason::Diverged), the safety supervisor's damping.
// Thresholds in DivergenceConfig (part of SafetyConfig, changeable between
// ticks). The body reference is dragged along to stay within
// planner.body.reanchor_position (0.10 m) of the measured CoM horizontally,
// so a push alone does not reach stand_com: e_c then mostly measures the
// height. A pushed robot steps: the planner's StepRecoveryParams override
// the stand gait, a forced one too, while the CoM velocity error is large.
// Heap-free, no exceptions.
#include <array>
#include <cmath>

namespace quadctl::control {

/// How far the robot has drifted from its reference: None, Warning, Stand
/// (stand gait forced), Damping (a fault) -- the rules in the file comment.
enum class DivergenceLevel : int { None = 0, Warning, Stand, Damping };

/// Name of a level for logs.
inline const char* toString(DivergenceLevel l) {
  switch (l) {
    case DivergenceLevel::None: return "none";
    case DivergenceLevel::Warning: return "warning";
    case DivergenceLevel::Stand: return "stand";
    case DivergenceLevel::Damping: return "damping";
  }
  return "unknown";
}

/// Thresholds of the DivergenceMonitor (file comment); part of SafetyConfig.
struct DivergenceConfig {
  bool enabled = true;  ///< false: the level stays None
  double warn_orientation = 0.25;     ///< rad
  double warn_com = 0.10;             ///< m
  double stand_orientation = 0.40;    ///< rad
  double stand_com = 0.20;            ///< m
  double damping_orientation = 0.70;  ///< rad (the fall check of the simulator is 1.0 rad of roll / pitch)
  double missing_contact_time = 0.15; ///< s, planned stance without measured contact
  double escalate_time = 0.03;        ///< s above a threshold before Stand / Damping
  double recover_time = 0.5;          ///< s below the warning thresholds to release Stand
};

/// Tracking-error watch that warns before a fall and escalates to the stand
/// gait, then to damping (file comment). Heap-free, noexcept.
template <int Legs>
class DivergenceMonitor {
 public:
  /// One tick's verdict.
  struct Status {
    DivergenceLevel level = DivergenceLevel::None;  ///< the most severe level reached this tick
    double orientation_error = 0.0;  ///< rad
    double com_error = 0.0;          ///< m
    std::array<bool, Legs> missing_contact{};  ///< planned stance, no contact for too long
  };

  void reset() { *this = DivergenceMonitor(); }  ///< Forget every timer and the stand latch.

  /// One tick; dt in s. Returns the level for this tick.
  const Status& update(const DivergenceConfig& c, double e_R, double e_c, const std::array<bool, Legs>& planned_stance,
                       const std::array<bool, Legs>& measured_contact, double dt) noexcept {
    st_ = Status();
    st_.orientation_error = e_R;
    st_.com_error = e_c;
    if (!c.enabled) {
      standing_ = false;
      return st_;
    }
    bool warn = e_R > c.warn_orientation || e_c > c.warn_com;
    for (int l = 0; l < Legs; ++l) {
      ever_contact_ = ever_contact_ || measured_contact[l];
      missing_time_[l] = planned_stance[l] && !measured_contact[l] ? missing_time_[l] + dt : 0.0;
      st_.missing_contact[l] = ever_contact_ && missing_time_[l] > c.missing_contact_time;
      warn = warn || st_.missing_contact[l];
    }
    stand_time_ = e_R > c.stand_orientation || e_c > c.stand_com ? stand_time_ + dt : 0.0;
    damp_time_ = e_R > c.damping_orientation ? damp_time_ + dt : 0.0;
    calm_time_ = warn ? 0.0 : calm_time_ + dt;
    if (stand_time_ >= c.escalate_time) standing_ = true;
    if (standing_ && calm_time_ >= c.recover_time) standing_ = false;
    if (damp_time_ >= c.escalate_time) st_.level = DivergenceLevel::Damping;
    else if (standing_) st_.level = DivergenceLevel::Stand;
    else if (warn) st_.level = DivergenceLevel::Warning;
    return st_;
  }

  const Status& status() const { return st_; }  ///< the last update()'s verdict
  /// The stand gait is forced (level Stand, or Damping after it).
  bool standing() const { return standing_; }

 private:
  Status st_;
  std::array<double, Legs> missing_time_{};
  double stand_time_ = 0.0, damp_time_ = 0.0, calm_time_ = 0.0;
  bool standing_ = false;
  bool ever_contact_ = false;
};

}  // namespace quadctl::control
