// quadctl's rigid-body algorithms against Simbody's on the same robot:
// M(q), h(q, v), inverse dynamics, foot Jacobians and Jdot v, to 1e-9.
#include <doctest/doctest.h>
#include "quadctl/dynamics/dynamics.hpp"
#include "quadctl/io/urdf.hpp"
#include "quadctl_sim/simbody_robot.hpp"
#include "test_models.hpp"

using namespace quadctl;
using namespace quadctl_test;

namespace {

template <class ModelT>
void compareWithSimbody(const ModelT& model, unsigned seed, int trials = 50) {
  using Cfg = typename ModelT::ConfigVector;
  using Tan = typename ModelT::TangentVector;
  quadctl_sim::SimbodyRobotOptions opt;
  opt.gravity = false;  // gravity enters as applied body forces below
  opt.contact = false;
  quadctl_sim::SimbodyRobot<ModelT> sim(model, opt);
  using Sim = quadctl_sim::SimbodyRobot<ModelT>;
  SimTK::State s = sim.system.getDefaultState();
  std::mt19937 rng(seed);
  Data<ModelT> d;
  double err_M = 0, err_h = 0, err_id = 0, err_J = 0, err_Jd = 0;
  for (int t = 0; t < trials; ++t) {
    const Cfg q = randomConfiguration<ModelT>(rng);
    const Tan v = randomTangent<ModelT>(rng);
    const Tan a = randomTangent<ModelT>(rng);
    sim.setState(s, q, v);
    sim.system.realize(s, SimTK::Stage::Velocity);
    // Round trip of the state maps.
    Cfg q2;
    Tan v2;
    sim.getState(s, q2, v2);
    CHECK((difference(model, q, q2)).norm() < 1e-12);
    CHECK((v2 - v).norm() < 1e-12);

    // Mass matrix.
    SimTK::Matrix Ms;
    sim.matter.calcM(s, Ms);
    typename ModelT::MassMatrix Mq = crba(model, d, q);
    for (int i = 0; i < ModelT::nv; ++i)
      for (int j = 0; j < ModelT::nv; ++j)
        err_M = std::max(err_M, std::abs(Mq(i, j) - Ms(Sim::simbodyU(i), Sim::simbodyU(j))));

    // Gravity as applied body forces at each body's CoM (Simbody applies body
    // forces at the body origin, expressed in Ground).
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(sim.matter.getNumBodies());
    bodyForces.setToZero();
    auto addGravity = [&](const SimTK::MobilizedBody& mb, const Inertia& I) {
      const SimTK::Vec3 fg = Sim::toVec3(I.m * model.gravity);
      const SimTK::Vec3 r = mb.getBodyRotation(s) * Sim::toVec3(I.c);
      bodyForces[mb.getMobilizedBodyIndex()] += SimTK::SpatialVec(r % fg, fg);
    };
    addGravity(sim.base, model.base_inertia);
    for (int i = 0; i < ModelT::nj; ++i) addGravity(sim.joints[i], model.body_inertia[i]);
    const SimTK::Vector noMobility(ModelT::nv, 0.0);

    // h(q, v): inverse dynamics at udot = 0.
    SimTK::Vector res;
    sim.matter.calcResidualForceIgnoringConstraints(s, noMobility, bodyForces, SimTK::Vector(ModelT::nv, 0.0), res);
    const Tan h = nonLinearEffects(model, d, q, v);
    err_h = std::max(err_h, (Sim::template fromSimbodyU<SimTK::Vector>(res) - h).cwiseAbs().maxCoeff());

    // Full inverse dynamics.
    sim.matter.calcResidualForceIgnoringConstraints(s, noMobility, bodyForces, Sim::toSimbodyU(a), res);
    const Tan tau = rnea(model, d, q, v, a);
    err_id = std::max(err_id, (Sim::template fromSimbodyU<SimTK::Vector>(res) - tau).cwiseAbs().maxCoeff());

    // Foot Jacobians and Jdot v.
    forwardKinematics(model, d, q, v);
    computeFootJacobians(model, d);
    computeFootJdotV(model, d, v);
    for (int l = 0; l < ModelT::kLegs; ++l) {
      const auto& mb = sim.joints[ModelT::footBody(l)];
      SimTK::RowVector_<SimTK::Vec3> JS;
      sim.matter.calcStationJacobian(s, mb.getMobilizedBodyIndex(), Sim::toVec3(model.foot_offset[l]), JS);
      for (int i = 0; i < ModelT::nv; ++i)
        err_J = std::max(err_J, (Sim::toEigen(JS[Sim::simbodyU(i)]) - d.J_foot[l].col(i)).cwiseAbs().maxCoeff());
      const SimTK::Vec3 jd = sim.matter.calcBiasForStationJacobian(s, mb.getMobilizedBodyIndex(),
                                                                    Sim::toVec3(model.foot_offset[l]));
      err_Jd = std::max(err_Jd, (Sim::toEigen(jd) - d.foot_Jdotv[l]).cwiseAbs().maxCoeff());
      // Foot position too.
      CHECK((Sim::toEigen(mb.findStationLocationInGround(s, Sim::toVec3(model.foot_offset[l]))) - d.foot_pos[l]).norm() < 1e-12);
    }
  }
  MESSAGE("max |error| vs Simbody: M " << err_M << ", h " << err_h << ", RNEA " << err_id << ", J " << err_J
                                       << ", Jdot v " << err_Jd);
  CHECK(err_M < 1e-9);
  CHECK(err_h < 1e-9);
  CHECK(err_id < 1e-9);
  CHECK(err_J < 1e-9);
  CHECK(err_Jd < 1e-9);
}

}  // namespace

TEST_CASE("synthetic quadruped with general joint axes matches Simbody") {
  compareWithSimbody(makeRandomLeggedModel<4, 3>(101), 102);
}
TEST_CASE("synthetic hexapod matches Simbody") {
  compareWithSimbody(makeRandomLeggedModel<6, 3>(103), 104);
}
TEST_CASE("the project's A1 (loaded from URDF) matches Simbody on 50 random states") {
  const auto a1 = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf");
  compareWithSimbody(a1.model, 105);
}
