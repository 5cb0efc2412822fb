#pragma once
// Data<ModelT>: scratch space and results of the rigid-body algorithms.
// One Data per user of the algorithms; nothing in it is allocated after
// construction (all members are fixed-size).
#include <Eigen/Cholesky>
#include <array>
#include "quadctl/model/model.hpp"

namespace quadctl {

template <class ModelT>
struct Data {
  static constexpr int nj = ModelT::nj;
  static constexpr int nv = ModelT::nv;
  static constexpr int kLegs = ModelT::kLegs;

  // Kinematics (forwardKinematics).
  SE3 oMb;                               ///< base placement in world
  std::array<SE3, nj> liMi;              ///< body i in its parent's frame, at q
  std::array<SE3, nj> oMi;               ///< body i in world
  Motion v_base;                         ///< base spatial velocity, base frame
  std::array<Motion, nj> v;              ///< body spatial velocities, body frames
  std::array<Vec3, kLegs> foot_pos;      ///< world
  std::array<Vec3, kLegs> foot_vel;      ///< world

  // Jacobians (world-aligned, linear, point feet) and drift terms.
  std::array<typename ModelT::Jacobian3, kLegs> J_foot;
  std::array<Vec3, kLegs> foot_Jdotv;    ///< Jdot * v: foot acceleration at vdot = 0
  Motion a_bias_base;                    ///< spatial accelerations at vdot = 0
  std::array<Motion, nj> a_bias;

  // Dynamics.
  Motion a_base;
  std::array<Motion, nj> a;              ///< body spatial accelerations (RNEA)
  Force f_base;
  std::array<Force, nj> f;               ///< body forces (RNEA)
  std::array<Inertia, nj> Ycrb;          ///< composite rigid-body inertias (CRBA)
  typename ModelT::TangentVector tau = ModelT::TangentVector::Zero();  ///< RNEA output
  typename ModelT::TangentVector h = ModelT::TangentVector::Zero();    ///< nonlinear effects
  typename ModelT::TangentVector g = ModelT::TangentVector::Zero();    ///< gravity term
  typename ModelT::MassMatrix M = ModelT::MassMatrix::Zero();          ///< CRBA
  typename ModelT::TangentVector ddq = ModelT::TangentVector::Zero();  ///< forward dynamics
  Eigen::LLT<typename ModelT::MassMatrix> M_llt;                       ///< fixed-size, no heap

  // Centre of mass.
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Vec3 com_vel = Vec3::Zero();
  Vec3 com_Jdotv = Vec3::Zero();
  typename ModelT::Jacobian3 J_com = ModelT::Jacobian3::Zero();

  Data() {
    for (auto& J : J_foot) J.setZero();
  }
  explicit Data(const ModelT&) : Data() {}
};

}  // namespace quadctl
