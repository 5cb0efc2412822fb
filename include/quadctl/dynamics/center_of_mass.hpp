#pragma once
// Centre of mass, its velocity, its Jacobian and its drift term.
#include "quadctl/dynamics/jacobians.hpp"

namespace quadctl {

/// data.mass and data.com.  Needs forwardKinematics(q).
template <class ModelT>
const Vec3& centerOfMass(const ModelT& model, Data<ModelT>& data) {
  double m = model.base_inertia.m;
  Vec3 mc = m * data.oMb.act(model.base_inertia.c);
  for (int i = 0; i < ModelT::nj; ++i) {
    const Inertia& I = model.body_inertia[i];
    m += I.m;
    mc += I.m * data.oMi[i].act(I.c);
  }
  data.mass = m;
  data.com = mc / m;
  return data.com;
}

/// data.com_vel as well.  Needs forwardKinematics(q, v).
template <class ModelT>
const Vec3& centerOfMassVelocity(const ModelT& model, Data<ModelT>& data) {
  centerOfMass(model, data);
  Vec3 mv = model.base_inertia.m * (data.oMb.R * data.v_base.pointVelocity(model.base_inertia.c));
  for (int i = 0; i < ModelT::nj; ++i) {
    const Inertia& I = model.body_inertia[i];
    mv += I.m * (data.oMi[i].R * data.v[i].pointVelocity(I.c));
  }
  data.com_vel = mv / data.mass;
  return data.com_vel;
}

/// data.J_com (3 x nv, world).  Column of joint j: z_j x (m_sub (c_sub - o_j)) / m,
/// with m_sub, c_sub the mass and CoM of the bodies joint j carries.
/// Needs forwardKinematics(q).
template <class ModelT>
const typename ModelT::Jacobian3& comJacobian(const ModelT& model, Data<ModelT>& data) {
  centerOfMass(model, data);
  auto& J = data.J_com;
  J.setZero();
  J.template leftCols<3>().setIdentity();
  J.template middleCols<3>(3) = -skew(data.com - data.oMb.p);
  for (int l = 0; l < ModelT::kLegs; ++l) {
    double m_sub = 0.0;
    Vec3 mc_sub = Vec3::Zero();
    for (int k = ModelT::kJointsPerLeg - 1; k >= 0; --k) {  // tip to hip: a chain
      const int j = ModelT::jointIndex(l, k);
      const Inertia& I = model.body_inertia[j];
      m_sub += I.m;
      mc_sub += I.m * data.oMi[j].act(I.c);
      const Vec3 z = data.oMi[j].R * model.joint_axis[j];
      J.col(ModelT::vIndex(j)) = z.cross(mc_sub - m_sub * data.oMi[j].p) / data.mass;
    }
  }
  return J;
}

/// data.com_Jdotv (world).  Needs forwardKinematics(q, v).
template <class ModelT>
const Vec3& comJdotV(const ModelT& model, Data<ModelT>& data, const typename ModelT::TangentVector& v) {
  computeBiasAccelerations(model, data, v);
  Vec3 ma = model.base_inertia.m * pointJdotV(data, -1, model.base_inertia.c);
  double m = model.base_inertia.m;
  for (int i = 0; i < ModelT::nj; ++i) {
    ma += model.body_inertia[i].m * pointJdotV(data, i, model.body_inertia[i].c);
    m += model.body_inertia[i].m;
  }
  data.com_Jdotv = ma / m;
  return data.com_Jdotv;
}

}  // namespace quadctl
