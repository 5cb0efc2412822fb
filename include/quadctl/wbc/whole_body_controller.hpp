#pragma once
// WholeBodyController<ModelT, Extra...>: tasks (Sect. 3.2) -> hierarchy
// (3.3) -> accelerations, contact forces and joint torques (eq. 32).
//
//   Data<Model> data;
//   computeAllTerms(model, data, q, v);        // dynamics/all_terms.hpp: M, h, Jacobians, CoM
//   WholeBodyController<Model> wbc(model);     // Table 3, hierarchical
//   const auto& sol = wbc.solve(data, q, v, ref);
//   if (sol.success) use(sol.tau, sol.vdot, sol.force);
//
// The task set is the paper's nine tasks (TaskId order) followed by the
// extra task types Extra... (task_context.hpp; examples/joint_limit_task.cpp
// adds one): WholeBodyController<Model, MyTask<Model>> with
// config().extra_tasks[0] = {priority, weight}; the task object itself
// (parameters, state) is extraTask<0>(). All storage is sized at compile
// time from the task types (task_set.hpp); nothing allocates.
//
// The contact set is ref.stance: stance feet get force variables and the
// contact-motion rows, swing feet the swing-foot rows (no force variables).
// The active solver is chosen by config().mode. Only that solver exists
// (one std::variant holds either): each is a few hundred KB of fixed-size
// QP workspace and a tick uses one, so keeping both would double the
// object. A change of mode constructs the other one in place at the next
// solve (no heap; its warm starts begin cold). The tick computes no task
// residuals: report() does, when asked (a copy, for tests and logging);
// summary() is the cheap per-tick part.
#include <array>
#include <cmath>
#include <tuple>
#include <utility>
#include <variant>

#include "quadctl/dynamics/all_terms.hpp"
#include "quadctl/wbc/config.hpp"
#include "quadctl/wbc/hierarchy.hpp"
#include "quadctl/wbc/reference.hpp"
#include "quadctl/wbc/task_context.hpp"
#include "quadctl/wbc/task_set.hpp"
#include "quadctl/wbc/tasks.hpp"
#include "quadctl/wbc/weighted.hpp"

namespace quadctl::wbc {

/// Per-task outcome of a solve.
struct TaskReport {
  const char* name = "";       ///< the task type's kName
  bool active = false;         ///< enabled and had rows this tick
  int priority = -1;           ///< its priority in the last solve (-1: off)
  ///@{
  int rows_eq = 0, rows_in = 0;  ///< equality and inequality rows it wrote
  ///@}
  double eq_residual = 0.0;    ///< |A z - b|_2, unweighted
  double in_violation = 0.0;   ///< max row violation, unweighted
};

/// Everything about the last solve (WholeBodyController::report()).
template <int NumTasks>
struct WbcReport {
  WbcMode mode = WbcMode::Hierarchical;  ///< solver used
  int num_variables = 0;                 ///< n = nv + 3 nc, columns of z
  int num_contacts = 0;                  ///< nc, stance feet
  HierarchyReport<NumTasks> solver;            ///< per-level status, iterations, ranks, objectives
  std::array<TaskReport, NumTasks> tasks{};    ///< TaskId order, then the extra tasks
  bool success = false;                        ///< as WbcSummary::success
};

/// The part of a solve's outcome a tick logs (Controller diagnostics): a
/// few numbers, not the per-level and per-task arrays.
struct WbcSummary {
  WbcMode mode = WbcMode::Hierarchical;  ///< solver used
  bool success = false;       ///< as Solution::success
  int num_variables = 0;      ///< n = nv + 3 nc, columns of z
  int num_contacts = 0;       ///< nc, stance feet
  int num_levels = 0;         ///< priority levels solved (hierarchy.hpp)
  int qp_solves = 0;          ///< QPs solved over all levels
  int qp_iterations = 0;      ///< active-set changes summed over all QPs
  int backtracks = 0;         ///< tentative levels re-solved as QPs (hierarchy.hpp)
  int failed_level = -1;      ///< first level that failed, -1: none
  qp::Status failure_status = qp::Status::Optimal;  ///< why it failed (e.g. InvalidInput when a task overran its declared rows)
  bool hard_relaxed = false;  ///< the highest level needed the slacks of eq. 48 (QpSlack)
};

/// The whole-body controller of the paper's Sect. 3: the tasks (the paper's
/// nine, then Extra...) on z = [vdot; lambda_stance], solved as a strict
/// hierarchy or one weighted QP, and the joint torques of eq. 32. Heap-free.
template <class ModelT, class... Extra>
class WholeBodyController {
 public:
  using Dims = WbcDims<ModelT, Extra...>;  ///< storage bounds from the task types
  static constexpr int kLegs = ModelT::kLegs;  ///< legs
  static constexpr int nv = ModelT::nv;  ///< velocity dimension
  static constexpr int nj = ModelT::nj;  ///< joints
  static constexpr int kNZ = Dims::kNZ;  ///< most columns of z (all feet in stance)
  static constexpr int kNumTasks = Dims::kNumTasks;  ///< task types, built-in and extra
  static constexpr int kNumExtra = Dims::kNumExtra;  ///< extra (user) task types
  using TaskT = typename Dims::TaskT;  ///< rows of one task
  using TaskTypes = typename Dims::Tasks;  ///< std::tuple of the task types
  using Config = WbcConfig<nj>;  ///< gains, limits, priorities, mode
  using ZVector = BoundedVector<kNZ>;  ///< z = [vdot; lambda_stance] (eq. 33)
  using JointVector = typename ModelT::JointVector;  ///< per joint
  using TangentVector = typename ModelT::TangentVector;  ///< layout of v (world-frame base)
  using ConfigVector = typename ModelT::ConfigVector;  ///< layout of q
  /// The strict-hierarchy solver (eqs. 48-58).
  using Hierarchy = HierarchicalSolver<kNZ, Dims::kTaskEqMax, Dims::kTaskInMax, kNumTasks, Dims::kLevelEqMax,
                                       Dims::kInTotalMax>;
  /// The weighted solver (one QP).
  using Weighted =
      WeightedSolver<kNZ, Dims::kTaskEqMax, Dims::kTaskInMax, kNumTasks, Dims::kLevelEqMax, Dims::kInTotalMax>;
  using Reference = WbcReference<kLegs>;  ///< what is tracked (world frame)
  using Report = WbcReport<kNumTasks>;  ///< full report of a solve

  /// The result of solve().
  struct Solution {
    bool success = false;         ///< the tasks fitted their rows, the solver succeeded, z and tau are finite
    ContactSet<kLegs> contacts;   ///< the stance feet of this solve (ref.stance)
    ZVector z;                                    ///< [vdot; lambda_stance]
    TangentVector vdot = TangentVector::Zero();   ///< vdot* (layout of v: base m/s^2, rad/s^2 world; joints rad/s^2)
    std::array<Vec3, kLegs> force{};              ///< N, ground force on the robot at each foot, world; zero in swing
    JointVector tau = JointVector::Zero();        ///< N m, joint torques tau* of eq. 32
  };

  /// Copies the model; cfg may be changed later through config().
  explicit WholeBodyController(const ModelT& model, const Config& cfg = Config()) : model_(model), cfg_(cfg) {
    names(std::make_index_sequence<kNumTasks>{});
  }

  /// The state of WholeBodyController(model(), cfg), reached in place:
  /// `wbc = WholeBodyController(model, cfg)` would put a temporary of this
  /// object's size (hundreds of KB) on the stack. The task objects are
  /// default-constructed again. Not real-time (it rewrites the storage).
  void reset(const Config& cfg) {
    cfg_ = cfg;
    types_ = TaskTypes();
    for (TaskT& t : tasks_) {
      t.priority = 0;
      t.weight = 1.0;
      t.resize(0, 0, 0);
    }
    names(std::make_index_sequence<kNumTasks>{});
    solvers_.template emplace<Hierarchy>();
    sol_.success = false;
    sol_.contacts.set(std::array<bool, kLegs>{});
    sol_.z.resize(0);
    sol_.vdot.setZero();
    for (Vec3& f : sol_.force) f.setZero();
    sol_.tau.setZero();
    summary_ = WbcSummary();
    solver_ran_ = false;
  }

  Config& config() { return cfg_; }  ///< settings; changes apply at the next solve
  const Config& config() const { return cfg_; }  ///< settings
  const ModelT& model() const { return model_; }  ///< the robot

  /// One solve. `data` must hold computeAllTerms(model, data, q, v).
  const Solution& solve(const Data<ModelT>& data, const ConfigVector& q, const TangentVector& v,
                        const Reference& ref) noexcept;

  const Solution& solution() const { return sol_; }  ///< the last solve's result
  /// The last solve in full, residuals included (computed here, not in the tick).
  Report report() const;
  const WbcSummary& summary() const { return summary_; }  ///< the last solve in a few numbers
  const TaskT& task(TaskId id) const { return tasks_[static_cast<int>(id)]; }  ///< rows of a built-in task, last solve
  /// Rows of task i (TaskId order, then the extra tasks) of the last solve.
  const TaskT& taskRows(int i) const { return tasks_[i]; }
  /// The strict-hierarchy solver (its report, bases), nullptr while the
  /// weighted one is in use.
  const Hierarchy* hierarchy() const { return std::get_if<Hierarchy>(&solvers_); }
  /// The weighted solver, nullptr while the hierarchy is in use.
  const Weighted* weighted() const { return std::get_if<Weighted>(&solvers_); }
  /// The i-th extra task object (its parameters and state).
  template <int I>
  auto& extraTask() {
    static_assert(I >= 0 && I < kNumExtra, "no such extra task");
    return std::get<kTaskCount + I>(types_);
  }
  /// The i-th extra task object, read-only.
  template <int I>
  const auto& extraTask() const {
    static_assert(I >= 0 && I < kNumExtra, "no such extra task");
    return std::get<kTaskCount + I>(types_);
  }

 private:
  template <std::size_t... I>
  void names(std::index_sequence<I...>) {
    ((tasks_[I].name = std::tuple_element_t<I, TaskTypes>::kName), ...);
  }
  // The solver S, constructed in place (no heap) if the other one was in use.
  template <class S>
  S& activeSolver() noexcept {
    if (!std::holds_alternative<S>(solvers_)) solvers_.template emplace<S>();
    return *std::get_if<S>(&solvers_);
  }
  const TaskSetting& setting(int i) const {
    return i < kTaskCount ? cfg_.tasks[i] : cfg_.extra_tasks[i - kTaskCount];
  }
  // One task's rows; false when its fill() broke the declared bounds.
  template <std::size_t I>
  bool fillTask(const TaskContext<ModelT>& c) {
    using T = std::tuple_element_t<I, TaskTypes>;
    TaskT& t = tasks_[I];
    const TaskSetting& st = setting(static_cast<int>(I));
    t.priority = st.priority;
    t.weight = st.weight;
    if (t.priority < 0) {
      t.resize(c.n, 0, 0);
      return true;
    }
    std::get<I>(types_).fill(c, t);
    return t.cols() == c.n && t.rowsEq() <= T::kRowsEq && t.rowsIn() <= T::kRowsIn;
  }
  template <std::size_t... I>
  bool buildTasks(const TaskContext<ModelT>& c, std::index_sequence<I...>) {
    bool ok = true;
    ((ok = fillTask<I>(c) && ok), ...);  // every task, in order, even after a bad one
    return ok;
  }

  ModelT model_;  // a copy: small, and the controller must not dangle
  Config cfg_;
  TaskTypes types_;  // the task objects (the paper's are empty)
  std::array<TaskT, kNumTasks> tasks_;
  std::variant<Hierarchy, Weighted> solvers_;  // the one of config().mode (see the header)
  Solution sol_;
  WbcSummary summary_;
  bool solver_ran_ = false;  // false when a task's rows were refused before any solver ran
};

template <class ModelT, class... Extra>
auto WholeBodyController<ModelT, Extra...>::solve(const Data<ModelT>& data, const ConfigVector& q,
                                                  const TangentVector& v, const Reference& ref) noexcept
    -> const Solution& {
  Solution& s = sol_;
  s.success = false;
  s.contacts.set(ref.stance);
  const ContactSet<kLegs>& cs = s.contacts;
  const int n = cs.numVariables(nv);
  summary_ = WbcSummary();
  summary_.mode = cfg_.mode;
  summary_.num_variables = n;
  summary_.num_contacts = cs.count;
  const TaskContext<ModelT> ctx{model_, data, q, v, ref, cs, cfg_, n};
  bool ok = buildTasks(ctx, std::make_index_sequence<kNumTasks>{});

  std::array<const TaskT*, kNumTasks> list{};
  for (int i = 0; i < kNumTasks; ++i) list[i] = &tasks_[i];
  const HierarchyReport<kNumTasks>* rep = nullptr;
  solver_ran_ = ok;
  if (!ok) {
    summary_.failure_status = qp::Status::InvalidInput;  // a task wrote more rows than it declared
    s.z.setZero(n);
  } else if (cfg_.mode == WbcMode::Weighted) {
    Weighted& w = activeSolver<Weighted>();
    w.settings.level_ratio = cfg_.weighted_level_ratio;
    w.settings.hard_slack_weight = cfg_.weighted_hard_slack_weight;
    w.settings.qp = cfg_.qp;
    w.settings.report_objectives = false;
    ok = w.solve(list.data(), kNumTasks, n, s.z, cs.mask());
    rep = &w.report();
  } else {
    Hierarchy& h = activeSolver<Hierarchy>();
    h.settings.rank_tolerance = cfg_.rank_tolerance;
    h.settings.feasibility_tolerance = cfg_.feasibility_tolerance;
    h.settings.multiplier_tolerance = cfg_.multiplier_tolerance;
    h.settings.defer_feasibility = cfg_.defer_feasibility;
    h.settings.qp = cfg_.qp;
    h.settings.report_objectives = false;
    ok = h.solve(list.data(), kNumTasks, n, s.z, cs.mask());
    rep = &h.report();
  }
  if (rep) {
    summary_.num_levels = rep->num_levels;
    summary_.qp_solves = rep->qp_solves;
    summary_.backtracks = rep->backtracks;
    summary_.failed_level = rep->failed_level;
    summary_.failure_status = rep->failure_status;
    for (int p = 0; p < rep->num_levels; ++p) summary_.qp_iterations += rep->levels[p].qp_iterations;
    summary_.hard_relaxed = rep->num_levels > 0 && rep->levels[0].status == LevelStatus::QpSlack;
  }
  ok = ok && s.z.allFinite();
  s.vdot = s.z.head(nv);
  for (int l = 0; l < kLegs; ++l)
    s.force[l] = cs.stance[l] ? Vec3(s.z.template segment<3>(cs.forceColumn(nv, l))) : Vec3::Zero();
  s.tau = jointTorques<ModelT>(data, cs, s.z);
  ok = ok && s.tau.allFinite();
  s.success = ok;
  summary_.success = ok;
  return s;
}

template <class ModelT, class... Extra>
auto WholeBodyController<ModelT, Extra...>::report() const -> Report {
  Report r;
  r.mode = summary_.mode;
  r.num_variables = summary_.num_variables;
  r.num_contacts = summary_.num_contacts;
  r.success = summary_.success;
  // The solver of the last solve (the variant changes only inside solve()).
  if (solver_ran_) {
    std::visit(
        [&](const auto& solver) {
          r.solver = solver.report();
          if (r.solver.success) solver.levelObjectives(sol_.z, r.solver);
        },
        solvers_);
  }
  for (int i = 0; i < kNumTasks; ++i) {
    const TaskT& t = tasks_[i];
    TaskReport& tr = r.tasks[i];
    tr.name = t.name;
    tr.active = t.enabled();
    tr.priority = t.priority;
    tr.rows_eq = t.rowsEq();
    tr.rows_in = t.rowsIn();
    const bool sized = t.cols() == static_cast<int>(sol_.z.size());
    tr.eq_residual = tr.active && sized ? t.equalityResidual(sol_.z) : 0.0;
    tr.in_violation = tr.active && sized ? t.inequalityViolation(sol_.z) : 0.0;
  }
  return r;
}

}  // namespace quadctl::wbc
