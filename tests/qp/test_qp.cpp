#include "alloc_counter.hpp"
#include "qp_test_common.hpp"
#include <doctest/doctest.h>
#include "quadctl/qp/qp.hpp"
#include <iostream>
using namespace quadctl::qp;
TEST_CASE("smoke") {
  Solver<4, 2, 6> s;
  Problem<4, 2, 6> p(2, 0, 2);
  p.H.setIdentity(); p.g << -1, -1;
  p.C << 1, 0, 0, 1; p.u << 0.5, 0.25;
  Result<4,2,6> r;
  s.solve(p, r);
  std::cout << toString(r.status) << " x=" << r.x.transpose() << " z=" << r.z.transpose() << " it=" << r.iterations << " pr=" << r.primal_residual << " dr=" << r.dual_residual << "\n";
  s.solve(p, r);
  std::cout << toString(r.status) << " x=" << r.x.transpose() << " z=" << r.z.transpose() << " it=" << r.iterations << " warm=" << r.warm_started << "\n";
}
