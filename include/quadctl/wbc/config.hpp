#pragma once
// WbcConfig: the task set, its hierarchy (Table 3 by default), gains, limits
// and the solver mode. A plain struct: every field may be changed at run
// time between ticks (no allocation, takes effect on the next tick).
//
//   cfg.mode = WbcMode::Weighted;                              // one QP
//   cfg.task(TaskId::Posture).priority = 2;                   // move a task
//   cfg.task(TaskId::SwingFootPosition).weight = 1.0;         // re-weight
//   cfg.task(TaskId::ContactForceRegularisation).priority = -1; // disable
//   cfg.extra_tasks[0] = {1, 1.0};  // the first extra task type (task_set.hpp)
//
// Table 3 in the strict hierarchy (measured, tests/wbc/test_wbc_physics.cpp):
// priorities 0 and 1 leave nv + 3 nc - 6 - 3 nc = 12 free directions of z
// for any number nc of stance feet (0 to 4), and the priority-2 rows (CoM 3,
// orientation 3, swing feet 3 each, force regularisation 3 per stance foot:
// always 18 rows) have rank 12 on them, so priority 3 (posture) always meets
// an empty null space and never acts: every direction, joint drift
// included, is already fixed by priority 2. The posture task acts in the
// weighted mode (WbcMode::Weighted), when it is moved into priority 2, or
// when tasks are disabled so that a level leaves freedom.
#include <array>

#include "quadctl/qp/settings.hpp"
#include "quadctl/spatial/so3.hpp"

namespace quadctl::wbc {

/// The paper's tasks (Sect. 3.2), in Table 3 order.
enum class TaskId : int {
  DynamicConsistency = 0,      ///< eq. 35 (corrected)
  TorqueLimits,                ///< eq. 36
  ContactForceLimits,          ///< eq. 37 (pyramid, eq. 26)
  ContactMotion,               ///< eqs. 38-39
  ComPosition,                 ///< eqs. 41-43 on the CoM
  BaseOrientation,             ///< eqs. 44-46
  SwingFootPosition,           ///< eqs. 41-43 on the swing feet
  ContactForceRegularisation,  ///< eq. 40
  Posture,                     ///< eq. 47, minimum motion / nominal posture
  Count
};
inline constexpr int kTaskCount = static_cast<int>(TaskId::Count);  ///< number of built-in tasks (Count excluded)

/// Name of a task for reports and logs.
constexpr const char* toString(TaskId id) {
  switch (id) {
    case TaskId::DynamicConsistency: return "dynamic-consistency";
    case TaskId::TorqueLimits: return "torque-limits";
    case TaskId::ContactForceLimits: return "contact-force-limits";
    case TaskId::ContactMotion: return "contact-motion";
    case TaskId::ComPosition: return "com-position";
    case TaskId::BaseOrientation: return "base-orientation";
    case TaskId::SwingFootPosition: return "swing-foot-position";
    case TaskId::ContactForceRegularisation: return "contact-force-regularisation";
    case TaskId::Posture: return "posture";
    case TaskId::Count: break;
  }
  return "unknown";
}

/// How the task priorities are solved.
enum class WbcMode : int {
  Hierarchical = 0,  ///< strict hierarchy, eqs. 51-58 (hierarchy.hpp)
  Weighted,          ///< one QP, highest priority hard, the rest weighted (weighted.hpp)
};

/// Priority and weight of one task (configuration, may change between ticks).
struct TaskSetting {
  int priority = 0;     ///< 0 highest; < 0 disables the task
  double weight = 1.0;  ///< row scale within the priority (> 0 and finite, else the task is off)
};

/// Most extra (user) task types a WholeBodyController may carry
/// (task_set.hpp); their settings are WbcConfig::extra_tasks.
inline constexpr int kMaxExtraTasks = 4;

/// Gains of the motion tasks (acceleration units: 1/s^2, 1/s). The CoM and
/// orientation gains are on the heading axes (x forward, y left, z up of
/// Rz(base yaw); roll, pitch, yaw), as the planner's (tasks.hpp
/// HeadingAxesGain); the swing feet's on world axes.
struct WbcGains {
  Vec3 com_kp = Vec3(60.0, 60.0, 100.0);   ///< eq. 43 (the planner's forces carry the feed-forward)
  Vec3 com_kd = Vec3(15.0, 15.0, 20.0);  ///< 1/s, eq. 43 damping, axes as com_kp
  Vec3 ori_kp = Vec3(100.0, 100.0, 60.0);  ///< eq. 46
  Vec3 ori_kd = Vec3(20.0, 20.0, 15.0);  ///< 1/s, eq. 46 damping, axes as ori_kp
  Vec3 swing_kp = Vec3(400.0, 400.0, 400.0);  ///< eq. 43 on the swing feet (omega_n 20 rad/s)
  Vec3 swing_kd = Vec3(40.0, 40.0, 40.0);     ///< critically damped
  double posture_kp = 40.0;                  ///< eq. 47
  double posture_kd = 12.0;  ///< 1/s, eq. 47 damping
};

/// The QP settings of both WBC modes: solver defaults with 3 refinement passes.
inline qp::Settings defaultQpSettings() {
  qp::Settings s;
  s.refinement_steps = 3;
  return s;
}

/// Everything the whole-body controller is configured with (file comment); every
/// field may change between ticks.
template <int Nj>
struct WbcConfig {
  using JointVector = Eigen::Matrix<double, Nj, 1>;  ///< per joint

  WbcMode mode = WbcMode::Hierarchical;  ///< strict hierarchy (default) or one weighted QP
  /// Priority and weight per TaskId; default: Table 3's priorities with the
  /// planner's contact forces weighted up (robustTable3()).
  std::array<TaskSetting, kTaskCount> tasks = robustTable3();
  /// Priority and weight of the i-th extra task type of a
  /// WholeBodyController<ModelT, Extra...> (task_context.hpp); off until set.
  std::array<TaskSetting, kMaxExtraTasks> extra_tasks = offTasks();
  WbcGains gains;  ///< gains of the motion tasks

  // Limits.
  double mu = 0.6;        ///< friction coefficient of the pyramid (eq. 26); >= the planner's
  double f_min = 0.0;     ///< N, stance normal force lower bound (eq. 26: f_z >= 0)
  double f_max = 250.0;   ///< N, per foot
  double torque_limit_scale = 1.0;  ///< fraction of model.tau_max used by eq. 36
  JointVector q_nominal = JointVector::Zero();  ///< posture target (eq. 47)

  // Solvers.
  double rank_tolerance = 1e-9;          ///< null_space.hpp
  double feasibility_tolerance = 1e-9;   ///< hierarchy.hpp (deferred rows)
  double multiplier_tolerance = 1e-9;    ///< hierarchy.hpp
  bool defer_feasibility = true;         ///< hierarchy.hpp
  double weighted_level_ratio = 100.0;   ///< weighted.hpp: weight ratio between priorities
  double weighted_hard_slack_weight = 1e3;  ///< weighted.hpp: slack weight of the hard rows when they are infeasible (eq. 48)
  /// QP settings of both modes: solver defaults with 3 refinement passes
  /// (same as hierarchyQpSettings()).
  qp::Settings qp = defaultQpSettings();

  TaskSetting& task(TaskId id) { return tasks[static_cast<int>(id)]; }  ///< setting of a built-in task
  const TaskSetting& task(TaskId id) const { return tasks[static_cast<int>(id)]; }  ///< setting of a built-in task

  /// Table 3's priorities with weights for a robot that is not its model
  /// (issue 9, docs/robustness.md): contact-force tracking 3.0 (Table 3:
  /// 0.15), CoM 0.1 (1.0) and orientation 0.1 (0.5). Priority 2 has 18
  /// rows of rank 12, so its weights decide how far the base follows the
  /// planner's single-rigid-body forces (their PD acts on the composite
  /// inertia, 0.15 kg m^2 on the A1) or the WBC's own acceleration tasks
  /// (which act on the trunk's effective inertia, ~0.04 kg m^2 with four
  /// feet planted). Measured on the A1 in Simbody, standing: roll
  /// stiffness 4 N m/rad with Table 3, 36 with these weights (ideal
  /// plant), 45 on the realistic plant.
  static std::array<TaskSetting, kTaskCount> robustTable3() {
    std::array<TaskSetting, kTaskCount> t = table3();
    t[static_cast<int>(TaskId::ComPosition)].weight = 0.1;
    t[static_cast<int>(TaskId::BaseOrientation)].weight = 0.1;
    t[static_cast<int>(TaskId::ContactForceRegularisation)].weight = 3.0;
    return t;
  }

  /// Every extra task off (priority -1), the default of extra_tasks.
  static std::array<TaskSetting, kMaxExtraTasks> offTasks() {
    std::array<TaskSetting, kMaxExtraTasks> t{};
    for (TaskSetting& s : t) s.priority = -1;
    return t;
  }

  /// Table 3 of the paper (priority 0 highest).
  static std::array<TaskSetting, kTaskCount> table3() {
    std::array<TaskSetting, kTaskCount> t{};
    t[static_cast<int>(TaskId::DynamicConsistency)] = {0, 1.0};
    t[static_cast<int>(TaskId::TorqueLimits)] = {0, 1.0};
    t[static_cast<int>(TaskId::ContactForceLimits)] = {0, 1.0};
    t[static_cast<int>(TaskId::ContactMotion)] = {1, 1.0};
    t[static_cast<int>(TaskId::ComPosition)] = {2, 1.0};
    t[static_cast<int>(TaskId::BaseOrientation)] = {2, 0.5};
    t[static_cast<int>(TaskId::SwingFootPosition)] = {2, 0.75};
    t[static_cast<int>(TaskId::ContactForceRegularisation)] = {2, 0.15};
    t[static_cast<int>(TaskId::Posture)] = {3, 0.2};
    return t;
  }
};

}  // namespace quadctl::wbc
