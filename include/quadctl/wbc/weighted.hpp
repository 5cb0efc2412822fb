#pragma once
// WeightedSolver: the same tasks in ONE QP, for comparison with the strict
// hierarchy (hierarchy.hpp) and as the cheaper alternative.
//
//   min_{z, s}  1/2 sum_{t soft} c_t^2 (|A_t z - b_t|^2 + |s_t|^2)
//   s.t.        A_t z = b_t,  lower_t <= C_t z <= upper_t   for the tasks of the
//                                                     highest priority (hard)
//               lower_t - s_t <= C_t z <= upper_t + s_t      for soft tasks with rows C
//
// c_t = weight_t * level_ratio^-(k_t - 1), with k_t = 1, 2, ... the rank of
// the task's priority among the soft priorities: each level counts
// level_ratio times less than the one above (the hierarchy is the limit
// level_ratio -> infinity, which the tests show). Here the lowest-priority
// tasks (nominal posture, eq. 47) act on every direction the others leave
// loose, which they cannot do in the strict hierarchy of Table 3 where the
// null space is empty before them (NOTES).
//
// If the hard rows are infeasible, the QP is re-solved with the hard
// inequality rows softened (weight hard_slack_weight, eq. 48) and the
// report says so. Heap-free.
#include <algorithm>
#include <array>
#include <cmath>

#include "quadctl/qp/qp.hpp"
#include "quadctl/qp/warm_start.hpp"
#include "quadctl/wbc/hierarchy.hpp"
#include "quadctl/wbc/task.hpp"

namespace quadctl::wbc {

/// Settings of the weighted mode (one QP for all priorities; file comment).
struct WeightedSettings {
  double level_ratio = 100.0;        ///< weight ratio between consecutive soft priorities
  double hard_slack_weight = 1e3;    ///< slack weight of the hard inequalities in the fallback
  bool report_objectives = true;     ///< as HierarchySettings::report_objectives
  qp::Settings qp;  ///< the QP's settings
};

/// All priorities in one QP: the highest hard, the others weighted by
/// level_ratio per level (file comment). Heap-free.
template <int NZ, int EqMax, int InMax, int MaxTasks, int LevelEqMax, int InTotalMax>
class WeightedSolver {
 public:
  using TaskT = Task<NZ, EqMax, InMax>;  ///< rows of one task
  using Vector = BoundedVector<NZ>;  ///< z
  using Report = HierarchyReport<MaxTasks>;  ///< report of a solve (one entry per priority)
  static constexpr int kQpN = NZ + InTotalMax;  ///< most QP variables: z plus one slack per inequality row
  static constexpr int kQpIn = 2 * InTotalMax;  ///< most QP inequality rows: a two-sided row with slack is two rows
  using QpProblem = qp::Problem<kQpN, LevelEqMax, kQpIn>;  ///< the QP
  using QpResult = qp::Result<kQpN, LevelEqMax, kQpIn>;  ///< its solution and info
  using QpSolver = qp::Solver<kQpN, LevelEqMax, kQpIn>;  ///< the QP solver

  WeightedSettings settings;  ///< may be changed between solves

  WeightedSolver() = default;
  explicit WeightedSolver(const WeightedSettings& s) : settings(s) {}  ///< With the given settings.

  /// Same contract as HierarchicalSolver::solve. The report has one entry
  /// per priority (status QpHard / QpSlack for all of them, the objective
  /// per priority as in the hierarchy).
  bool solve(const TaskT* const* tasks, int count, int n, Vector& z, unsigned signature = 0);

  const Report& report() const { return report_; }  ///< the last solve's report
  /// LevelReport::objective per priority at z into rep (the tasks of the
  /// last solve must still be alive and unchanged).
  void levelObjectives(const Vector& z, Report& rep) const {
    for (int p = 0; p < rep.num_levels; ++p) rep.levels[p].objective = 0.0;
    for (int i = 0; i < nt_; ++i) {
      const TaskT& t = *sorted_[i];
      const double r = t.residual(z);
      LevelReport& l = rep.levels[level_of_[i]];
      l.objective = std::sqrt(l.objective * l.objective + t.weight * t.weight * r * r);
    }
  }

 private:
  // Assembles and solves the QP. soften_hard: hard inequality rows get slacks.
  qp::Status build(int n, int meq, int kin_hard, int kin_soft, int rows_soft, bool soften_hard, unsigned sig) {
    const int p0 = sorted_[0]->priority;
    const int ns = kin_soft + (soften_hard ? kin_hard : 0);  // slack variables
    const int rows_in = (soften_hard ? 0 : kin_hard) + rows_soft;
    prob_.resize(n + ns, meq, rows_in);
    int eq = 0, in = 0, sl = 0;
    for (int i = 0; i < nt_; ++i) {
      const TaskT& t = *sorted_[i];
      const bool hard = t.priority == p0;
      if (hard) {
        if (t.rowsEq() > 0) {
          prob_.A.block(eq, 0, t.rowsEq(), n) = t.A;
          prob_.b.segment(eq, t.rowsEq()) = t.b;
          eq += t.rowsEq();
        }
      } else if (t.rowsEq() > 0) {
        const double c2 = scale_[i] * scale_[i];
        prob_.H.topLeftCorner(n, n).noalias() += c2 * (t.A.transpose() * t.A);
        prob_.g.head(n).noalias() -= c2 * (t.A.transpose() * t.b);
      }
      if (t.rowsIn() == 0) continue;
      if (hard && !soften_hard) {
        for (int j = 0; j < t.rowsIn(); ++j, ++in) {
          prob_.C.row(in).head(n) = t.C.row(j);
          prob_.l[in] = t.lower[j];
          prob_.u[in] = t.upper[j];
        }
        continue;
      }
      const double c = hard ? settings.hard_slack_weight : scale_[i];
      for (int j = 0; j < t.rowsIn(); ++j, ++sl) {
        const int col = n + sl;
        prob_.H(col, col) = c * c;
        if (std::isfinite(t.upper[j])) {
          prob_.C.row(in).head(n) = t.C.row(j);
          prob_.C(in, col) = -1.0;
          prob_.u[in] = t.upper[j];
          ++in;
        }
        if (std::isfinite(t.lower[j])) {
          prob_.C.row(in).head(n) = t.C.row(j);
          prob_.C(in, col) = 1.0;
          prob_.l[in] = t.lower[j];
          ++in;
        }
      }
    }
    // Exact symmetry (the solver checks it).
    prob_.H = (0.5 * (prob_.H + prob_.H.transpose())).eval();
    solver_.settings = settings.qp;
    last_status_ = warm_[soften_hard ? 1 : 0].solve(solver_, prob_, res_, sig);
    return last_status_;
  }

  bool fail(qp::Status s) {
    report_.success = false;
    report_.failed_level = 0;
    report_.failure_status = s;
    return false;
  }

  Report report_;
  std::array<const TaskT*, MaxTasks> sorted_{};
  std::array<int, MaxTasks> level_of_{};
  std::array<double, MaxTasks> scale_{};
  int nt_ = 0;
  qp::Status last_status_ = qp::Status::Optimal;
  QpProblem prob_;
  QpResult res_;
  QpSolver solver_;
  std::array<qp::WarmStartMemory<kQpIn>, 2> warm_{};  // the QP and its softened variant
};

template <int NZ, int EqMax, int InMax, int MaxTasks, int LevelEqMax, int InTotalMax>
bool WeightedSolver<NZ, EqMax, InMax, MaxTasks, LevelEqMax, InTotalMax>::solve(const TaskT* const* tasks, int count, int n, Vector& z,
                                                                  unsigned signature) {
  report_ = Report();
  z.setZero(n);
  if (n <= 0 || n > NZ || count < 0 || count > MaxTasks) return fail(qp::Status::InvalidInput);
  // Sort the enabled tasks by priority (stable).
  nt_ = 0;
  for (int i = 0; i < count; ++i) {
    const TaskT* t = tasks[i];
    if (!t || !t->enabled()) continue;
    if (t->cols() != n) return fail(qp::Status::InvalidInput);
    int k = nt_++;
    while (k > 0 && sorted_[k - 1]->priority > t->priority) {
      sorted_[k] = sorted_[k - 1];
      --k;
    }
    sorted_[k] = t;
  }
  if (nt_ == 0) {
    report_.success = true;
    return true;
  }
  // Levels, scales and sizes.
  int L = 0;
  int meq = 0, kin_hard = 0, kin_soft = 0, rows_soft = 0;
  const int p0 = sorted_[0]->priority;
  for (int i = 0; i < nt_; ++i) {
    const TaskT& t = *sorted_[i];
    if (i == 0 || t.priority != sorted_[i - 1]->priority) {
      level_of_[i] = L++;
      report_.levels[L - 1].priority = t.priority;
    } else {
      level_of_[i] = L - 1;
    }
    LevelReport& rep = report_.levels[level_of_[i]];
    ++rep.tasks;
    rep.rows_eq += t.rowsEq();
    rep.rows_in += t.rowsIn();
    rep.free_before = n;
    scale_[i] = t.priority == p0 ? 1.0 : t.weight * std::pow(settings.level_ratio, -(level_of_[i] - 1));
    if (t.priority == p0) {
      meq += t.rowsEq();
      kin_hard += t.rowsIn();
    } else {
      kin_soft += t.rowsIn();
      for (int j = 0; j < t.rowsIn(); ++j)
        rows_soft += (std::isfinite(t.upper[j]) ? 1 : 0) + (std::isfinite(t.lower[j]) ? 1 : 0);
    }
  }
  report_.num_levels = L;
  if (meq > LevelEqMax || kin_hard + kin_soft > InTotalMax) return fail(qp::Status::InvalidInput);

  bool ok = build(n, meq, kin_hard, kin_soft, rows_soft, false, signature) == qp::Status::Optimal;
  bool softened = false;
  if (!ok && last_status_ == qp::Status::Infeasible && kin_hard > 0) {
    int rows_hard = 0;
    for (int i = 0; i < nt_ && sorted_[i]->priority == p0; ++i)
      for (int j = 0; j < sorted_[i]->rowsIn(); ++j)
        rows_hard += (std::isfinite(sorted_[i]->upper[j]) ? 1 : 0) + (std::isfinite(sorted_[i]->lower[j]) ? 1 : 0);
    ok = build(n, meq, kin_hard, kin_soft, rows_soft + rows_hard, true, signature) == qp::Status::Optimal;
    softened = true;
  }
  for (int p = 0; p < L; ++p) {
    LevelReport& rep = report_.levels[p];
    rep.qp_status = last_status_;
    rep.qp_iterations = res_.iterations;
    rep.qp_solves = softened ? 2 : 1;
    rep.status = ok ? (softened ? LevelStatus::QpSlack : LevelStatus::QpHard) : LevelStatus::Failed;
  }
  report_.qp_solves = softened ? 2 : 1;
  if (!ok) return fail(last_status_);
  z = res_.x.head(n);
  if (settings.report_objectives) levelObjectives(z, report_);
  report_.success = true;
  return true;
}

}  // namespace quadctl::wbc
