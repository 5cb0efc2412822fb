// Rigid-body algorithms against finite differences and identities, on
// synthetic robots with general joint axes (independent of the URDF loader).
#include <doctest/doctest.h>
#include <Eigen/Eigenvalues>
#include "alloc_counter.hpp"
#include "quadctl/dynamics/dynamics.hpp"
#include "test_models.hpp"

using namespace quadctl;
using namespace quadctl_test;

namespace {

template <class ModelT>
void checkAgainstFiniteDifferences(const ModelT& model, unsigned seed) {
  using Cfg = typename ModelT::ConfigVector;
  using Tan = typename ModelT::TangentVector;
  std::mt19937 rng(seed);
  Data<ModelT> d, dp, dm;
  for (int trial = 0; trial < 20; ++trial) {
    const Cfg q = randomConfiguration<ModelT>(rng);
    const Tan v = randomTangent<ModelT>(rng);
    forwardKinematics(model, d, q, v);
    computeFootJacobians(model, d);
    computeFootJdotV(model, d, v);
    comJacobian(model, d);
    comJdotV(model, d, v);
    centerOfMassVelocity(model, d);
    const double h = 1e-6;
    // Jacobians against differenced forward kinematics (central differences).
    for (int i = 0; i < ModelT::nv; ++i) {
      const Tan e = Tan::Unit(i);
      forwardKinematics(model, dp, integrate(model, q, e, h));
      forwardKinematics(model, dm, integrate(model, q, e, -h));
      for (int l = 0; l < ModelT::kLegs; ++l) {
        const Vec3 fd = (dp.foot_pos[l] - dm.foot_pos[l]) / (2 * h);
        CHECK((fd - d.J_foot[l].col(i)).norm() < 1e-7);
      }
      const Vec3 fdc = (centerOfMass(model, dp) - centerOfMass(model, dm)) / (2 * h);
      CHECK((fdc - d.J_com.col(i)).norm() < 1e-7);
    }
    // Foot velocity = J v; CoM velocity = J_com v.
    for (int l = 0; l < ModelT::kLegs; ++l) CHECK((d.foot_vel[l] - d.J_foot[l] * v).norm() < 1e-12);
    CHECK((d.com_vel - d.J_com * v).norm() < 1e-12);
    // Jdot v against Jacobians differenced along the motion.
    {
      const Cfg qp = integrate(model, q, v, h), qm = integrate(model, q, v, -h);
      forwardKinematics(model, dp, qp);
      forwardKinematics(model, dm, qm);
      computeFootJacobians(model, dp);
      computeFootJacobians(model, dm);
      for (int l = 0; l < ModelT::kLegs; ++l) {
        const Vec3 fd = (dp.J_foot[l] - dm.J_foot[l]) * v / (2 * h);
        CHECK((fd - d.foot_Jdotv[l]).norm() < 1e-6);
      }
      comJacobian(model, dp);
      comJacobian(model, dm);
      CHECK(((dp.J_com - dm.J_com) * v / (2 * h) - d.com_Jdotv).norm() < 1e-6);
    }
    // Angular Jacobian of each foot body against differenced orientation.
    for (int l = 0; l < ModelT::kLegs; ++l) {
      const int b = ModelT::footBody(l);
      typename ModelT::Jacobian3 Jw;
      forwardKinematics(model, d, q);
      angularJacobian(model, d, b, Jw);
      for (int i = 0; i < ModelT::nv; ++i) {
        const Tan e = Tan::Unit(i);
        forwardKinematics(model, dp, integrate(model, q, e, h));
        forwardKinematics(model, dm, integrate(model, q, e, -h));
        const Vec3 fd = logSO3(dp.oMi[b].R * dm.oMi[b].R.transpose()) / (2 * h);
        CHECK((fd - Jw.col(i)).norm() < 1e-7);
      }
    }
  }
}

template <class ModelT>
void checkDynamicsIdentities(const ModelT& model, unsigned seed) {
  using Cfg = typename ModelT::ConfigVector;
  using Tan = typename ModelT::TangentVector;
  std::mt19937 rng(seed);
  Data<ModelT> d;
  for (int trial = 0; trial < 50; ++trial) {
    const Cfg q = randomConfiguration<ModelT>(rng);
    const Tan v = randomTangent<ModelT>(rng);
    const Tan a = randomTangent<ModelT>(rng);
    const typename ModelT::MassMatrix M = crba(model, d, q);
    // Symmetric positive definite.
    CHECK((M - M.transpose()).norm() < 1e-14);
    Eigen::SelfAdjointEigenSolver<typename ModelT::MassMatrix> es(M);
    CHECK(es.eigenvalues().minCoeff() > 0.0);
    // M against RNEA columns: M e_i = rnea(q, 0, e_i) - g(q).
    const Tan g = gravityTerm(model, d, q);
    for (int i = 0; i < ModelT::nv; ++i) {
      const Tan col = rnea(model, d, q, Tan::Zero(), Tan::Unit(i)) - g;
      CHECK((col - M.col(i)).norm() < 1e-12);
    }
    // rnea = M a + h.
    const Tan h = nonLinearEffects(model, d, q, v);
    CHECK((rnea(model, d, q, v, a) - (M * a + h)).norm() < 1e-11);
    // RNEA(q, v, FD(q, v, tau)) = tau, with foot forces too.
    Tan tau = randomTangent<ModelT>(rng, 10.0);
    std::array<Vec3, ModelT::kLegs> F;
    for (auto& f : F) f = randomVec(rng, 20.0);
    const Tan ddq = forwardDynamics(model, d, q, v, tau, &F);
    computeFootJacobians(model, d);
    Tan rhs = tau;
    for (int l = 0; l < ModelT::kLegs; ++l) rhs += d.J_foot[l].transpose() * F[l];
    CHECK((rnea(model, d, q, v, ddq) - rhs).norm() < 1e-9);
    // Total mass, CoM = mass-weighted body sum, and both read off M:
    // the base linear rows of M are m * J_com.
    forwardKinematics(model, d, q);
    comJacobian(model, d);
    CHECK(d.mass == doctest::Approx(model.totalMass()).epsilon(1e-14));
    CHECK((M.template topRows<3>() / d.mass - d.J_com).norm() < 1e-12);
    Vec3 mc = model.base_inertia.m * d.oMb.act(model.base_inertia.c);
    for (int i = 0; i < ModelT::nj; ++i) mc += model.body_inertia[i].m * d.oMi[i].act(model.body_inertia[i].c);
    CHECK((mc / model.totalMass() - d.com).norm() < 1e-14);
    // Kinetic energy 1/2 v'Mv equals the sum over bodies.
    forwardKinematics(model, d, q, v);
    double ke = 0.5 * (model.base_inertia * d.v_base).dot(d.v_base);
    for (int i = 0; i < ModelT::nj; ++i) ke += 0.5 * (model.body_inertia[i] * d.v[i]).dot(d.v[i]);
    CHECK(0.5 * v.dot(M * v) == doctest::Approx(ke).epsilon(1e-12));
    // Power balance: d/dt KE = v'(tau - g) for free motion under tau.
    // Checked by finite differences of KE along the forward-dynamics motion.
    const double dt = 1e-6;
    const Tan ddq0 = forwardDynamics(model, d, q, v, tau);
    const Cfg q1 = integrate(model, q, v, dt), q0 = integrate(model, q, v, -dt);
    const Tan v1 = v + ddq0 * dt, v0 = v - ddq0 * dt;
    const double k1 = 0.5 * v1.dot(crba(model, d, q1) * v1), k0 = 0.5 * v0.dot(crba(model, d, q0) * v0);
    const Tan gq = gravityTerm(model, d, q);
    CHECK((k1 - k0) / (2 * dt) == doctest::Approx(v.dot(tau - gq)).epsilon(1e-5));
  }
}

}  // namespace

TEST_CASE("quadruped: Jacobians, Jdot v and CoM Jacobian against finite differences") {
  checkAgainstFiniteDifferences(makeRandomLeggedModel<4, 3>(11), 12);
}
TEST_CASE("hexapod and 2-legged 5-joint robots: the same finite-difference checks") {
  checkAgainstFiniteDifferences(makeRandomLeggedModel<6, 3>(13), 14);
  checkAgainstFiniteDifferences(makeRandomLeggedModel<2, 5>(15), 16);
}
TEST_CASE("quadruped: M symmetric PD, M = RNEA columns, FD inverts RNEA, CoM, energy") {
  checkDynamicsIdentities(makeRandomLeggedModel<4, 3>(21), 22);
}
TEST_CASE("hexapod: the same dynamics identities") {
  checkDynamicsIdentities(makeRandomLeggedModel<6, 3>(23), 24);
}

TEST_CASE("integrate and difference are inverse") {
  using ModelT = Model<4, 3>;
  const ModelT model = makeRandomLeggedModel<4, 3>(31);
  std::mt19937 rng(32);
  for (int k = 0; k < 100; ++k) {
    const auto q = randomConfiguration<ModelT>(rng);
    const auto v = randomTangent<ModelT>(rng, 1.0);
    const auto q1 = integrate(model, q, v, 1.0);
    CHECK((difference(model, q, q1) - v).norm() < 1e-12);
    CHECK(isValidConfiguration<ModelT>(q1));
  }
}

TEST_CASE("rigid-body algorithms allocate nothing") {
  using ModelT = Model<4, 3>;
  const ModelT model = makeRandomLeggedModel<4, 3>(41);
  std::mt19937 rng(42);
  const auto q = randomConfiguration<ModelT>(rng);
  const auto v = randomTangent<ModelT>(rng);
  const auto a = randomTangent<ModelT>(rng);
  static Data<ModelT> d;  // constructed outside the scope
  NoHeapScope scope;
  forwardKinematics(model, d, q, v);
  computeFootJacobians(model, d);
  computeFootJdotV(model, d, v);
  comJacobian(model, d);
  comJdotV(model, d, v);
  rnea(model, d, q, v, a);
  nonLinearEffects(model, d, q, v);
  crba(model, d, q);
  forwardDynamics(model, d, q, v, a);
  CHECK(scope.allocations() == 0);
}

TEST_CASE("computeAllTerms equals the separate algorithms, without allocating") {
  using ModelT = Model<4, 3>;
  const ModelT model = makeRandomLeggedModel<4, 3>(51);
  std::mt19937 rng(52);
  static Data<ModelT> d1, d2;
  for (int k = 0; k < 20; ++k) {
    const auto q = randomConfiguration<ModelT>(rng);
    const auto v = randomTangent<ModelT>(rng);
    {
      NoHeapScope scope;
      computeAllTerms(model, d1, q, v);
      CHECK(scope.allocations() == 0);
    }
    crba(model, d2, q);
    CHECK((d1.M - d2.M).norm() < 1e-14);
    nonLinearEffects(model, d2, q, v);
    CHECK((d1.h - d2.h).norm() < 1e-14);
    forwardKinematics(model, d2, q, v);
    computeFootJacobians(model, d2);
    computeFootJdotV(model, d2, v);
    comJacobian(model, d2);
    comJdotV(model, d2, v);
    centerOfMassVelocity(model, d2);
    for (int l = 0; l < 4; ++l) {
      CHECK((d1.J_foot[l] - d2.J_foot[l]).norm() < 1e-14);
      CHECK((d1.foot_Jdotv[l] - d2.foot_Jdotv[l]).norm() < 1e-13);
    }
    CHECK((d1.J_com - d2.J_com).norm() < 1e-14);
    CHECK((d1.com_Jdotv - d2.com_Jdotv).norm() < 1e-13);
    CHECK((d1.com_vel - d2.com_vel).norm() < 1e-14);
  }
}
