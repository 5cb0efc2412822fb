// Centroidal momentum (dynamics/centroidal_momentum.hpp) against two
// independent facts: P = m c_dot (centre-of-mass velocity from its own
// algorithm), and Newton-Euler for the whole multibody: under any joint
// torques and foot forces, d/dt [P; L_G] = [sum f + m g; sum (p - c) x f],
// by central finite differences along the forward-dynamics trajectory.
#include <doctest/doctest.h>

#include <random>

#include "quadctl/dynamics/centroidal_momentum.hpp"
#include "quadctl/dynamics/dynamics.hpp"
#include "test_models.hpp"

using namespace quadctl;
using namespace quadctl_test;

namespace {
template <class ModelT>
Eigen::Matrix<double, 6, 1> momentumAt(const ModelT& m, Data<ModelT>& d, const typename ModelT::ConfigVector& q,
                                       const typename ModelT::TangentVector& v) {
  forwardKinematics(m, d, q, v);
  centerOfMass(m, d);
  return centroidalMomentum(m, d);
}

template <int Legs, int J>
void checkCentroidal(unsigned seed) {
  using M = Model<Legs, J>;
  const M model = makeRandomLeggedModel<Legs, J>(seed);
  Data<M> d;
  std::mt19937 rng(seed + 7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto q = randomConfiguration<M>(rng);
    const auto v = randomTangent<M>(rng);
    typename M::TangentVector tau = randomTangent<M>(rng, 10.0);
    tau.template head<6>().setZero();  // no actuation on the free base
    std::array<Vec3, Legs> f{};
    for (auto& fi : f) fi = randomVec(rng, 40.0);

    forwardKinematics(model, d, q, v);
    centerOfMassVelocity(model, d);
    const Eigen::Matrix<double, 6, 1> h = centroidalMomentum(model, d);
    CHECK((h.template head<3>() - d.mass * d.com_vel).norm() < 1e-12 * (1.0 + h.norm()));

    // The external wrench about the CoM at (q, v).
    computeFootJacobians(model, d);
    const Vec3 c = d.com;
    Eigen::Matrix<double, 6, 1> w;
    w.setZero();
    w.template head<3>() = d.mass * model.gravity;
    for (int l = 0; l < Legs; ++l) {
      w.template head<3>() += f[l];
      w.template tail<3>() += (d.foot_pos[l] - c).cross(f[l]);
    }
    const auto a = forwardDynamics(model, d, q, v, tau, &f);
    const double eps = 1e-6;
    const auto hp = momentumAt(model, d, integrate(model, q, v, eps), typename M::TangentVector(v + eps * a));
    const auto hm = momentumAt(model, d, integrate(model, q, v, -eps), typename M::TangentVector(v - eps * a));
    const Eigen::Matrix<double, 6, 1> rate = (hp - hm) / (2.0 * eps);
    CHECK((rate - w).norm() < 1e-5 * (1.0 + w.norm()));
  }
}
}  // namespace

TEST_CASE("centroidal momentum: P = m c_dot and its rate is the external wrench (quadruped, hexapod)") {
  checkCentroidal<4, 3>(11);
  checkCentroidal<6, 3>(12);
}
