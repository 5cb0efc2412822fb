// Forward check in Simbody: apply the WBC's joint torques and contact forces
// to the A1 built by quadctl_sim::SimbodyRobot and recover the WBC's vdot.
#include <doctest/doctest.h>

// The fixtures (with quadctl/io/urdf.hpp) come before Simbody: urdf.hpp's
// unqualified quoted(std::string) calls are ambiguous with std::quoted once
// <iomanip> (included by Simbody.h) is visible.
#include "wbc_fixtures.hpp"
// (keep this order)
#include "quadctl_sim/simbody_robot.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace wbc_test;

TEST_CASE("Simbody forward dynamics of (tau, lambda) reproduces the WBC accelerations") {
  using Sim = quadctl_sim::SimbodyRobot<A1>;
  const A1& m = a1();
  quadctl_sim::SimbodyRobotOptions opt;
  opt.gravity = false;  // added below as body forces at each CoM, as in tests/dynamics
  opt.contact = false;  // the contact forces are the WBC's lambda
  Sim sim(m, opt);
  SimTK::State s = sim.system.getDefaultState();
  wbc::WholeBodyController<A1> w(m);
  Data<A1> d;
  std::mt19937 rng(7);
  double worst = 0.0;
  int n = 0;
  for (const auto& stance : stanceSets()) {
    for (int trial = 0; trial < 10; ++trial) {
      A1::ConfigVector q;
      A1::TangentVector v;
      randomNearNominal(m, rng, q, v);
      computeAllTerms(m, d, q, v);
      const auto& sol = w.solve(d, q, v, nearbyReference(m, d, stance, rng, trial % 2 ? 1.0 : 20.0));
      REQUIRE(sol.success);
      sim.setState(s, q, v);
      sim.system.realize(s, SimTK::Stage::Dynamics);  // calcAcceleration needs Dynamics
      SimTK::Vector_<SimTK::SpatialVec> F(sim.matter.getNumBodies());
      F.setToZero();
      auto addGravity = [&](const SimTK::MobilizedBody& mb, const Inertia& I) {
        sim.matter.addInStationForce(s, mb.getMobilizedBodyIndex(), Sim::toVec3(I.c), Sim::toVec3(I.m * m.gravity), F);
      };
      addGravity(sim.base, m.base_inertia);
      for (int i = 0; i < A1::nj; ++i) addGravity(sim.joints[i], m.body_inertia[i]);
      for (int l = 0; l < 4; ++l)
        if (stance[l])
          sim.matter.addInStationForce(s, sim.joints[A1::footBody(l)].getMobilizedBodyIndex(),
                                       Sim::toVec3(m.foot_offset[l]), Sim::toVec3(sol.force[l]), F);
      A1::TangentVector gen = A1::TangentVector::Zero();
      gen.tail<12>() = sol.tau;
      const SimTK::Vector tau = Sim::toSimbodyU(gen);
      SimTK::Vector udot;
      SimTK::Vector_<SimTK::SpatialVec> A_GB;
      sim.matter.calcAcceleration(s, tau, F, udot, A_GB);
      const A1::TangentVector a = Sim::fromSimbodyU(udot);
      worst = std::max(worst, (a - sol.vdot).cwiseAbs().maxCoeff() / std::max(1.0, sol.vdot.cwiseAbs().maxCoeff()));
      ++n;
    }
  }
  MESSAGE("Simbody vdot vs WBC vdot over " << n << " states: max rel. difference " << worst);
  CHECK(worst < 1e-9);
}
