#pragma once
// World-aligned Jacobians of feet and bodies, and their drift terms Jdot v.
#include "quadctl/dynamics/kinematics.hpp"

namespace quadctl {

/// Linear Jacobian (world-aligned, 3 x nv) of a point at `p_world` rigidly
/// attached to `body` (-1: base).  Needs forwardKinematics(q).
template <class ModelT>
void pointJacobian(const ModelT& model, const Data<ModelT>& data, int body, const Vec3& p_world,
                   typename ModelT::Jacobian3& J) {
  J.setZero();
  J.template leftCols<3>().setIdentity();                        // v_p = v_b + w x (p - p_b)
  J.template middleCols<3>(3) = -skew(p_world - data.oMb.p);
  for (int j = body; j >= 0; j = ModelT::parent(j)) {
    const Vec3 z = data.oMi[j].R * model.joint_axis[j];
    J.col(ModelT::vIndex(j)) = z.cross(p_world - data.oMi[j].p);
  }
}

/// Angular Jacobian (world-aligned, 3 x nv) of `body` (-1: base).
template <class ModelT>
void angularJacobian(const ModelT& model, const Data<ModelT>& data, int body,
                     typename ModelT::Jacobian3& J) {
  J.setZero();
  J.template middleCols<3>(3).setIdentity();
  for (int j = body; j >= 0; j = ModelT::parent(j))
    J.col(ModelT::vIndex(j)) = data.oMi[j].R * model.joint_axis[j];
}

/// 6 x nv world-aligned Jacobian [linear at point; angular] of a body point.
template <class ModelT>
void frameJacobian(const ModelT& model, const Data<ModelT>& data, int body, const Vec3& p_world,
                   typename ModelT::Jacobian6& J) {
  typename ModelT::Jacobian3 Jp, Jw;
  pointJacobian(model, data, body, p_world, Jp);
  angularJacobian(model, data, body, Jw);
  J.template topRows<3>() = Jp;
  J.template bottomRows<3>() = Jw;
}

/// data.J_foot[l] for every foot.  Needs forwardKinematics(q).
template <class ModelT>
void computeFootJacobians(const ModelT& model, Data<ModelT>& data) {
  for (int l = 0; l < ModelT::kLegs; ++l)
    pointJacobian(model, data, ModelT::footBody(l), data.foot_pos[l], data.J_foot[l]);
}

/// data.foot_Jdotv[l] = Jdot v (world).  Needs forwardKinematics(q, v).
template <class ModelT>
void computeFootJdotV(const ModelT& model, Data<ModelT>& data, const typename ModelT::TangentVector& v) {
  computeBiasAccelerations(model, data, v);
  for (int l = 0; l < ModelT::kLegs; ++l) {
    const int b = ModelT::footBody(l);
    data.foot_Jdotv[l] = pointAcceleration(data.oMi[b].R, data.a_bias[b], data.v[b], model.foot_offset[l]);
  }
}

/// Jdot v of a body point r (body coordinates) after computeBiasAccelerations.
template <class ModelT>
Vec3 pointJdotV(const Data<ModelT>& data, int body, const Vec3& r) {
  if (body < 0) return pointAcceleration(data.oMb.R, data.a_bias_base, data.v_base, r);
  return pointAcceleration(data.oMi[body].R, data.a_bias[body], data.v[body], r);
}

}  // namespace quadctl
