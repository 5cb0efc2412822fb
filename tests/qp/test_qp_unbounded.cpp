// Unbounded QPs: a flat descent direction that no constraint blocks is
// reported as Unbounded with a certificate ray, not as Optimal at x = 1e10.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "quadctl/qp/qp.hpp"

using namespace quadctl::qp;

namespace {
using S2 = Solver<2, 2, 3>;

// min 1/2 x1^2 - x2 (flat, descending in x2).
S2::ProblemType flatDescent() {
  S2::ProblemType p(2, 0, 0);
  p.H(0, 0) = 1.0;
  p.g << 0.0, -1.0;
  return p;
}

Status solve(const S2::ProblemType& p, S2::ResultType& r) {
  S2 s;
  return s.solve(p, r);
}
}  // namespace

TEST_CASE("qp: unbounded problems get their own status and a ray") {
  S2::ResultType r;
  SUBCASE("no constraints") {
    CHECK((solve(flatDescent(), r) == Status::Unbounded));
    REQUIRE(r.ray.size() == 2);
    CHECK(r.ray[0] == doctest::Approx(0.0).epsilon(1e-9).scale(1.0));
    CHECK(r.ray[1] == doctest::Approx(1.0));
    CHECK(std::string(toString(Status::Unbounded)) == "Unbounded");
  }
  SUBCASE("a lower bound on x2 does not block the ray") {
    S2::ProblemType p = flatDescent();
    p.resize(2, 0, 1);
    p.H(0, 0) = 1.0;
    p.g << 0.0, -1.0;
    p.C << 0.0, 1.0;
    p.l << 0.0;
    CHECK((solve(p, r) == Status::Unbounded));
  }
  SUBCASE("an LP unbounded along a constraint: min -x2 s.t. x1 + x2 <= 1") {
    S2::ProblemType p(2, 0, 1);
    p.g << 0.0, -1.0;
    p.C << 1.0, 1.0;
    p.u << 1.0;
    CHECK((solve(p, r) == Status::Unbounded));
    REQUIRE(r.ray.size() == 2);
    CHECK(r.ray[0] + r.ray[1] == doctest::Approx(0.0).scale(1.0));  // along the active row
    CHECK(r.ray[1] > 0.0);
  }
}

TEST_CASE("qp: singular but bounded problems stay Optimal") {
  S2::ResultType r;
  SUBCASE("an upper bound stops the descent") {
    S2::ProblemType p(2, 0, 1);
    p.H(0, 0) = 1.0;
    p.g << 0.0, -1.0;
    p.C << 0.0, 1.0;
    p.u << 5.0;
    CHECK((solve(p, r) == Status::Optimal));
    CHECK(r.x[1] == doctest::Approx(5.0));
    CHECK(r.ray.size() == 0);
    CHECK(r.dual_residual < 1e-9);
  }
  SUBCASE("flat direction without descent") {
    S2::ProblemType p(2, 0, 0);
    p.H(0, 0) = 1.0;
    p.g << -1.0, 0.0;
    CHECK((solve(p, r) == Status::Optimal));
    CHECK(r.x[0] == doctest::Approx(1.0));
  }
  SUBCASE("an equality pins the flat coordinate") {
    S2::ProblemType p(2, 1, 0);
    p.H(0, 0) = 1.0;
    p.g << 0.0, -1.0;
    p.A << 0.0, 1.0;
    p.b << 2.0;
    CHECK((solve(p, r) == Status::Optimal));
    CHECK(r.x[1] == doctest::Approx(2.0));
  }
  SUBCASE("a bounded LP (box)") {
    S2::ProblemType p(2, 0, 2);
    p.g << 1.0, -1.0;
    p.C << 1.0, 0.0, 0.0, 1.0;
    p.l << -1.0, -1.0;
    p.u << 1.0, 1.0;
    CHECK((solve(p, r) == Status::Optimal));
    CHECK(r.x[0] == doctest::Approx(-1.0));
    CHECK(r.x[1] == doctest::Approx(1.0));
  }
  SUBCASE("positive definite but badly scaled: slow refinement is not unboundedness") {
    S2::ProblemType p(2, 0, 0);
    p.H(0, 0) = 1.0;
    p.H(1, 1) = 1e-8;
    p.g << 0.0, -1e-8;
    CHECK((solve(p, r) == Status::Optimal));
    CHECK(r.x[1] == doctest::Approx(1.0).epsilon(1e-3));
  }
}

TEST_CASE("qp: solution and info are separate parts of the result") {
  S2::ResultType r;
  S2::ProblemType p(2, 0, 1);
  p.H.setIdentity();
  p.g << -1.0, -1.0;
  p.C << 1.0, 0.0;
  p.u << 0.5;
  REQUIRE((solve(p, r) == Status::Optimal));
  const Info info = r.info();  // what diagnostics keep, without x, y, z
  const Solution<2, 2, 3>& sol = r.solution();
  CHECK((info.status == Status::Optimal));
  CHECK(info.num_active == 1);
  CHECK(sol.x[0] == doctest::Approx(0.5));
  CHECK(sol.active[0] == 1);
  static_assert(sizeof(Info) < 64, "Info is the cheap part to copy");
}
