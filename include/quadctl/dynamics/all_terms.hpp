#pragma once
// Everything a whole-body control tick needs, from ONE forward-kinematics
// pass (placements and velocities, inside nonLinearEffects), reused by every
// other algorithm: data.M, data.h, data.J_foot, data.foot_Jdotv (and
// data.a_bias), data.J_com, data.mass, data.com, data.com_vel,
// data.com_Jdotv, data.foot_pos / foot_vel, data.oMb. The only "all terms"
// function: the WBC, the Controller and the tests call this one.
#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/crba.hpp"
#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/rnea.hpp"

namespace quadctl {

/// Fill every term listed in this file's comment for the state (q, v)
/// (conventions of model.hpp), with one forward-kinematics pass.
template <class ModelT>
void computeAllTerms(const ModelT& model, Data<ModelT>& data, const typename ModelT::ConfigVector& q,
                     const typename ModelT::TangentVector& v) {
  nonLinearEffects(model, data, q, v);  // forwardKinematics(q, v) + h
  crbaFromKinematics(model, data);      // M from the same placements
  computeFootJacobians(model, data);
  computeFootJdotV(model, data, v);     // bias accelerations, reused below
  comJacobian(model, data);             // mass, com, J_com
  data.com_vel.noalias() = data.J_com * v;
  Vec3 ma = model.base_inertia.m * pointJdotV(data, -1, model.base_inertia.c);
  for (int i = 0; i < ModelT::nj; ++i) ma += model.body_inertia[i].m * pointJdotV(data, i, model.body_inertia[i].c);
  data.com_Jdotv = ma / data.mass;
}

}  // namespace quadctl
