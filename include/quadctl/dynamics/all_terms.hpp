#pragma once
// Everything a whole-body control tick needs, from one forward-kinematics
// pass: M, h, foot Jacobians and Jdot v, CoM, its Jacobian and Jdot v.
#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/crba.hpp"
#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/rnea.hpp"

namespace quadctl {

template <class ModelT>
void computeAllTerms(const ModelT& model, Data<ModelT>& data, const typename ModelT::ConfigVector& q,
                     const typename ModelT::TangentVector& v) {
  nonLinearEffects(model, data, q, v);  // runs forwardKinematics(q, v)
  crbaFromKinematics(model, data);
  computeFootJacobians(model, data);
  computeFootJdotV(model, data, v);    // also fills data.a_bias
  comJacobian(model, data);
  centerOfMassVelocity(model, data);
  Vec3 ma = model.base_inertia.m * pointJdotV(data, -1, model.base_inertia.c);
  for (int i = 0; i < ModelT::nj; ++i) ma += model.body_inertia[i].m * pointJdotV(data, i, model.body_inertia[i].c);
  data.com_Jdotv = ma / data.mass;
}

}  // namespace quadctl
