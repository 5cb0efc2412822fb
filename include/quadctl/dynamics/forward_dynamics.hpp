#pragma once
// Forward dynamics by a Cholesky solve of the CRBA mass matrix:
// M vdot = tau - h + sum_l J_l^T f_l  (for tests and simple simulation).
#include "quadctl/dynamics/crba.hpp"
#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/rnea.hpp"

namespace quadctl {

/// tau: generalised force (nv; the base entries are external wrenches, 0 for
/// a free robot).  foot_forces: world forces on the feet (may be null).
template <class ModelT>
const typename ModelT::TangentVector& forwardDynamics(
    const ModelT& model, Data<ModelT>& data, const typename ModelT::ConfigVector& q,
    const typename ModelT::TangentVector& v, const typename ModelT::TangentVector& tau,
    const std::array<Vec3, ModelT::kLegs>* foot_forces = nullptr) {
  nonLinearEffects(model, data, q, v);  // forwardKinematics(q, v) + h
  crbaFromKinematics(model, data);      // the same placements: one FK pass
  typename ModelT::TangentVector rhs = tau - data.h;
  if (foot_forces) {
    computeFootJacobians(model, data);
    for (int l = 0; l < ModelT::kLegs; ++l) rhs.noalias() += data.J_foot[l].transpose() * (*foot_forces)[l];
  }
  data.M_llt.compute(data.M);
  data.ddq = data.M_llt.solve(rhs);
  return data.ddq;
}

}  // namespace quadctl
