#pragma once
// Data<ModelT>: scratch space and results of the rigid-body algorithms.
// One Data per user of the algorithms; nothing in it is allocated after
// construction (all members are fixed-size).
#include <Eigen/Cholesky>
#include <array>
#include "quadctl/model/model.hpp"

namespace quadctl {

/// Scratch and results of the rigid-body algorithms for one Model; every
/// field says which algorithm fills it and in which frame. World-aligned
/// means world axes (and, for the base block of v, the base origin).
template <class ModelT>
struct Data {
  static constexpr int nj = ModelT::nj;  ///< actuated joints
  static constexpr int nv = ModelT::nv;  ///< velocity dimension
  static constexpr int kLegs = ModelT::kLegs;  ///< legs (feet)

  // Kinematics (forwardKinematics).
  SE3 oMb;  ///< base placement in world (R base -> world, p the base origin, m)
  std::array<SE3, nj> liMi;              ///< body i in its parent's frame, at q
  std::array<SE3, nj> oMi;  ///< body i placement in world
  Motion v_base;  ///< base spatial velocity (omega, v of the base origin) in the base frame: R^T times v's base blocks
  std::array<Motion, nj> v;  ///< body spatial velocities, each in its body frame
  std::array<Vec3, kLegs> foot_pos;  ///< m, foot points, world
  std::array<Vec3, kLegs> foot_vel;  ///< m/s, foot point velocities, world

  // Jacobians (world-aligned, linear, point feet) and drift terms.
  std::array<typename ModelT::Jacobian3, kLegs> J_foot;  ///< foot point Jacobians, world-aligned: J_foot[l] v = foot_vel[l]
  std::array<Vec3, kLegs> foot_Jdotv;  ///< m/s^2, Jdot v: foot acceleration at vdot = 0, world
  Motion a_bias_base;  ///< base spatial acceleration at vdot = 0, base frame, no gravity
  std::array<Motion, nj> a_bias;  ///< body spatial accelerations at vdot = 0, body frames, no gravity

  // Dynamics.
  Motion a_base;  ///< base spatial acceleration, base frame, gravity as an upward acceleration (RNEA)
  std::array<Motion, nj> a;  ///< body spatial accelerations, body frames, gravity included via the base (RNEA)
  Force f_base;  ///< net spatial force on the base and the legs it carries, base frame (RNEA)
  std::array<Force, nj> f;  ///< spatial force joint i transmits to body i (its subtree's total), body i frame (RNEA)
  std::array<Inertia, nj> Ycrb;  ///< composite inertia of body i and its descendants, body i frame (CRBA)
  typename ModelT::TangentVector tau = ModelT::TangentVector::Zero();  ///< RNEA output, dual to v: [base force N, moment N m about the base origin, world | joint torques N m]
  typename ModelT::TangentVector h = ModelT::TangentVector::Zero();  ///< nonlinear effects C(q, v) v + g(q), layout of tau
  typename ModelT::TangentVector g = ModelT::TangentVector::Zero();  ///< gravity term g(q), layout of tau
  typename ModelT::MassMatrix M = ModelT::MassMatrix::Zero();  ///< M(q) on v (CRBA; armature added on the joint diagonal)
  typename ModelT::TangentVector ddq = ModelT::TangentVector::Zero();  ///< vdot from forwardDynamics, layout of v
  Eigen::LLT<typename ModelT::MassMatrix> M_llt;                       ///< fixed-size, no heap

  // Centre of mass.
  double mass = 0.0;  ///< kg, total (centerOfMass)
  Vec3 com = Vec3::Zero();  ///< m, centre of mass, world
  Vec3 com_vel = Vec3::Zero();  ///< m/s, CoM velocity, world
  Vec3 com_Jdotv = Vec3::Zero();  ///< m/s^2, CoM acceleration at vdot = 0 (Jdot_com v), world
  typename ModelT::Jacobian3 J_com = ModelT::Jacobian3::Zero();  ///< CoM Jacobian, world-aligned: J_com v = com_vel

  Data() {
    for (auto& J : J_foot) J.setZero();
  }
  explicit Data(const ModelT&) : Data() {}  ///< Sized by the model type (Pinocchio's Data(model) idiom).
};

}  // namespace quadctl
