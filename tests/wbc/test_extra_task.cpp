// An extra task type added from outside the library (the joint-limit task of
// examples/joint_limit_task.hpp) in WholeBodyController<A1, Extra>: the sizes
// follow from the task types, the task joins the hierarchy at the priority
// the config gives it (checked against the lexicographic reference, and for
// strictness), it changes the solution as it should (its rows hold, the
// levels below pay, the levels above do not move), it does nothing below a
// level that leaves no freedom, a task that writes more rows than it
// declared fails the solve cleanly, and nothing allocates.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "a1_stack.hpp"  // the plain A1 stack is compiled once, in the test support library
#include "alloc_counter.hpp"
#include "joint_limit_task.hpp"
#include "lexicographic.hpp"
#include "wbc_fixtures.hpp"

using namespace quadctl;
using namespace wbc_test;
using JL = JointLimitAvoidance<A1>;
using W0 = wbc::WholeBodyController<A1>;
using W1 = wbc::WholeBodyController<A1, JL>;
using wbc::TaskId;

namespace {

// The extra task is index kTaskCount (after the paper's nine).
constexpr int kJl = wbc::kTaskCount;

// A joint range of +-width around the current joints, so that the references
// (scaled up) regularly ask for more joint acceleration than it allows.
void tighten(JL& t, const A1::ConfigVector& q, double width) {
  t.margin = 0.0;
  t.horizon = 0.05;
  t.range_lo = q.tail<12>().array() - width;
  t.range_hi = q.tail<12>().array() + width;
}

struct Levels {
  std::vector<std::vector<const W1::TaskT*>> tasks;
  std::vector<int> priority;
};
// On a failed solve, says which level failed and how (for the log).
template <class Wbc>
bool solved(const Wbc& w) {
  if (w.solution().success) return true;
  const auto rep = w.report();
  const auto& sm = w.summary();
  MESSAGE("solve failed: level " << sm.failed_level << ", status " << std::string(qp::toString(sm.failure_status)) << ", "
                                 << sm.num_contacts << " feet, " << sm.backtracks << " backtracks");
  for (int p = 0; p < rep.solver.num_levels; ++p)
    MESSAGE("  level " << p << " (priority " << rep.solver.levels[p].priority << "): "
                       << std::string(wbc::toString(rep.solver.levels[p].status)) << ", qp "
                       << std::string(qp::toString(rep.solver.levels[p].qp_status))
                       << ", free " << rep.solver.levels[p].free_before << " -> " << rep.solver.levels[p].free_after);
  return false;
}

template <class Report>
double objectiveAt(const Report& rep, int priority) {
  for (int p = 0; p < rep.solver.num_levels; ++p)
    if (rep.solver.levels[p].priority == priority) return rep.solver.levels[p].objective;
  return 0.0;  // no rows at that priority: nothing to miss
}

Levels levelsOf(const W1& w) {
  Levels L;
  for (int pr = 0; pr < 8; ++pr) {
    std::vector<const W1::TaskT*> lev;
    for (int i = 0; i < W1::kNumTasks; ++i) {
      const W1::TaskT& t = w.taskRows(i);
      if (t.enabled() && t.priority == pr) lev.push_back(&t);
    }
    if (!lev.empty()) {
      L.tasks.push_back(lev);
      L.priority.push_back(pr);
    }
  }
  return L;
}

}  // namespace

TEST_CASE("extra task: the WBC's sizes follow from the task types") {
  using D0 = wbc::WbcDims<A1>;
  using D1 = wbc::WbcDims<A1, JL>;
  // The paper's tasks give the sizes that were hand-counted before.
  static_assert(D0::kNumTasks == 9 && D0::kNZ == 30);
  static_assert(D0::kTaskEqMax == 12 && D0::kTaskInMax == 20);
  static_assert(D0::kLevelEqMax == 6 + 12 + 3 + 3 + 12 + 12 + 12);
  static_assert(D0::kInTotalMax == 12 + 20);
  // One more task with 12 inequality rows.
  static_assert(D1::kNumTasks == 10 && D1::kNumExtra == 1);
  static_assert(D1::kTaskInMax == 20 && D1::kInTotalMax == D0::kInTotalMax + 12);
  static_assert(D1::kLevelEqMax == D0::kLevelEqMax);
  W1 w(a1());
  CHECK(std::string(w.taskRows(kJl).name) == "joint-limit-avoidance");
  CHECK(std::string(w.taskRows(static_cast<int>(TaskId::Posture)).name) == "posture");
  CHECK(w.config().extra_tasks[0].priority < 0);  // an extra task is off until the config enables it
}

TEST_CASE("extra task at priority 1: lexicographic order, strict, its rows hold, the level below pays") {
  using Dims = W1::Dims;
  static Lexicographic<W1::TaskT, Dims::kNZ + Dims::kInTotalMax, 2 * Dims::kLevelEqMax, 3 * Dims::kInTotalMax> lex;
  const A1& m = a1();
  static W0 w0(m);
  static W1 w1(m);
  Data<A1> d;
  std::mt19937 rng(11);
  double worst_lex = 0.0, worst_strict = 0.0, worst_rows = 0.0, worst_level0 = 0.0;
  int binding = 0, total = 0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 8; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      const auto ref = nearbyReference(m, d, stance, rng, 4.0);
      // Objectives are compared on the scale of the generalised forces.
      const double scale = std::max(1.0, d.h.cwiseAbs().maxCoeff());
      W1::Config cfg;
      cfg.extra_tasks[0] = {1, 1.0};
      w1.config() = cfg;
      tighten(w1.extraTask<0>(), q, 0.02);
      w1.solve(d, q, v, ref);
      REQUIRE(solved(w1));
      const auto rep = w1.report();
      REQUIRE(rep.tasks[kJl].active);
      CHECK(rep.tasks[kJl].priority == 1);
      CHECK(rep.tasks[kJl].rows_in == 12);

      // The same solve without the task.
      REQUIRE(w0.solve(d, q, v, ref).success);
      const auto rep0 = w0.report();
      const double viol0 = w1.taskRows(kJl).inequalityViolation(w0.solution().z);
      ++total;

      // Its rows hold whenever they are feasible on top of level 0 (level 1
      // then needs no slack), and then the optimal set of level 1 is a
      // subset of the plain WBC's: priority 2 (CoM, orientation, feet,
      // forces) cannot do better than without the task.
      REQUIRE(rep.solver.levels[1].priority == 1);
      const bool feasible = rep.solver.levels[1].status != wbc::LevelStatus::QpSlack;
      if (feasible) {
        worst_rows = std::max(worst_rows, rep.tasks[kJl].in_violation);
        CHECK(objectiveAt(rep, 2) >= objectiveAt(rep0, 2) * (1.0 - 1e-9) - 1e-9);
      }
      if (viol0 > 1e-3) {
        ++binding;  // the plain solution breaks the rows: the task moved it
        CHECK(rep.tasks[kJl].in_violation < viol0);
      }
      // Level 0 (dynamics, torque and friction limits) is not disturbed.
      worst_level0 = std::max(worst_level0, std::abs(objectiveAt(rep, 0) - objectiveAt(rep0, 0)) / scale);

      // Priority respected: the level objectives equal a sequential
      // full-variable lexicographic solve of the same rows.
      const Levels L = levelsOf(w1);
      DVec zr;
      std::vector<double> obj;
      REQUIRE(lex.solve(L.tasks, rep.num_variables, zr, &obj));
      REQUIRE(static_cast<int>(obj.size()) == rep.solver.num_levels);
      for (int p = 0; p < rep.solver.num_levels; ++p) {
        CHECK(rep.solver.levels[p].priority == L.priority[p]);
        worst_lex = std::max(worst_lex, std::abs(rep.solver.levels[p].objective - obj[p]) / std::max(scale, obj[p]));
      }
      // Strictness: without the tasks below qcut the levels above do not get worse.
      for (int qcut = 0; qcut < 3; ++qcut) {
        W1::Config c = cfg;
        for (auto& t : c.tasks)
          if (t.priority > qcut) t.priority = -1;
        for (auto& t : c.extra_tasks)
          if (t.priority > qcut) t.priority = -1;
        w1.config() = c;
        REQUIRE(w1.solve(d, q, v, ref).success);
        const auto part = w1.report().solver;
        for (int p = 0; p < part.num_levels; ++p) {
          CHECK(rep.solver.levels[p].priority == part.levels[p].priority);
          const double inc = rep.solver.levels[p].objective - part.levels[p].objective;
          worst_strict = std::max(worst_strict, inc / std::max(scale, part.levels[p].objective));
        }
      }
    }
  }
  MESSAGE("joint-limit task at priority 1: " << binding << "/" << total << " states where it binds; lexicographic "
                                             << worst_lex << ", strictness " << worst_strict << ", own rows "
                                             << worst_rows << ", level 0 change " << worst_level0);
  CHECK(binding >= total / 4);  // the test exercises the task, not only its inactive case
  // Measured (GCC / Clang): lexicographic 5e-6 / 7e-9, strictness 4e-7 /
  // 6e-7: the tolerance of the frozen rows (hierarchy.hpp, widened by
  // feasibility_tolerance |C|_1 |z| when a level finds them empty by
  // round-off) and of level QPs with singular Hessians. The task itself
  // moves priority 2 by O(1) (the "binding" states above).
  CHECK(worst_lex < 2e-5);
  CHECK(worst_strict < 2e-6);
  CHECK(worst_rows < 1e-8);
  CHECK(worst_level0 < 1e-7);
}

TEST_CASE("extra task below a level with no freedom left changes nothing") {
  // Table 3: priority 2 fixes every direction (nc >= 2), so a task at
  // priority 4 meets an empty null space; the solution is the plain WBC's.
  const A1& m = a1();
  static W0 w0(m);
  static W1 w1(m);
  Data<A1> d;
  std::mt19937 rng(12);
  for (int k = 0; k < 3; ++k) {
    const auto stance = stanceSets()[k];
    A1::ConfigVector q;
    A1::TangentVector v;
    randomNearNominal(m, rng, q, v);
    computeAllTerms(m, d, q, v);
    const auto ref = nearbyReference(m, d, stance, rng, 4.0);
    w1.config().extra_tasks[0] = {4, 1.0};
    tighten(w1.extraTask<0>(), q, 0.02);
    REQUIRE(w1.solve(d, q, v, ref).success);
    REQUIRE(w0.solve(d, q, v, ref).success);
    const auto rep = w1.report();
    CHECK(rep.solver.levels[rep.solver.num_levels - 1].priority == 4);
    CHECK((rep.solver.levels[rep.solver.num_levels - 1].status == wbc::LevelStatus::Skipped));
    CHECK((w1.solution().z - w0.solution().z).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("extra task as a hard constraint in the weighted mode: its rows hold") {
  const A1& m = a1();
  static W1 w1(m);
  Data<A1> d;
  std::mt19937 rng(13);
  double worst = 0.0;
  int hard = 0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 3; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v, 0.3, 0.2, 0.1);
      computeAllTerms(m, d, q, v);
      const auto ref = nearbyReference(m, d, stance, rng, 4.0);
      w1.config().mode = wbc::WbcMode::Weighted;
      w1.config().extra_tasks[0] = {0, 1.0};  // with the dynamics and the limits
      tighten(w1.extraTask<0>(), q, 0.05);
      REQUIRE(w1.solve(d, q, v, ref).success);
      const auto rep = w1.report();
      if (rep.solver.levels[0].status != wbc::LevelStatus::QpHard) continue;  // softened: rows may give
      ++hard;
      worst = std::max(worst, rep.tasks[kJl].in_violation);
    }
  }
  MESSAGE("weighted, joint-limit rows hard: " << hard << "/18 solves hard, worst violation " << worst);
  CHECK(hard > 0);
  CHECK(worst < 1e-8);
}

namespace {
// Declares the joint-limit task's bounds (so the solvers are the same
// instantiations as W1's) but writes one inequality row more: the WBC
// refuses it (the row fits the shared storage, so nothing is overrun).
struct Overfull {
  static constexpr const char* kName = "overfull";
  static constexpr int kRowsEq = JL::kRowsEq, kRowsIn = JL::kRowsIn;
  template <class Rows>
  void fill(const wbc::TaskContext<A1>& c, Rows& t) const {
    t.resize(c.n, 0, kRowsIn + 1);
  }
};
static_assert(std::is_same_v<wbc::WholeBodyController<A1, Overfull>::Hierarchy, W1::Hierarchy>);
}  // namespace

TEST_CASE("extra task that writes more rows than it declares: the solve fails, no overrun") {
  const A1& m = a1();
  static wbc::WholeBodyController<A1, Overfull> w(m);
  Data<A1> d;
  const A1::ConfigVector q = nominalQ(m);
  const A1::TangentVector v = A1::TangentVector::Zero();
  computeAllTerms(m, d, q, v);
  std::mt19937 rng(14);
  const auto ref = nearbyReference(m, d, {true, true, true, true}, rng);
  w.config().extra_tasks[0] = {2, 1.0};
  CHECK(!w.solve(d, q, v, ref).success);
  CHECK((w.summary().failure_status == qp::Status::InvalidInput));
  CHECK(w.solution().tau.allFinite());
  const auto rep = w.report();  // safe to ask: no solver ran, nothing stale
  CHECK(!rep.success);
  CHECK(rep.solver.num_levels == 0);
  w.config().extra_tasks[0] = {-1, 1.0};  // off: the rest solves
  CHECK(w.solve(d, q, v, ref).success);
}

TEST_CASE("extra task: no heap allocation in the solve (both modes, every stance set)") {
  const A1& m = a1();
  static W1 w1(m);
  static Data<A1> d;
  std::mt19937 rng(15);
  int solved = 0;
  for (int mode = 0; mode < 2; ++mode) {
    for (const auto& stance : stanceSets()) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      const auto ref0 = nearbyReference(m, d, stance, rng, 4.0);
      w1.config().mode = mode == 0 ? wbc::WbcMode::Hierarchical : wbc::WbcMode::Weighted;
      w1.config().extra_tasks[0] = {1, 1.0};
      tighten(w1.extraTask<0>(), q, 0.02);
      quadctl_test::NoHeapScope scope;
      computeAllTerms(m, d, q, v);
      solved += w1.solve(d, q, v, ref0).success;
      CHECK(scope.allocations() == 0);
    }
  }
  CHECK(solved == 12);
}
