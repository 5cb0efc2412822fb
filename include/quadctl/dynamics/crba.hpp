#pragma once
// Composite rigid-body algorithm (Featherstone, RBDA Table 6.2): M(q).
#include "quadctl/dynamics/kinematics.hpp"

namespace quadctl {

/// data.M from the placements already in data (forwardKinematics(q) done).
template <class ModelT>
const typename ModelT::MassMatrix& crbaFromKinematics(const ModelT& model, Data<ModelT>& data) {
  Inertia Yb = model.base_inertia;
  for (int i = 0; i < ModelT::nj; ++i) data.Ycrb[i] = model.body_inertia[i];
  for (int i = ModelT::nj - 1; i >= 0; --i) {  // children have larger indices
    const int p = ModelT::parent(i);
    (p < 0 ? Yb : data.Ycrb[p]) += actInertia(data.liMi[i], data.Ycrb[i]);
  }
  auto& M = data.M;
  M.setZero();
  const Mat3& R = data.oMb.R;
  for (int i = 0; i < ModelT::nj; ++i) {
    const int ki = ModelT::vIndex(i);
    Force F = data.Ycrb[i] * Motion(model.joint_axis[i], Vec3::Zero());
    M(ki, ki) = model.joint_axis[i].dot(F.n) + model.armature[i];  // rotor inertia on the diagonal
    int j = i;
    for (int p = ModelT::parent(j); p >= 0; j = p, p = ModelT::parent(j)) {
      F = actForce(data.liMi[j], F);
      const int kp = ModelT::vIndex(p);
      M(kp, ki) = M(ki, kp) = model.joint_axis[p].dot(F.n);
    }
    F = actForce(data.liMi[j], F);  // into the base frame
    M.template block<3, 1>(0, ki) = R * F.f;
    M.template block<3, 1>(3, ki) = R * F.n;
    M.template block<1, 3>(ki, 0) = M.template block<3, 1>(0, ki).transpose();
    M.template block<1, 3>(ki, 3) = M.template block<3, 1>(3, ki).transpose();
  }
  // Base block in the world-aligned base coordinates of model.hpp.
  const Vec3 c = R * Yb.c;
  const Mat3 C = skew(c);
  M.template block<3, 3>(0, 0) = Yb.m * Mat3::Identity();
  M.template block<3, 3>(0, 3) = -Yb.m * C;
  M.template block<3, 3>(3, 0) = Yb.m * C;
  M.template block<3, 3>(3, 3) = R * Yb.Ic * R.transpose() - Yb.m * C * C;
  return M;
}

/// Joint-space inertia matrix in data.M (full, symmetric).
template <class ModelT>
const typename ModelT::MassMatrix& crba(const ModelT& model, Data<ModelT>& data,
                                        const typename ModelT::ConfigVector& q) {
  forwardKinematics(model, data, q);
  return crbaFromKinematics(model, data);
}

}  // namespace quadctl
