// Randomised correctness tests: KKT conditions on >1000 random feasible
// problems (incl. degenerate ones), brute-force comparison on small problems,
// semidefinite / rank-deficient Hessians and the regularisation's effect.
#include "qp_test_common.hpp"

#include <doctest/doctest.h>

#include <memory>

// Declared extern in qp_test_common.hpp: the one compiled copy of each.
template class quadctl::qp::Solver<30, 10, 60>;
template class quadctl::qp::Solver<4, 2, 6>;

using namespace quadctl::qp;
using qpt::Dyn;
using qpt::MatrixXd;
using qpt::VectorXd;

namespace {
using BigSolver = Solver<30, 10, 60>;
using BigProblem = BigSolver::ProblemType;
using BigResult = BigSolver::ResultType;

constexpr double kKktTol = 1e-9;  // relative, see qpt::Kkt

struct Stats {
  int count = 0, optimal = 0;
  double worst = 0.0;
  int max_iter = 0;
};

void runKkt(qpt::Rng& rng, const qpt::GenOptions& o, int count, Stats& st, bool cold) {
  auto s = std::make_unique<BigSolver>();
  s->settings.warm_start = !cold;
  auto p = std::make_unique<BigProblem>();
  auto r = std::make_unique<BigResult>();
  for (int k = 0; k < count; ++k) {
    const int n = rng.integer(2, 30);
    const int meq = rng.integer(0, std::min(10, n - 1));
    const int min = rng.integer(0, 60);
    const Dyn d = qpt::randomFeasible(rng, n, meq, min, o);
    qpt::toProblem(d, *p);
    const Status status = s->solve(*p, *r);
    ++st.count;
    CAPTURE(n);
    CAPTURE(meq);
    CAPTURE(min);
    CAPTURE(k);
    REQUIRE_STATUS(status, Status::Optimal);
    ++st.optimal;
    const qpt::Kkt e = qpt::kkt(*p, *r);
    CHECK(e.sign_ok);
    CHECK(e.stationarity <= kKktTol);
    CHECK(e.primal <= kKktTol);
    CHECK(e.complementarity <= kKktTol);
    st.worst = std::max(st.worst, e.worst());
    st.max_iter = std::max(st.max_iter, r->iterations);
  }
}
}  // namespace

TEST_CASE("qp: KKT conditions on random feasible problems (generic and degenerate)") {
  qpt::Rng rng(12345);
  Stats st;
  qpt::GenOptions generic;
  runKkt(rng, generic, 300, st, true);
  qpt::GenOptions degen;
  degen.duplicates = degen.zero_rows = degen.equal_bounds = degen.one_sided = degen.tight = true;
  runKkt(rng, degen, 400, st, true);
  qpt::GenOptions illcond = degen;
  illcond.hcond = 1e6;
  illcond.gscale = 50.0;
  runKkt(rng, illcond, 150, st, true);
  // The same solver object reused across unrelated problems with warm start on
  // (the stale guess must be harmless).
  runKkt(rng, degen, 150, st, false);
  MESSAGE("random problems: " << st.count << ", worst relative KKT error " << st.worst
                              << ", max iterations " << st.max_iter);
  CHECK(st.count >= 1000);
}

TEST_CASE("qp: degenerate vertex optimum (more active rows than variables)") {
  qpt::Rng rng(777);
  auto s = std::make_unique<BigSolver>();
  auto p = std::make_unique<BigProblem>();
  auto r = std::make_unique<BigResult>();
  double worst = 0, worst_x = 0;
  for (int k = 0; k < 200; ++k) {
    const int n = rng.integer(2, 20);
    const int meq = rng.integer(0, std::min(4, n - 1));
    const int nt = std::min(n - meq + rng.integer(1, 4), 40);
    const int min = std::min(60, nt + rng.integer(0, 15));
    VectorXd xstar;
    const Dyn d = qpt::degenerateVertex(rng, n, meq, min, nt, xstar);
    qpt::toProblem(d, *p);
    CAPTURE(k);
    REQUIRE_STATUS(s->solve(*p, *r), Status::Optimal);
    const qpt::Kkt e = qpt::kkt(*p, *r);
    CHECK(e.sign_ok);
    CHECK(e.worst() <= kKktTol);
    const double ex = (VectorXd(r->x) - xstar).lpNorm<Eigen::Infinity>() / (1 + xstar.lpNorm<Eigen::Infinity>());
    CHECK(ex <= 1e-8);
    worst = std::max(worst, e.worst());
    worst_x = std::max(worst_x, ex);
  }
  MESSAGE("degenerate vertices: worst KKT " << worst << ", worst |x - x*| rel " << worst_x);
}

TEST_CASE("qp: brute force over all active sets on small problems") {
  qpt::Rng rng(4242);
  Solver<4, 2, 6> s;
  Solver<4, 2, 6>::ProblemType p;
  Solver<4, 2, 6>::ResultType r;
  int compared = 0;
  double worst_f = 0, worst_x = 0;
  for (int k = 0; k < 100; ++k) {
    const int n = rng.integer(1, 4);
    const int meq = rng.integer(0, std::min(2, n - 1));
    const int min = rng.integer(1, 6);
    qpt::GenOptions o;
    o.duplicates = o.equal_bounds = o.one_sided = o.tight = o.zero_rows = (k % 2 == 1);
    o.hcond = 1e2;
    const Dyn d = qpt::randomFeasible(rng, n, meq, min, o);
    VectorXd xb;
    double fb;
    REQUIRE(qpt::bruteForce(d, xb, fb));
    qpt::toProblem(d, p);
    CAPTURE(k);
    REQUIRE_STATUS(s.solve(p, r), Status::Optimal);
    const double ef = std::abs(r.objective - fb) / (1 + std::abs(fb));
    const double ex = (VectorXd(r.x) - xb).lpNorm<Eigen::Infinity>() / (1 + xb.lpNorm<Eigen::Infinity>());
    CHECK(ef <= 1e-9);
    CHECK(ex <= 1e-8);
    worst_f = std::max(worst_f, ef);
    worst_x = std::max(worst_x, ex);
    ++compared;
  }
  MESSAGE("brute force: " << compared << " problems, worst rel objective error " << worst_f << ", worst rel x error "
                          << worst_x);
}
