#pragma once
// Operations on q and v (conventions in model.hpp).
#include "quadctl/model/model.hpp"

namespace quadctl {

/// Base orientation (base -> world) from q[3..6] = (x, y, z, w).
template <class ModelT>
Quat baseQuaternion(const typename ModelT::ConfigVector& q) {
  return Quat(q[6], q[3], q[4], q[5]);  // Eigen's ctor takes (w, x, y, z)
}

/// Write quat (base -> world) into q[3..6] as (x, y, z, w).
template <class ModelT>
void setBaseQuaternion(typename ModelT::ConfigVector& q, const Quat& quat) {
  q.template segment<4>(3) = quat.coeffs();  // coeffs() is (x, y, z, w)
}

/// A neutral configuration: base at the origin, identity orientation, joints 0.
template <class ModelT>
typename ModelT::ConfigVector neutralConfiguration(const ModelT&) {
  typename ModelT::ConfigVector q = ModelT::ConfigVector::Zero();
  q[6] = 1.0;
  return q;
}

/// q (+) v dt: base position moves with the world linear velocity, the base
/// orientation with R <- Exp(w dt) R (w in world), joints linearly.
template <class ModelT>
typename ModelT::ConfigVector integrate(const ModelT&, const typename ModelT::ConfigVector& q,
                                        const typename ModelT::TangentVector& v, double dt) {
  typename ModelT::ConfigVector out = q;
  out.template head<3>() += dt * v.template head<3>();
  const Mat3 R = expSO3(dt * v.template segment<3>(3)) * rotationFromQuat(baseQuaternion<ModelT>(q));
  setBaseQuaternion<ModelT>(out, quatFromRotation(R));
  out.template tail<ModelT::nj>() += dt * v.template tail<ModelT::nj>();
  return out;
}

/// The v with integrate(q0, v, 1) = q1.
template <class ModelT>
typename ModelT::TangentVector difference(const ModelT&, const typename ModelT::ConfigVector& q0,
                                          const typename ModelT::ConfigVector& q1) {
  typename ModelT::TangentVector v;
  v.template head<3>() = q1.template head<3>() - q0.template head<3>();
  const Mat3 R0 = rotationFromQuat(baseQuaternion<ModelT>(q0));
  const Mat3 R1 = rotationFromQuat(baseQuaternion<ModelT>(q1));
  v.template segment<3>(3) = logSO3(R1 * R0.transpose());
  v.template tail<ModelT::nj>() = q1.template tail<ModelT::nj>() - q0.template tail<ModelT::nj>();
  return v;
}

/// True when every entry is finite and the quaternion is unit within tol.
template <class ModelT>
bool isValidConfiguration(const typename ModelT::ConfigVector& q, double tol = 1e-6) {
  if (!q.allFinite()) return false;
  return std::abs(q.template segment<4>(3).norm() - 1.0) <= tol;
}

}  // namespace quadctl
