#pragma once
// Forward kinematics: placements and velocities of every body and foot.
#include "quadctl/model/configuration.hpp"
#include "quadctl/model/data.hpp"

namespace quadctl {

/// Placement of body i in its parent at joint angle qi: fixed placement then
/// a rotation about the joint axis.
template <class ModelT>
SE3 jointTransform(const ModelT& model, int i, double qi) {
  const SE3& P = model.joint_placement[i];
  const Vec3& a = model.joint_axis[i];  // unit
  // Rodrigues with a unit axis: R = c I + s [a]x + (1 - c) a a^T.
  const double c = std::cos(qi), s = std::sin(qi), t = 1.0 - c;
  Mat3 Rq;
  Rq << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  return SE3(P.R * Rq, P.p);
}

/// Placements (data.oMb, data.liMi, data.oMi) and foot positions.
template <class ModelT>
void forwardKinematics(const ModelT& model, Data<ModelT>& data, const typename ModelT::ConfigVector& q) {
  data.oMb = SE3(rotationFromQuat(baseQuaternion<ModelT>(q)), q.template head<3>());
  for (int i = 0; i < ModelT::nj; ++i) {
    data.liMi[i] = jointTransform(model, i, q[7 + i]);
    const int p = ModelT::parent(i);
    data.oMi[i] = (p < 0 ? data.oMb : data.oMi[p]) * data.liMi[i];
  }
  for (int l = 0; l < ModelT::kLegs; ++l)
    data.foot_pos[l] = data.oMi[ModelT::footBody(l)].act(model.foot_offset[l]);
}

/// Placements plus body velocities (body frames) and foot velocities (world).
template <class ModelT>
void forwardKinematics(const ModelT& model, Data<ModelT>& data, const typename ModelT::ConfigVector& q,
                       const typename ModelT::TangentVector& v) {
  forwardKinematics(model, data, q);
  const Mat3& R = data.oMb.R;
  data.v_base = Motion(R.transpose() * v.template segment<3>(3), R.transpose() * v.template head<3>());
  for (int i = 0; i < ModelT::nj; ++i) {
    const int p = ModelT::parent(i);
    data.v[i] = actInvMotion(data.liMi[i], p < 0 ? data.v_base : data.v[p]);
    data.v[i].w += model.joint_axis[i] * v[ModelT::vIndex(i)];
  }
  for (int l = 0; l < ModelT::kLegs; ++l) {
    const int b = ModelT::footBody(l);
    data.foot_vel[l] = data.oMi[b].R * data.v[b].pointVelocity(model.foot_offset[l]);
  }
}

/// Spatial accelerations of every body for the given v and vdot = 0 (the
/// velocity-product terms).  Needs forwardKinematics(q, v) with the same v.
template <class ModelT>
void computeBiasAccelerations(const ModelT& model, Data<ModelT>& data,
                              const typename ModelT::TangentVector& v) {
  // Base: vdot = 0 means the base origin has zero classical acceleration; the
  // spatial acceleration in base coordinates is then (0, -w x v).
  data.a_bias_base = Motion(Vec3::Zero(), -data.v_base.w.cross(data.v_base.v));
  for (int i = 0; i < ModelT::nj; ++i) {
    const int p = ModelT::parent(i);
    data.a_bias[i] = actInvMotion(data.liMi[i], p < 0 ? data.a_bias_base : data.a_bias[p]);
    // v_i x (S qd): the joint axis moves with the body.
    data.a_bias[i] += crossMotion(data.v[i], Motion(model.joint_axis[i] * v[ModelT::vIndex(i)], Vec3::Zero()));
  }
}

/// Classical acceleration (world) of the body point r (body coordinates)
/// from a spatial acceleration a and velocity v, both in body coordinates.
inline Vec3 pointAcceleration(const Mat3& R, const Motion& a, const Motion& v, const Vec3& r) {
  return R * (a.v + a.w.cross(r) + v.w.cross(v.v + v.w.cross(r)));
}

}  // namespace quadctl
