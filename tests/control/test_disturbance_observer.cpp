// Base-wrench disturbance observer (control/disturbance_observer.hpp) on an
// exact momentum integrator h+ = h + (u + d) dt: first-order convergence
// with time constant 1/K, limits without wind-up, off and non-finite cases.
// The planner's use of the estimate: tests/planner/test_contact_force.cpp.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "quadctl/control/disturbance_observer.hpp"

using namespace quadctl;
using namespace quadctl::control;
using Vec6 = DisturbanceObserver::Vec6;

namespace {
constexpr double kDt = 0.002;
}

TEST_CASE("disturbance observer: converges to a constant disturbance with time constant 1/K") {
  DisturbanceObserverConfig c;
  c.bandwidth = 25.0;
  DisturbanceObserver ob;
  Vec6 d;
  d << 5.0, -8.0, 12.0, 1.0, -2.0, 0.5;
  Vec6 u;
  u << 1.0, 2.0, -130.0, 0.3, 0.0, -0.1;  // the modelled wrench, varying below
  Vec6 h = Vec6::Constant(0.7);
  ob.update(c, h, u, kDt);  // first call: starts, estimate zero
  CHECK(ob.estimate().isZero());
  const int tau_ticks = static_cast<int>(std::round(1.0 / (c.bandwidth * kDt)));  // 20 ticks
  for (int k = 1; k <= 10 * tau_ticks; ++k) {
    u[0] = std::sin(0.05 * k);  // the observer must not mistake the modelled part for d
    h += (u + d) * kDt;
    const Vec6& r = ob.update(c, h, u, kDt);
    if (k == tau_ticks) {
      // First-order discrete response after one time constant: 1 - (1 - K dt)^n ~ 1 - 1/e.
      const double expect = 1.0 - std::pow(1.0 - c.bandwidth * kDt, tau_ticks);
      for (int i = 0; i < 6; ++i) CHECK(r[i] == doctest::Approx(expect * d[i]).epsilon(0.05));
    }
  }
  CHECK((ob.estimate() - d).norm() < 1e-3 * d.norm());
}

TEST_CASE("disturbance observer: limits hold without wind-up; off and non-finite inputs give zero") {
  DisturbanceObserverConfig c;
  c.bandwidth = 25.0;
  c.max_force = Vec3(10.0, 10.0, 10.0);
  c.max_torque = Vec3(2.0, 2.0, 2.0);
  DisturbanceObserver ob;
  Vec6 h = Vec6::Zero(), u = Vec6::Zero();
  Vec6 d;
  d << 100.0, 0, 0, 0, 0, -50.0;
  ob.update(c, h, u, kDt);
  for (int k = 0; k < 500; ++k) {
    h += (u + d) * kDt;
    ob.update(c, h, u, kDt);
  }
  CHECK(ob.estimate()[0] == doctest::Approx(10.0));
  CHECK(ob.estimate()[5] == doctest::Approx(-2.0));
  // The disturbance goes away: the estimate follows within a few time constants, not after
  // unwinding a second of saturated integration.
  d.setZero();
  for (int k = 0; k < 5 * 20; ++k) {
    h += (u + d) * kDt;
    ob.update(c, h, u, kDt);
  }
  CHECK(ob.estimate().norm() < 0.1);
  // Off.
  c.bandwidth = 0.0;
  CHECK(ob.update(c, h, u, kDt).isZero());
  CHECK_FALSE(ob.started());
  // Non-finite momentum: estimate zero, restarts on the next finite one.
  c.bandwidth = 25.0;
  ob.update(c, h, u, kDt);
  Vec6 bad = h;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK(ob.update(c, bad, u, kDt).isZero());
  CHECK_FALSE(ob.started());
  CHECK(ob.update(c, h, u, kDt).allFinite());
}
