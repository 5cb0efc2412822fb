// The WBC on the A1 (Table 3): equations of motion, stance-foot
// accelerations, torque and friction limits (also for impossible
// references), forward dynamics, agreement with the lexicographic
// reference and strictness on random states, the weighted mode, the empty
// null space of priority 3, heap freedom.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include "alloc_counter.hpp"
#include "lexicographic.hpp"
#include "quadctl/dynamics/forward_dynamics.hpp"
#include "wbc_fixtures.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace wbc_test;
using W = wbc::WholeBodyController<A1>;
using wbc::TaskId;

namespace {

struct Physics {
  double eom = 0, contact = 0, tau_excess = 0, pyramid_excess = 0, fz_excess = 0;
  void merge(const Physics& o) {
    eom = std::max(eom, o.eom);
    contact = std::max(contact, o.contact);
    tau_excess = std::max(tau_excess, o.tau_excess);
    pyramid_excess = std::max(pyramid_excess, o.pyramid_excess);
    fz_excess = std::max(fz_excess, o.fz_excess);
  }
};

// Residuals of eq. 29 and eq. 38, and how far tau and lambda are outside their limits.
Physics check(const A1& m, const Data<A1>& d, const W& w) {
  const auto& s = w.solution();
  const auto& cfg = w.config();
  Physics p;
  A1::TangentVector gen = A1::TangentVector::Zero();
  gen.tail<12>() = s.tau;
  for (int l = 0; l < 4; ++l)
    if (s.contacts.stance[l]) gen.noalias() += d.J_foot[l].transpose() * s.force[l];
  p.eom = (d.M * s.vdot + d.h - gen).cwiseAbs().maxCoeff() / std::max(1.0, d.h.cwiseAbs().maxCoeff());
  for (int l = 0; l < 4; ++l) {
    if (!s.contacts.stance[l]) {
      CHECK(s.force[l].isZero());
      continue;
    }
    p.contact = std::max(p.contact, (d.J_foot[l] * s.vdot + d.foot_Jdotv[l]).cwiseAbs().maxCoeff());
    const Vec3& f = s.force[l];
    p.pyramid_excess =
        std::max({p.pyramid_excess, std::abs(f.x()) - cfg.mu * f.z(), std::abs(f.y()) - cfg.mu * f.z()});
    p.fz_excess = std::max({p.fz_excess, cfg.f_min - f.z(), f.z() - cfg.f_max});
  }
  for (int i = 0; i < 12; ++i) p.tau_excess = std::max(p.tau_excess, std::abs(s.tau[i]) - m.tau_max[i]);
  return p;
}

}  // namespace

TEST_CASE("physics: eq. 29, stance feet fixed, limits hold on random A1 states (hierarchical)") {
  const A1& m = a1();
  W w(m);
  Data<A1> d;
  std::mt19937 rng(1);
  Physics worst;
  int qp_ticks = 0, total = 0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 40; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      const auto ref = nearbyReference(m, d, stance, rng);
      const auto& s = w.solve(d, q, v, ref);
      REQUIRE(s.success);
      const Physics p = check(m, d, w);
      worst.merge(p);
      qp_ticks += w.report().solver.qp_solves > 0;
      ++total;
    }
  }
  MESSAGE("hierarchical: eq.29 residual " << worst.eom << ", stance accel " << worst.contact << ", tau excess "
                                         << worst.tau_excess << ", pyramid excess " << worst.pyramid_excess
                                         << "; ticks needing a QP: " << qp_ticks << "/" << total);
  CHECK(worst.eom < 1e-8);
  CHECK(worst.contact < 1e-8);
  CHECK(worst.tau_excess < 1e-8);
  CHECK(worst.pyramid_excess < 1e-8);
  CHECK(worst.fz_excess < 1e-8);
}

TEST_CASE("physics: impossible references -- the tasks lose, the constraints hold") {
  const A1& m = a1();
  W w(m);
  Data<A1> d;
  std::mt19937 rng(2);
  Physics worst;
  double com_residual = 0.0;
  int slack = 0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 15; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      auto ref = nearbyReference(m, d, stance, rng);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      ref.com_acc = Vec3(200.0 * u(rng), 200.0 * u(rng), 300.0 + 100.0 * u(rng));  // ~30 g
      ref.omega_dot = Vec3(500.0 * u(rng), 500.0 * u(rng), 500.0 * u(rng));
      for (auto& f : ref.force) f *= 20.0;                  // far outside the pyramid / f_max
      for (auto& a : ref.foot_acc) a = 500.0 * Vec3(u(rng), u(rng), u(rng));
      const auto& s = w.solve(d, q, v, ref);
      REQUIRE(s.success);
      worst.merge(check(m, d, w));
      com_residual = std::max(com_residual, w.report().tasks[static_cast<int>(TaskId::ComPosition)].eq_residual);
      for (int p = 0; p < w.report().solver.num_levels; ++p)
        slack += w.report().solver.levels[p].status == wbc::LevelStatus::QpSlack;
    }
  }
  MESSAGE("impossible references: eq.29 " << worst.eom << ", stance accel " << worst.contact << ", tau excess "
                                          << worst.tau_excess << ", pyramid excess " << worst.pyramid_excess
                                          << ", fz excess " << worst.fz_excess << "; max CoM task residual "
                                          << com_residual << " m/s^2, slack levels " << slack);
  CHECK(worst.eom < 1e-8);
  CHECK(worst.tau_excess < 1e-8);
  CHECK(worst.pyramid_excess < 1e-8);
  CHECK(worst.fz_excess < 1e-8);
  CHECK(com_residual > 10.0);  // the CoM task did lose
}

TEST_CASE("physics: forward dynamics with tau and lambda recovers vdot") {
  const A1& m = a1();
  W w(m);
  Data<A1> d, d2;
  std::mt19937 rng(3);
  double worst = 0.0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 20; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      const auto& s = w.solve(d, q, v, nearbyReference(m, d, stance, rng));
      REQUIRE(s.success);
      A1::TangentVector tau = A1::TangentVector::Zero();
      tau.tail<12>() = s.tau;
      const std::array<Vec3, 4> f = s.force;
      const auto& a = forwardDynamics(m, d2, q, v, tau, &f);
      worst = std::max(worst, (a - s.vdot).cwiseAbs().maxCoeff() / std::max(1.0, s.vdot.cwiseAbs().maxCoeff()));
    }
  }
  MESSAGE("forwardDynamics(tau, lambda) vs WBC vdot: max rel. difference " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("hierarchy on the A1: matches the lexicographic solve, strict, priority 3 meets an empty null space") {
  using TaskT = W::TaskT;
  using Dims = wbc::WbcDims<A1>;
  static Lexicographic<TaskT, Dims::kNZ + Dims::kInTotalMax, 2 * Dims::kLevelEqMax, 3 * Dims::kInTotalMax> lex;
  const A1& m = a1();
  W w(m);
  Data<A1> d;
  std::mt19937 rng(4);
  double worst = 0.0, worst_strict = 0.0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 10; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      auto ref = nearbyReference(m, d, stance, rng, trial % 2 ? 1.0 : 30.0);  // half of them beyond the limits
      w.config() = W::Config();
      REQUIRE(w.solve(d, q, v, ref).success);
      const auto rep = w.report();
      const BoundedVector<Dims::kNZ> z = w.solution().z;
      int nc = 0;
      for (bool s : stance) nc += s;
      // Table 3 facts (NOTES): priorities 0 and 1 leave 12 directions (only
      // 6 + 3 nc - 3 nc = ... for nc >= 2), priority 2 has rank 12 on them,
      // priority 3 is skipped. (With < 2 feet the free space differs.)
      if (nc >= 2) {
        CHECK(rep.solver.levels[2].free_before == 12);
        CHECK(rep.solver.levels[2].rank == 12);
        CHECK((rep.solver.levels[3].status == wbc::LevelStatus::Skipped));
      }
      // Reference solve on the same tasks. Levels are compared by priority:
      // a task without rows (contact motion in flight) removes its level.
      std::vector<std::vector<const TaskT*>> levels;
      std::vector<int> prio;
      for (int pr = 0; pr < 4; ++pr) {
        std::vector<const TaskT*> lev;
        for (int i = 0; i < wbc::kTaskCount; ++i) {
          const TaskT& t = w.task(static_cast<TaskId>(i));
          if (t.enabled() && t.priority == pr) lev.push_back(&t);
        }
        if (!lev.empty()) {
          levels.push_back(lev);
          prio.push_back(pr);
        }
      }
      DVec zr;
      std::vector<double> obj;
      REQUIRE(lex.solve(levels, rep.num_variables, zr, &obj));
      REQUIRE(static_cast<int>(obj.size()) == rep.solver.num_levels);
      for (int p = 0; p < rep.solver.num_levels; ++p) {
        CHECK(rep.solver.levels[p].priority == prio[p]);
        worst = std::max(worst, std::abs(rep.solver.levels[p].objective - obj[p]) / std::max(1.0, obj[p]));
      }
      if (rep.solver.levels[rep.solver.num_levels - 1].free_after == 0)
        worst = std::max(worst, (DVec(z) - zr).norm() / std::max(1.0, zr.norm()));
      // Strictness: drop the tasks below priority qcut; the levels above must not get worse.
      for (int qcut = 0; qcut < 3; ++qcut) {
        W::Config c = W::Config();
        for (auto& t : c.tasks)
          if (t.priority > qcut) t.priority = -1;
        w.config() = c;
        REQUIRE(w.solve(d, q, v, ref).success);
        const auto& part = w.report().solver;
        for (int p = 0; p < part.num_levels; ++p) {
          const double inc = rep.solver.levels[p].objective - part.levels[p].objective;
          CHECK(rep.solver.levels[p].priority == part.levels[p].priority);
          worst_strict = std::max(worst_strict, inc / std::max(1.0, part.levels[p].objective));
          CHECK(inc <= 1e-9 * std::max(1.0, part.levels[p].objective));
        }
      }
    }
  }
  MESSAGE("A1 hierarchy vs lexicographic reference: max rel. difference " << worst
                                                                          << "; strictness: max rel. increase "
                                                                          << worst_strict);
  CHECK(worst < 1e-6);
}

TEST_CASE("weighted mode on the A1: hard constraints hold, converges to the hierarchy as the ratio grows") {
  const A1& m = a1();
  Data<A1> d;
  std::mt19937 rng(5);
  // Two soft levels: contact motion (1); posture with force regularisation
  // (2), which pins the remaining directions (unique in both modes). With
  // more soft levels the weights span ratio^levels and the QP's conditioning
  // limits the usable ratio (the generic test shows one task per level).
  W::Config c;
  for (auto& t : c.tasks) t.priority = -1;
  c.task(TaskId::DynamicConsistency).priority = 0;
  c.task(TaskId::TorqueLimits).priority = 0;
  c.task(TaskId::ContactForceLimits).priority = 0;
  c.task(TaskId::ContactMotion).priority = 1;
  c.task(TaskId::Posture) = {2, 1.0};
  c.task(TaskId::ContactForceRegularisation) = {2, 0.15};
  c.q_nominal = nominalJoints();
  W wh(m, c), ww(m, c);
  ww.config().mode = wbc::WbcMode::Weighted;
  std::array<double, 4> err{};
  const std::array<double, 4> ratios{1.0, 10.0, 100.0, 1000.0};
  Physics worst;
  for (int trial = 0; trial < 10; ++trial) {
    A1::ConfigVector q;
    A1::TangentVector v;
    randomNearNominal(m, rng, q, v);
    computeAllTerms(m, d, q, v);
    const auto ref = nearbyReference(m, d, stanceSets()[trial % 3], rng);  // 4 feet and trot pairs
    REQUIRE(wh.solve(d, q, v, ref).success);
    for (int k = 0; k < 4; ++k) {
      ww.config().weighted_level_ratio = ratios[k];
      REQUIRE(ww.solve(d, q, v, ref).success);
      Physics p = check(m, d, ww);
      p.contact = 0.0;  // contact motion is soft in the weighted mode
      worst.merge(p);
      err[k] = std::max(err[k], (DVec(ww.solution().z) - DVec(wh.solution().z)).norm() /
                                    DVec(wh.solution().z).norm());
    }
  }
  for (int k = 0; k < 4; ++k) MESSAGE("weighted, level ratio " << ratios[k] << ": max rel. |z_w - z_h| = " << err[k]);
  for (int k = 1; k < 4; ++k) CHECK(err[k] < err[k - 1]);
  CHECK(err[3] < 1e-3);
  CHECK(worst.eom < 1e-8);
  CHECK(worst.tau_excess < 1e-8);
  CHECK(worst.pyramid_excess < 1e-8);
}

TEST_CASE("the WBC solve is heap-free (hierarchical and weighted, 4, 2, 1 and 0 feet, QPs and slacks)") {
  const A1& m = a1();
  W w(m);
  Data<A1> d;
  std::mt19937 rng(6);
  A1::ConfigVector q;
  A1::TangentVector v;
  randomNearNominal(m, rng, q, v);
  computeAllTerms(m, d, q, v);  // the references are built from these terms
  // Three kinds of tick: (0) a nearby reference (closed form, no QP);
  // (1) 20 times the offsets and forces (outside the pyramid and f_max: level
  // QPs); (2) the same with the force tracking moved to priority 0, where
  // it pulls against the pyramid: the slacks of eq. 48 (QpSlack; weighted:
  // its hard rows are infeasible, the softened QP).
  for (int mode = 0; mode < 2; ++mode) {
    int qp_solves[3] = {0, 0, 0}, slack_levels[3] = {0, 0, 0};
    for (int kind = 0; kind < 3; ++kind) {
      w.config() = wbc::WbcConfig<12>();
      w.config().mode = mode ? wbc::WbcMode::Weighted : wbc::WbcMode::Hierarchical;
      if (kind == 2) w.config().task(TaskId::ContactForceRegularisation).priority = 0;
      for (const auto& stance : stanceSets()) {
        CAPTURE(mode);
        CAPTURE(kind);
        auto ref = nearbyReference(m, d, stance, rng, kind > 0 ? 20.0 : 1.0);
        if (kind > 0)
          for (auto& f : ref.force) f *= 20.0;
        quadctl_test::NoHeapScope scope;
        computeAllTerms(m, d, q, v);
        const bool ok = w.solve(d, q, v, ref).success;
        const long n = scope.allocations();
        CHECK(ok);
        CHECK(n == 0);
        const auto rep = w.report();  // outside the scope: report() is not part of the tick
        qp_solves[kind] += rep.solver.qp_solves;
        for (int p = 0; p < rep.solver.num_levels; ++p)
          slack_levels[kind] += rep.solver.levels[p].status == wbc::LevelStatus::QpSlack;
      }
    }
    // What the scope covered, per kind (the weighted mode always solves one QP).
    CAPTURE(mode);
    if (mode == 0) CHECK(qp_solves[0] == 0);
    CHECK(qp_solves[1] > 0);
    CHECK(slack_levels[1] == 0);
    CHECK(slack_levels[2] > 0);
  }
}

TEST_CASE("CoM and orientation gains act on the heading axes: unequal gains behave the same at yaw 0 and pi/2") {
  // The same rolled, shifted stance seen at two headings: with the gains on
  // world axes the roll error would meet ori_kp.x at yaw 0 and ori_kp.y at
  // yaw pi/2 (and the lateral CoM error com_kp.y, then com_kp.x).
  constexpr double kPi = 3.14159265358979323846;
  const A1& m = a1();
  W w(m);
  w.config().gains.ori_kp = Vec3(150.0, 15.0, 60.0);
  w.config().gains.ori_kd = Vec3(25.0, 5.0, 15.0);
  w.config().gains.com_kp = Vec3(10.0, 80.0, 100.0);
  w.config().gains.com_kd = Vec3(3.0, 18.0, 20.0);
  Data<A1> d;
  const std::array<bool, 4> all{true, true, true, true};
  struct Seen {
    A1::JointVector qdd;
    Vec3 wdot_heading, acc_heading, b_ori_heading, b_com_heading;
  };
  auto solveAt = [&](double yaw) {
    const Mat3 Rh = rotZ(yaw);
    A1::ConfigVector q = nominalQ(m);
    setBaseQuaternion<A1>(q, Quat(Rh * rotX(0.06) * rotY(-0.02)));
    A1::TangentVector v = A1::TangentVector::Zero();
    v.segment<3>(0) = Rh * Vec3(0.05, -0.1, 0.0);
    v.segment<3>(3) = Rh * Vec3(0.3, -0.2, 0.1);
    computeAllTerms(m, d, q, v);
    wbc::WbcReference<4> ref;
    ref.stance = all;
    ref.com_pos = d.com + Rh * Vec3(0.01, 0.02, 0.0);
    ref.R = Rh;
    for (int l = 0; l < 4; ++l) {
      ref.foot_pos[l] = d.foot_pos[l];
      ref.force[l] = Vec3(0.0, 0.0, m.totalMass() * 9.81 / 4);
    }
    const auto& s = w.solve(d, q, v, ref);
    REQUIRE(s.success);
    Seen r;
    r.qdd = s.vdot.tail<12>();
    r.acc_heading = Rh.transpose() * s.vdot.head<3>();
    r.wdot_heading = Rh.transpose() * s.vdot.segment<3>(3);
    r.b_ori_heading = Rh.transpose() * w.task(TaskId::BaseOrientation).b;
    r.b_com_heading = Rh.transpose() * (w.task(TaskId::ComPosition).b + d.com_Jdotv);
    return r;
  };
  const Seen a = solveAt(0.0), b = solveAt(0.5 * kPi), c = solveAt(-2.5);
  for (const Seen* o : {&b, &c}) {
    CHECK((o->b_ori_heading - a.b_ori_heading).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((o->b_com_heading - a.b_com_heading).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((o->qdd - a.qdd).cwiseAbs().maxCoeff() < 1e-7);
    CHECK((o->wdot_heading - a.wdot_heading).cwiseAbs().maxCoeff() < 1e-7);
    CHECK((o->acc_heading - a.acc_heading).cwiseAbs().maxCoeff() < 1e-7);
  }
  // The gains matter here (the check is not vacuous): equal gains give another answer.
  w.config().gains = wbc::WbcGains();
  const Seen e = solveAt(0.0);
  CHECK((e.b_ori_heading - a.b_ori_heading).cwiseAbs().maxCoeff() > 1.0);
  CHECK((e.wdot_heading - a.wdot_heading).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("reset(cfg) in place gives the solves of a freshly constructed WBC") {
  const A1& m = a1();
  static W fresh(m), used(m);  // static: each is hundreds of KB
  Data<A1> d;
  std::mt19937 rng(9);
  A1::ConfigVector q;
  A1::TangentVector v;
  // Use one: the other mode, other gains, solves with QPs (warm starts, solver state).
  used.config().mode = wbc::WbcMode::Weighted;
  used.config().gains.com_kp = Vec3(1.0, 2.0, 3.0);
  for (int k = 0; k < 5; ++k) {
    randomNearNominal(m, rng, q, v);
    computeAllTerms(m, d, q, v);
    auto ref = nearbyReference(m, d, stanceSets()[k % 3], rng, 20.0);
    for (auto& f : ref.force) f *= 20.0;
    used.solve(d, q, v, ref);
  }
  used.reset(wbc::WbcConfig<12>());
  CHECK(used.hierarchy() != nullptr);
  CHECK_FALSE(used.solution().success);
  for (int k = 0; k < 6; ++k) {
    randomNearNominal(m, rng, q, v);
    computeAllTerms(m, d, q, v);
    auto ref = nearbyReference(m, d, stanceSets()[k % 6], rng, k % 2 ? 20.0 : 1.0);
    if (k % 2)
      for (auto& f : ref.force) f *= 20.0;
    const auto& a = fresh.solve(d, q, v, ref);
    const auto& b = used.solve(d, q, v, ref);
    REQUIRE(a.success == b.success);
    CHECK((a.z - b.z).cwiseAbs().maxCoeff() == 0.0);  // bit for bit: the same state
    CHECK(fresh.summary().qp_solves == used.summary().qp_solves);
  }
}
