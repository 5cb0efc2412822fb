#pragma once
// WholeBodyController<ModelT>: tasks (Sect. 3.2) -> hierarchy (3.3) ->
// accelerations, contact forces and joint torques (eq. 32).
//
//   Data<Model> data;
//   computeRobotTerms(model, data, q, v);      // tasks.hpp: M, h, Jacobians, CoM
//   WholeBodyController<Model> wbc(model);     // Table 3, hierarchical
//   const auto& sol = wbc.solve(data, q, v, ref);
//   if (sol.success) use(sol.tau, sol.vdot, sol.force);
//
// The contact set is ref.stance: stance feet get force variables and the
// contact-motion rows, swing feet the swing-foot rows (no force variables).
// The active solver is chosen by config().mode. Nothing allocates.
#include <array>
#include <cmath>

#include "quadctl/wbc/config.hpp"
#include "quadctl/wbc/hierarchy.hpp"
#include "quadctl/wbc/reference.hpp"
#include "quadctl/wbc/tasks.hpp"
#include "quadctl/wbc/weighted.hpp"

namespace quadctl::wbc {

/// Per-task outcome of a solve.
struct TaskReport {
  bool active = false;         ///< enabled and had rows this tick
  int priority = -1;
  int rows_eq = 0, rows_in = 0;
  double eq_residual = 0.0;    ///< |A z - b|_2, unweighted
  double in_violation = 0.0;   ///< max row violation, unweighted
};

template <int MaxLevels>
struct WbcReport {
  WbcMode mode = WbcMode::Hierarchical;
  int num_variables = 0;
  int num_contacts = 0;
  HierarchyReport<MaxLevels> solver;              ///< per-level status, iterations, ranks
  std::array<TaskReport, kTaskCount> tasks{};     ///< indexed by TaskId
  bool success = false;
};

template <class ModelT>
class WholeBodyController {
 public:
  using Dims = WbcDims<ModelT>;
  static constexpr int kLegs = ModelT::kLegs;
  static constexpr int nv = ModelT::nv;
  static constexpr int nj = ModelT::nj;
  static constexpr int kNZ = Dims::kNZ;
  using TaskT = typename Dims::TaskT;
  using Config = WbcConfig<nj>;
  using ZVector = BoundedVector<kNZ>;
  using JointVector = typename ModelT::JointVector;
  using TangentVector = typename ModelT::TangentVector;
  using ConfigVector = typename ModelT::ConfigVector;
  using Hierarchy = HierarchicalSolver<kNZ, Dims::kTaskEqMax, Dims::kTaskInMax, kTaskCount, Dims::kLevelEqMax,
                                       Dims::kInTotalMax>;
  using Weighted =
      WeightedSolver<kNZ, Dims::kTaskEqMax, Dims::kTaskInMax, kTaskCount, Dims::kLevelEqMax, Dims::kInTotalMax>;
  using Reference = WbcReference<kLegs>;
  using Report = WbcReport<kTaskCount>;

  struct Solution {
    bool success = false;
    ContactSet<kLegs> contacts;
    ZVector z;                                    ///< [vdot; lambda_stance]
    TangentVector vdot = TangentVector::Zero();
    std::array<Vec3, kLegs> force{};              ///< on the robot at each foot, world; zero in swing
    JointVector tau = JointVector::Zero();        ///< eq. 32
  };

  explicit WholeBodyController(const ModelT& model, const Config& cfg = Config()) : model_(model), cfg_(cfg) {
    for (int i = 0; i < kTaskCount; ++i) tasks_[i].name = toString(static_cast<TaskId>(i));
  }

  Config& config() { return cfg_; }
  const Config& config() const { return cfg_; }
  const ModelT& model() const { return model_; }

  /// One solve. `data` must hold computeRobotTerms(model, data, q, v).
  const Solution& solve(const Data<ModelT>& data, const ConfigVector& q, const TangentVector& v,
                        const Reference& ref) noexcept;

  const Solution& solution() const { return sol_; }
  const Report& report() const { return report_; }
  const TaskT& task(TaskId id) const { return tasks_[static_cast<int>(id)]; }
  const Hierarchy& hierarchy() const { return hierarchy_; }

 private:
  void buildTasks(const Data<ModelT>& d, const ConfigVector& q, const TangentVector& v, const Reference& ref,
                  const ContactSet<kLegs>& cs);

  ModelT model_;  // a copy: small, and the controller must not dangle
  Config cfg_;
  std::array<TaskT, kTaskCount> tasks_;
  Hierarchy hierarchy_;
  Weighted weighted_;
  Solution sol_;
  Report report_;
};

template <class ModelT>
void WholeBodyController<ModelT>::buildTasks(const Data<ModelT>& d, const ConfigVector& q, const TangentVector& v,
                                             const Reference& ref, const ContactSet<kLegs>& cs) {
  const WbcGains& g = cfg_.gains;
  const int n = cs.numVariables(nv);
  for (int i = 0; i < kTaskCount; ++i) {
    TaskT& t = tasks_[i];
    t.priority = cfg_.tasks[i].priority;
    t.weight = cfg_.tasks[i].weight;
    if (t.priority < 0) {
      t.resize(n, 0, 0);
      continue;
    }
    switch (static_cast<TaskId>(i)) {
      case TaskId::DynamicConsistency: dynamicConsistencyTask(d, cs, t); break;
      case TaskId::TorqueLimits:
        torqueLimitTask(d, cs, JointVector(cfg_.torque_limit_scale * model_.tau_max), t);
        break;
      case TaskId::ContactForceLimits: contactForceLimitTask(nv, cs, cfg_.mu, cfg_.f_min, cfg_.f_max, t); break;
      case TaskId::ContactMotion: contactMotionTask(d, cs, t); break;
      case TaskId::ComPosition:
        comPositionTask(d, cs, ref.com_pos, ref.com_vel, ref.com_acc, g.com_kp, g.com_kd, t);
        break;
      case TaskId::BaseOrientation:
        baseOrientationTask<ModelT>(d, cs, v, ref.R, ref.omega, ref.omega_dot, g.ori_kp, g.ori_kd, t);
        break;
      case TaskId::SwingFootPosition:
        swingFootTask(d, cs, ref.foot_pos, ref.foot_vel, ref.foot_acc, g.swing_kp, g.swing_kd, t);
        break;
      case TaskId::ContactForceRegularisation: contactForceRegularisationTask(nv, cs, ref.force, t); break;
      case TaskId::Posture:
        postureTask<ModelT>(cs, q, v, cfg_.q_nominal, g.posture_kp, g.posture_kd, t);
        break;
      case TaskId::Count: break;
    }
  }
}

template <class ModelT>
auto WholeBodyController<ModelT>::solve(const Data<ModelT>& data, const ConfigVector& q, const TangentVector& v,
                                        const Reference& ref) noexcept -> const Solution& {
  Solution& s = sol_;
  s.success = false;
  s.contacts.set(ref.stance);
  const ContactSet<kLegs>& cs = s.contacts;
  const int n = cs.numVariables(nv);
  report_.mode = cfg_.mode;
  report_.num_variables = n;
  report_.num_contacts = cs.count;
  buildTasks(data, q, v, ref, cs);

  std::array<const TaskT*, kTaskCount> list{};
  for (int i = 0; i < kTaskCount; ++i) list[i] = &tasks_[i];
  bool ok = false;
  if (cfg_.mode == WbcMode::Weighted) {
    weighted_.settings.level_ratio = cfg_.weighted_level_ratio;
    weighted_.settings.hard_slack_weight = cfg_.weighted_hard_slack_weight;
    weighted_.settings.qp = cfg_.qp;
    ok = weighted_.solve(list.data(), kTaskCount, n, s.z, cs.mask());
    report_.solver = weighted_.report();
  } else {
    hierarchy_.settings.rank_tolerance = cfg_.rank_tolerance;
    hierarchy_.settings.feasibility_tolerance = cfg_.feasibility_tolerance;
    hierarchy_.settings.multiplier_tolerance = cfg_.multiplier_tolerance;
    hierarchy_.settings.defer_feasibility = cfg_.defer_feasibility;
    hierarchy_.settings.qp = cfg_.qp;
    ok = hierarchy_.solve(list.data(), kTaskCount, n, s.z, cs.mask());
    report_.solver = hierarchy_.report();
  }
  ok = ok && s.z.allFinite();
  s.vdot = s.z.head(nv);
  for (int l = 0; l < kLegs; ++l)
    s.force[l] = cs.stance[l] ? Vec3(s.z.template segment<3>(cs.forceColumn(nv, l))) : Vec3::Zero();
  s.tau = jointTorques<ModelT>(data, cs, s.z);
  ok = ok && s.tau.allFinite();
  for (int i = 0; i < kTaskCount; ++i) {
    const TaskT& t = tasks_[i];
    TaskReport& r = report_.tasks[i];
    r.active = t.enabled();
    r.priority = t.priority;
    r.rows_eq = t.rowsEq();
    r.rows_in = t.rowsIn();
    r.eq_residual = r.active ? t.equalityResidual(s.z) : 0.0;
    r.in_violation = r.active ? t.inequalityViolation(s.z) : 0.0;
  }
  s.success = ok;
  report_.success = ok;
  return s;
}

}  // namespace quadctl::wbc
