#pragma once
// Diagnostics of one Controller tick, for logging by a simulator: safety
// mode and reason, per-stage wall time (std::chrono::steady_clock, us), the
// planner's status, the WBC's solve summary. A plain fixed-size struct (copyable, no heap).
#include <array>
#include <cstdint>

#include "quadctl/control/safety.hpp"
#include "quadctl/planner/planner.hpp"
#include "quadctl/wbc/whole_body_controller.hpp"

namespace quadctl::control {

/// Stages of a tick, the index of Diagnostics::stage_us.
enum class Stage : int {
  Input = 0,     ///< validation, command limits
  RobotTerms,    ///< FK, M, h, Jacobians, CoM (computeAllTerms, one FK pass)
  Planner,       ///< MotionPlanner::update
  Wbc,           ///< task assembly + hierarchical / weighted solve + eq. 32
  JointCommand,  ///< eqs. 59-61 and safety
  Total,         ///< the whole tick
  Count
};
inline constexpr int kStageCount = static_cast<int>(Stage::Count);  ///< number of Stage values (Count excluded)

/// Name of a stage for logs.
inline const char* toString(Stage s) {
  switch (s) {
    case Stage::Input: return "input";
    case Stage::RobotTerms: return "robot_terms";
    case Stage::Planner: return "planner";
    case Stage::Wbc: return "wbc";
    case Stage::JointCommand: return "joint_command";
    case Stage::Total: return "total";
    case Stage::Count: break;
  }
  return "unknown";
}

/// What one Controller tick did (Controller::diagnostics()); frames and units
/// per field.
template <int Legs>
struct Diagnostics {
  std::uint64_t tick = 0;  ///< ticks since construction
  double time = 0.0;       ///< input time of this tick

  // Safety.
  SafetyMode mode = SafetyMode::Normal;  ///< safety mode of this tick's output
  bool safe_mode = false;                     ///< mode != Normal
  SafetyReason reason = SafetyReason::None;   ///< the fault, or the most severe warning
  const char* reason_text = "none";  ///< toString(reason), a static string
  int fault_ticks = 0;                        ///< consecutive fault ticks
  bool command_clamped = false;  ///< the command exceeded SafetyConfig's limits and was clamped (the planner's own limits: planner.command_clamped)
  bool command_rejected = false;              ///< non-finite command replaced by zero
  bool quaternion_renormalised = false;  ///< the state's quaternion was slightly non-unit and was normalised
  bool constraints_relaxed = false;           ///< priority-0 rows infeasible (eq. 48 slacks used)
  bool planner_reset = false;                 ///< the planner was (re-)anchored this tick
  DivergenceLevel divergence = DivergenceLevel::None;  ///< divergence_monitor.hpp
  double orientation_error = 0.0;             ///< rad, |Log(R_ref^T R)| (planner reference)
  double com_error = 0.0;                     ///< m, |c_ref - c|
  /// Base-wrench disturbance estimate [force N; moment N m about the CoM],
  /// world (disturbance_observer.hpp); zero when the observer is off.
  Eigen::Matrix<double, 6, 1> disturbance = Eigen::Matrix<double, 6, 1>::Zero();
  double joint_damping_estimate = 0.0;  ///< N m s/rad, mean over the joints (joint_friction_estimator.hpp)
  double joint_coulomb_estimate = 0.0;  ///< N m, mean over the joints
  double joint_armature_error_estimate = 0.0;  ///< kg m^2, mean over the joints (plant minus model)
  std::array<bool, Legs> missing_contact{};   ///< planned stance foot without measured contact for too long

  // Timing, microseconds, indexed by Stage.
  std::array<double, kStageCount> stage_us{};  ///< us of wall time per Stage (steady_clock; for logs, not asserted)

  // Planner.
  bool planner_ran = false;  ///< the planner was updated this tick (false: safe mode before it)
  planner::PlannerStatus planner;  ///< the planner's status of this tick
  planner::GaitType gait = planner::GaitType::Stand;  ///< the gait in effect
  std::array<bool, Legs> stance{};   ///< contact set the WBC used

  // Whole-body controller: the summary of its solve (status, levels, QPs);
  // the per-level and per-task details are Controller::wholeBodyController().report(),
  // computed on demand (not copied every tick).
  bool wbc_ran = false;  ///< the WBC solved this tick
  wbc::WbcSummary wbc;  ///< the WBC solve in a few numbers
  double max_torque_ratio = 0.0;     ///< max |tau_ff| / tau_max
};

}  // namespace quadctl::control
