// Strict hierarchy (eqs. 48-58) on random task data: agreement with an
// independent sequential lexicographic solve on the full variable, strictness
// (adding lower tasks never changes higher levels), deferred vs plain scheme,
// infeasible hard rows (slacks), the null-space decomposition, and the
// weighted mode's convergence to the hierarchy.
#include <doctest/doctest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cstdio>
#include <random>
#include <vector>

#include "quadctl/wbc/hierarchy.hpp"
#include "quadctl/wbc/null_space.hpp"
#include "quadctl/wbc/weighted.hpp"
#include "lexicographic.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::wbc;

namespace {

constexpr int kNZ = 24, kEq = 12, kIn = 16, kTasks = 12, kLevelEq = 48, kInTot = 48;
using T = Task<kNZ, kEq, kIn>;
using HSolver = HierarchicalSolver<kNZ, kEq, kIn, kTasks, kLevelEq, kInTot>;
using WSolver = WeightedSolver<kNZ, kEq, kIn, kTasks, kLevelEq, kInTot>;
using Vec = BoundedVector<kNZ>;
using Dense = Eigen::MatrixXd;
using DVec = Eigen::VectorXd;

Dense randn(std::mt19937& rng, int r, int c) {
  std::normal_distribution<double> N(0.0, 1.0);
  Dense M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = N(rng);
  return M;
}

using Lexicographic = wbc_test::Lexicographic<T, kNZ + kInTot, 96, 2 * kInTot + 8>;

// A random hierarchy: `levels` levels of 1-2 tasks; optional inequality rows
// (some active at the unconstrained solution, some infeasible on purpose),
// and a full-rank last level (z unique).
struct RandomHierarchy {
  std::vector<T> tasks;
  std::vector<std::vector<const T*>> levels;
  int n = 0;

  void make(std::mt19937& rng, int n_, int nlev, bool ineq, bool infeasible_top) {
    n = n_;
    tasks.clear();
    tasks.reserve(2 * nlev + 2);
    std::uniform_int_distribution<int> rows(1, 4), ntask(1, 2);
    std::uniform_real_distribution<double> wdist(0.2, 1.5);
    for (int p = 0; p < nlev; ++p) {
      const int nt = ntask(rng);
      for (int k = 0; k < nt; ++k) {
        T t;
        t.priority = p;
        t.weight = wdist(rng);
        const int m = rows(rng);
        t.resize(n, m, 0);
        t.A = randn(rng, m, n);
        t.b = randn(rng, m, 1);
        if (ineq && (p == 0 || rng() % 3 == 0)) {
          const int ki = 2 + static_cast<int>(rng() % 5);
          Dense A = t.A, b = t.b;
          t.resize(n, m, ki);
          t.A = A;
          t.b = b;
          t.C = randn(rng, ki, n);
          for (int i = 0; i < ki; ++i) {
            // Mostly tight one- or two-sided bounds around 0, so that some are active.
            const double c = 0.3 * std::normal_distribution<double>(0.0, 1.0)(rng);
            switch (rng() % 3) {
              case 0: t.upper[i] = c; break;
              case 1: t.lower[i] = c; break;
              default: t.lower[i] = c - 0.5; t.upper[i] = c + 0.5; break;
            }
          }
          if (infeasible_top && p == 0 && ki >= 2) {
            t.C.row(1) = t.C.row(0);  // c z <= -1 and c z >= +1
            t.upper[0] = -1.0;
            t.lower[0] = -kInf;
            t.lower[1] = 1.0;
            t.upper[1] = kInf;
          }
        }
        tasks.push_back(t);
      }
    }
    T last;
    last.priority = nlev;
    last.weight = 0.7;
    last.resize(n, n > kEq ? kEq : n, 0);
    // A full-rank last level in two tasks if n > kEq.
    last.A = randn(rng, last.rowsEq(), n);
    last.b = randn(rng, last.rowsEq(), 1);
    tasks.push_back(last);
    if (n > kEq) {
      T last2 = last;
      last2.resize(n, n - kEq, 0);
      last2.A = randn(rng, n - kEq, n);
      last2.b = randn(rng, n - kEq, 1);
      tasks.push_back(last2);
    }
    levels.assign(nlev + 1, {});
    for (const T& t : tasks) levels[t.priority].push_back(&t);
  }
  std::vector<const T*> list() const {
    std::vector<const T*> l;
    for (const T& t : tasks) l.push_back(&t);
    return l;
  }
};

double maxLevelDiff(const HSolver& h, const std::vector<double>& ref) {
  double e = 0.0;
  for (int p = 0; p < h.report().num_levels; ++p)
    e = std::max(e, std::abs(h.report().levels[p].objective - ref[p]) / std::max(1.0, ref[p]));
  return e;
}

}  // namespace

TEST_CASE("null-space decomposition: rank, orthonormal basis, minimum-norm least squares") {
  std::mt19937 rng(3);
  NullSpaceDecomposition<20, 16> dec;
  for (int trial = 0; trial < 50; ++trial) {
    const int m = 1 + static_cast<int>(rng() % 20), r = 1 + static_cast<int>(rng() % 16);
    const int k = 1 + static_cast<int>(rng() % std::min(m, r));
    const Dense B = randn(rng, m, k) * randn(rng, k, r);  // rank k
    const DVec rhs = randn(rng, m, 1);
    dec.compute(B, 1e-9 * B.rowwise().norm().maxCoeff());
    CHECK(dec.rank() == k);
    BoundedMatrix<16, 16> N;
    dec.nullSpaceBasis(N);
    CHECK(N.cols() == r - k);
    if (r > k) {
      CHECK((B * N).norm() < 1e-10 * B.norm());
      CHECK((N.transpose() * N - Dense::Identity(r - k, r - k)).norm() < 1e-12);
    }
    BoundedVector<16> u;
    dec.solve(rhs, u);
    const DVec u_ref = B.completeOrthogonalDecomposition().solve(rhs);  // minimum-norm LS
    CHECK((DVec(u) - u_ref).norm() < 1e-9 * std::max(1.0, u_ref.norm()));
    // Projecting a basis: Z N.
    const Dense Zq = randn(rng, r, r).householderQr().householderQ();
    BoundedMatrix<16, 16> Zin = Zq, Zout;
    dec.projectBasis(Zin, Zout);
    CHECK(Zout.cols() == r - k);
    if (r > k) CHECK((B * Zq.transpose() * Dense(Zout)).norm() < 1e-10 * B.norm());
  }
}

TEST_CASE("hierarchy: equality-only random hierarchies match the lexicographic solve") {
  std::mt19937 rng(11);
  HSolver h;
  Lexicographic lex;
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    RandomHierarchy rh;
    rh.make(rng, 6 + static_cast<int>(rng() % 19), 1 + static_cast<int>(rng() % 4), false, false);
    const auto list = rh.list();
    Vec z;
    REQUIRE(h.solve(list.data(), static_cast<int>(list.size()), rh.n, z));
    DVec zr;
    std::vector<double> obj;
    REQUIRE(lex.solve(rh.levels, rh.n, zr, &obj));
    worst = std::max(worst, (DVec(z) - zr).norm() / std::max(1.0, zr.norm()));
    CHECK(maxLevelDiff(h, obj) < 1e-7);
    CHECK(h.report().qp_solves == 0);  // no inequalities: closed form only
  }
  MESSAGE("equality-only: max |z - z_lex| / |z_lex| = " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("hierarchy: with inequalities (active, infeasible) it matches the lexicographic solve") {
  std::mt19937 rng(5);
  HSolver h, h_plain, h_nomerge;
  h_plain.settings.defer_feasibility = false;
  h_nomerge.settings.merge_levels = false;
  Lexicographic lex;
  double worst = 0.0, worst_plain = 0.0;
  int backtracks = 0, slack_levels = 0, qps = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomHierarchy rh;
    rh.make(rng, 8 + static_cast<int>(rng() % 17), 1 + static_cast<int>(rng() % 4), true, trial % 4 == 0);
    const auto list = rh.list();
    Vec z, zp;
    REQUIRE(h.solve(list.data(), static_cast<int>(list.size()), rh.n, z));
    REQUIRE(h_plain.solve(list.data(), static_cast<int>(list.size()), rh.n, zp));
    Vec zn;
    REQUIRE(h_nomerge.solve(list.data(), static_cast<int>(list.size()), rh.n, zn));
    CHECK((DVec(zn) - DVec(z)).norm() < 1e-7 * std::max(1.0, DVec(z).norm()));
    DVec zr;
    std::vector<double> obj;
    REQUIRE(lex.solve(rh.levels, rh.n, zr, &obj));
    const double e = (DVec(z) - zr).norm() / std::max(1.0, zr.norm());
    worst = std::max(worst, e);
    worst_plain = std::max(worst_plain, (DVec(zp) - zr).norm() / std::max(1.0, zr.norm()));
    CHECK(maxLevelDiff(h, obj) < 1e-7);
    backtracks += h.report().backtracks;
    qps += h.report().qp_solves;
    for (int p = 0; p < h.report().num_levels; ++p) slack_levels += h.report().levels[p].status == LevelStatus::QpSlack;
  }
  MESSAGE("with inequalities: max rel. error deferred " << worst << ", plain " << worst_plain << "; backtracks "
                                                         << backtracks << ", slack levels " << slack_levels
                                                         << ", QPs " << qps);
  CHECK(worst < 1e-6);
  CHECK(worst_plain < 1e-6);
  CHECK(slack_levels > 0);  // the infeasible cases were exercised
  CHECK(backtracks > 0);    // and so was the deferred path's fallback
}

TEST_CASE("hierarchy: strictness, adding lower-priority tasks never changes higher levels") {
  std::mt19937 rng(17);
  HSolver h;
  double worst = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomHierarchy rh;
    rh.make(rng, 8 + static_cast<int>(rng() % 17), 2 + static_cast<int>(rng() % 3), trial % 2 == 0, trial % 6 == 0);
    const auto all = rh.list();
    // Solve with levels 0..q only, then with everything; compare levels <= q.
    const int top = rh.tasks.front().priority;
    (void)top;
    const int qmax = rh.tasks.back().priority;
    for (int q = 0; q < qmax; ++q) {
      std::vector<const T*> part;
      for (const T* t : all)
        if (t->priority <= q) part.push_back(t);
      Vec z1, z2;
      REQUIRE(h.solve(part.data(), static_cast<int>(part.size()), rh.n, z1));
      std::vector<double> o1;
      for (int p = 0; p < h.report().num_levels; ++p) o1.push_back(h.report().levels[p].objective);
      REQUIRE(h.solve(all.data(), static_cast<int>(all.size()), rh.n, z2));
      for (int p = 0; p <= q && p < static_cast<int>(o1.size()); ++p) {
        const double inc = h.report().levels[p].objective - o1[p];
        worst = std::max(worst, inc / std::max(1.0, o1[p]));
        CHECK(inc <= 1e-9 * std::max(1.0, o1[p]));
      }
    }
  }
  MESSAGE("strictness: max relative increase of a higher level's residual = " << worst);
}

TEST_CASE("hierarchy: a level with no free directions is skipped; disabled tasks are ignored") {
  std::mt19937 rng(2);
  const int n = 10;
  T t0, t1, t2;
  t0.priority = 0;
  t0.resize(n, n, 0);
  t0.A = randn(rng, n, n);
  t0.b = randn(rng, n, 1);
  t1.priority = 1;
  t1.resize(n, 3, 0);
  t1.A = randn(rng, 3, n);
  t1.b = randn(rng, 3, 1);
  t2 = t1;
  t2.priority = -1;  // disabled
  const T* list[] = {&t2, &t1, &t0};
  HSolver h;
  Vec z;
  REQUIRE(h.solve(list, 3, n, z));
  CHECK(h.report().num_levels == 2);
  CHECK((h.report().levels[1].status == LevelStatus::Skipped));
  CHECK(h.report().levels[0].rank == n);
  const DVec zr = Dense(t0.A).lu().solve(DVec(t0.b));
  CHECK((DVec(z) - zr).norm() < 1e-10 * zr.norm());
}

TEST_CASE("weighted mode converges to the hierarchy as the level ratio grows (one task per level)") {
  std::mt19937 rng(23);
  const int n = 12;
  // Level 0 hard: 3 equality rows and 4 inequality rows; level 1 one task of
  // 4 rows, level 2 a full-rank task (z unique). With more soft levels the
  // weights span ratio^(2 levels) and the QP's conditioning, not the method,
  // limits how far the ratio can grow.
  std::vector<T> ts(3);
  ts[0].priority = 0;
  ts[0].resize(n, 3, 4);
  ts[0].A = randn(rng, 3, n);
  ts[0].b = randn(rng, 3, 1);
  ts[0].C = randn(rng, 4, n);
  for (int i = 0; i < 4; ++i) ts[0].upper[i] = 0.1;
  ts[1].priority = 1;
  ts[1].resize(n, 4, 0);
  ts[1].A = randn(rng, 4, n);
  ts[1].b = 3.0 * randn(rng, 4, 1);
  ts[2].priority = 2;
  ts[2].resize(n, n, 0);
  ts[2].A = randn(rng, n, n);
  ts[2].b = randn(rng, n, 1);
  const T* list[] = {&ts[0], &ts[1], &ts[2]};
  HSolver h;
  Vec zh;
  REQUIRE(h.solve(list, 3, n, zh));
  WSolver w;
  w.settings.qp.refinement_steps = 3;
  double prev = 1e300;
  for (double ratio : {1.0, 10.0, 100.0, 1000.0}) {
    w.settings.level_ratio = ratio;
    Vec zw;
    REQUIRE(w.solve(list, 3, n, zw));
    const double e = (DVec(zw) - DVec(zh)).norm() / DVec(zh).norm();
    MESSAGE("weighted ratio " << ratio << ": |z_w - z_h| / |z_h| = " << e);
    CHECK(e < prev);
    CHECK(ts[0].inequalityViolation(zw) < 1e-8);  // priority 0 is hard in both
    CHECK(ts[0].equalityResidual(zw) < 1e-8);
    prev = e;
  }
  CHECK(prev < 1e-5);
}
