#pragma once
// Recursive Newton-Euler inverse dynamics (Featherstone, RBDA Table 5.1),
// in body coordinates, with gravity, for the floating base of model.hpp.
#include "quadctl/dynamics/kinematics.hpp"

namespace quadctl {

/// tau = M(q) a + h(q, v): generalised forces (base force and moment in
/// world, then joint torques) that produce the acceleration a.
template <class ModelT>
const typename ModelT::TangentVector& rnea(const ModelT& model, Data<ModelT>& data,
                                           const typename ModelT::ConfigVector& q,
                                           const typename ModelT::TangentVector& v,
                                           const typename ModelT::TangentVector& a) {
  forwardKinematics(model, data, q, v);
  const Mat3& R = data.oMb.R;
  const Motion& vb = data.v_base;
  // Base: body-frame derivative of (R^T w, R^T v) (see model.hpp), with
  // gravity as a fictitious upward acceleration of the base.
  data.a_base = Motion(R.transpose() * a.template segment<3>(3),
                       R.transpose() * (a.template head<3>() - model.gravity) - vb.w.cross(vb.v));
  data.f_base = model.base_inertia * data.a_base + crossForce(vb, model.base_inertia * vb);
  for (int i = 0; i < ModelT::nj; ++i) {
    const int p = ModelT::parent(i);
    const int k = ModelT::vIndex(i);
    const Vec3& s = model.joint_axis[i];
    data.a[i] = actInvMotion(data.liMi[i], p < 0 ? data.a_base : data.a[p]);
    data.a[i].w += s * a[k];
    data.a[i] += crossMotion(data.v[i], Motion(s * v[k], Vec3::Zero()));
    const Inertia& I = model.body_inertia[i];
    data.f[i] = I * data.a[i] + crossForce(data.v[i], I * data.v[i]);
  }
  for (int i = ModelT::nj - 1; i >= 0; --i) {
    data.tau[ModelT::vIndex(i)] = model.joint_axis[i].dot(data.f[i].n);
    const int p = ModelT::parent(i);
    (p < 0 ? data.f_base : data.f[p]) += actForce(data.liMi[i], data.f[i]);
  }
  data.tau.template head<3>() = R * data.f_base.f;
  data.tau.template segment<3>(3) = R * data.f_base.n;
  return data.tau;
}

/// h(q, v) = C(q, v) v + g(q) into data.h.
template <class ModelT>
const typename ModelT::TangentVector& nonLinearEffects(const ModelT& model, Data<ModelT>& data,
                                                       const typename ModelT::ConfigVector& q,
                                                       const typename ModelT::TangentVector& v) {
  data.h = rnea(model, data, q, v, ModelT::TangentVector::Zero());
  return data.h;
}

/// g(q) into data.g.
template <class ModelT>
const typename ModelT::TangentVector& gravityTerm(const ModelT& model, Data<ModelT>& data,
                                                  const typename ModelT::ConfigVector& q) {
  data.g = rnea(model, data, q, ModelT::TangentVector::Zero(), ModelT::TangentVector::Zero());
  return data.g;
}

}  // namespace quadctl
