#pragma once
// The paper's tasks (Sect. 3.2) as small functions filling a Task from the
// robot state (a Data<ModelT> after computeAllTerms, dynamics/all_terms.hpp)
// and the references, and as task types (namespace builtin, at the end) for
// the WBC's compile-time task list (task_set.hpp). All quantities are in the world
// frame of model.hpp: v = [v_base, w_base (world), qd]; contact forces
// lambda are the forces of the ground ON the robot at the foot points, in
// world coordinates; z = [vdot; lambda_stance] (contact_set.hpp).
//
// Ground model: flat, normal = world z (the friction pyramid of eq. 26 is
// written in world x, y, z).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "quadctl/model/data.hpp"
#include "quadctl/spatial/friction_pyramid.hpp"
#include "quadctl/wbc/contact_set.hpp"
#include "quadctl/wbc/task.hpp"
#include "quadctl/wbc/task_context.hpp"

namespace quadctl::wbc {

// ---- priority-0 constraints ------------------------------------------------------

/// Dynamic consistency, eq. 35 CORRECTED (NOTES): the floating-base rows of
/// eq. 29, M_u vdot - J_cu^T lambda = -h_u:  A = [M_u, -J_cu^T], b = -h_u.
template <class ModelT, class TaskT, int Legs>
void dynamicConsistencyTask(const Data<ModelT>& d, const ContactSet<Legs>& cs, TaskT& t) {
  constexpr int nv = ModelT::nv;
  t.resize(cs.numVariables(nv), 6, 0);
  t.A.leftCols(nv) = d.M.template topRows<6>();
  for (int k = 0; k < cs.count; ++k)
    t.A.template block<6, 3>(0, nv + 3 * k) = -d.J_foot[cs.legs[k]].template leftCols<6>().transpose();
  t.b = -d.h.template head<6>();
}

/// Torque limits, eq. 36 (two-sided form): tau = M_a vdot + h_a - J_ca^T lambda
/// (eq. 32) within [-tau_max, tau_max]:
///   -tau_max - h_a <= [M_a, -J_ca^T] z <= tau_max - h_a.
template <class ModelT, class TaskT, int Legs>
void torqueLimitTask(const Data<ModelT>& d, const ContactSet<Legs>& cs, const typename ModelT::JointVector& tau_max,
                     TaskT& t) {
  constexpr int nv = ModelT::nv, nj = ModelT::nj;
  t.resize(cs.numVariables(nv), 0, nj);
  t.C.leftCols(nv) = d.M.template bottomRows<nj>();
  for (int k = 0; k < cs.count; ++k)
    t.C.template block<nj, 3>(0, nv + 3 * k) = -d.J_foot[cs.legs[k]].template rightCols<nj>().transpose();
  t.lower = -tau_max - d.h.template tail<nj>();
  t.upper = tau_max - d.h.template tail<nj>();
}

/// Contact force limits, eq. 37 with the pyramid of eq. 26 per stance foot
/// (spatial/friction_pyramid.hpp, the planner's rows too):
///   |f_x| <= mu f_z, |f_y| <= mu f_z (four one-sided rows), f_min <= f_z <= f_max.
template <class TaskT, int Legs>
void contactForceLimitTask(int nv, const ContactSet<Legs>& cs, double mu, double f_min, double f_max, TaskT& t) {
  constexpr int k = FrictionPyramid::kRows;
  t.resize(cs.numVariables(nv), 0, k * cs.count);
  const FrictionPyramid py{mu, f_min, f_max};
  for (int j = 0; j < cs.count; ++j) py.writeRows(t.C, t.lower, t.upper, k * j, nv + 3 * j);
}

// ---- motion and force tasks ----------------------------------------------------

/// Contact motion, eqs. 38-39: stance feet do not accelerate,
/// J_c vdot = -Jdot_c v:  A = [J_c, 0], b = -Jdot_c v.
template <class ModelT, class TaskT, int Legs>
void contactMotionTask(const Data<ModelT>& d, const ContactSet<Legs>& cs, TaskT& t) {
  constexpr int nv = ModelT::nv;
  t.resize(cs.numVariables(nv), 3 * cs.count, 0);
  for (int k = 0; k < cs.count; ++k) {
    t.A.template block<3, nv>(3 * k, 0) = d.J_foot[cs.legs[k]];
    t.b.template segment<3>(3 * k) = -d.foot_Jdotv[cs.legs[k]];
  }
}

/// Contact force regularisation, eq. 40: lambda_i = lambda_i^ref (the planner's forces).
template <class TaskT, int Legs>
void contactForceRegularisationTask(int nv, const ContactSet<Legs>& cs, const std::array<Vec3, std::size_t(Legs)>& f_ref, TaskT& t) {
  t.resize(cs.numVariables(nv), 3 * cs.count, 0);
  for (int k = 0; k < cs.count; ++k) {
    t.A.template block<3, 3>(3 * k, nv + 3 * k).setIdentity();
    t.b.template segment<3>(3 * k) = f_ref[cs.legs[k]];
  }
}

/// A diagonal gain on world axes: k o e.
struct WorldAxesGain {
  /// The gain applied to an error e (world axes): k o e.
  Vec3 operator()(const Vec3& k, const Vec3& e) const { return k.cwiseProduct(e); }
};

/// A diagonal gain on the heading axes (x forward, y left, z up of
/// Rz(psi), psi the yaw of the measured base R), as the planner's eq. 27
/// gains (contact_force.hpp), so that unequal roll / pitch (or x / y) gains
/// act about the walking direction whatever the yaw:
///   Rz diag(k) Rz^T e = [kbar e_xy + kdif [cos 2psi, sin 2psi; sin 2psi, -cos 2psi] e_xy;  k_z e_z]
/// with kbar = (k_x + k_y) / 2, kdif = (k_x - k_y) / 2. Written so, equal
/// x / y gains give exactly k o e (kdif = 0), bit for bit the world-axis gain.
struct HeadingAxesGain {
  double cos2 = 1.0;  ///< cos 2 psi
  double sin2 = 0.0;  ///< sin 2 psi
  /// The heading of the measured base orientation R (base to world).
  explicit HeadingAxesGain(const Mat3& R) {
    const double h = std::hypot(R(0, 0), R(1, 0));
    const double c = h > 0.0 ? R(0, 0) / h : 1.0, s = h > 0.0 ? R(1, 0) / h : 0.0;  // yaw undefined at +-90 deg pitch
    cos2 = c * c - s * s;
    sin2 = 2.0 * c * s;
  }
  /// The gain applied to a world-frame error e: Rz diag(k) Rz^T e.
  Vec3 operator()(const Vec3& k, const Vec3& e) const {
    const double kbar = 0.5 * (k.x() + k.y()), kdif = 0.5 * (k.x() - k.y());
    return Vec3(kbar * e.x() + kdif * (cos2 * e.x() + sin2 * e.y()), kbar * e.y() + kdif * (sin2 * e.x() - cos2 * e.y()),
                k.z() * e.z());
  }
};

/// Cartesian position rows, eqs. 41-43, written at `row`, the gains applied
/// by `gain` (WorldAxesGain or HeadingAxesGain):
///   A = [J, 0],  b = a_ref + Kp (p_ref - p) + Kd (v_ref - Jv) - Jdot v.
template <class TaskT, class Jac, class Gain>
void cartesianPositionRows(TaskT& t, int row, const Jac& J, const Vec3& Jdotv, const Vec3& p, const Vec3& v,
                           const Vec3& p_ref, const Vec3& v_ref, const Vec3& a_ref, const Gain& gain, const Vec3& kp,
                           const Vec3& kd) {
  t.A.template block<3, Jac::ColsAtCompileTime>(row, 0) = J;
  t.b.template segment<3>(row) = a_ref + gain(kp, p_ref - p) + gain(kd, v_ref - v) - Jdotv;
}

/// CoM position task (eqs. 41-43 on the centre of mass), gains on the heading axes.
template <class ModelT, class TaskT, int Legs>
void comPositionTask(const Data<ModelT>& d, const ContactSet<Legs>& cs, const Vec3& p_ref, const Vec3& v_ref,
                     const Vec3& a_ref, const Vec3& kp, const Vec3& kd, TaskT& t) {
  t.resize(cs.numVariables(ModelT::nv), 3, 0);
  cartesianPositionRows(t, 0, d.J_com, d.com_Jdotv, d.com, d.com_vel, p_ref, v_ref, a_ref, HeadingAxesGain(d.oMb.R),
                        kp, kd);
}

/// Swing foot position task (eqs. 41-43), 3 rows per swing foot, gains on world axes.
template <class ModelT, class TaskT, int Legs>
void swingFootTask(const Data<ModelT>& d, const ContactSet<Legs>& cs, const std::array<Vec3, std::size_t(Legs)>& p_ref,
                   const std::array<Vec3, std::size_t(Legs)>& v_ref, const std::array<Vec3, std::size_t(Legs)>& a_ref, const Vec3& kp,
                   const Vec3& kd, TaskT& t) {
  t.resize(cs.numVariables(ModelT::nv), 3 * (Legs - cs.count), 0);
  int row = 0;
  for (int l = 0; l < Legs; ++l) {
    if (cs.stance[l]) continue;
    cartesianPositionRows(t, row, d.J_foot[l], d.foot_Jdotv[l], d.foot_pos[l], d.foot_vel[l], p_ref[l], v_ref[l],
                          a_ref[l], WorldAxesGain(), kp, kd);
    row += 3;
  }
}

/// Base orientation, eqs. 44-46. With the world angular velocity in v,
/// J_ori = [0 I 0] and Jdot_ori v = 0; the error is in the world frame, the
/// gains on the heading axes (HeadingAxesGain):
///   b = wdot_ref + Kp R Log(R^T R_ref) + Kd (w_ref - w).
template <class ModelT, class TaskT, int Legs>
void baseOrientationTask(const Data<ModelT>& d, const ContactSet<Legs>& cs, const typename ModelT::TangentVector& v,
                         const Mat3& R_ref, const Vec3& w_ref, const Vec3& wdot_ref, const Vec3& kp, const Vec3& kd,
                         TaskT& t) {
  t.resize(cs.numVariables(ModelT::nv), 3, 0);
  t.A.template block<3, 3>(0, 3).setIdentity();
  const Mat3& R = d.oMb.R;
  const HeadingAxesGain gain(R);
  const Vec3 e = R * logSO3(R.transpose() * R_ref);
  t.b.template segment<3>(0) = wdot_ref + gain(kp, e) + gain(kd, Vec3(w_ref - v.template segment<3>(3)));
}

/// Minimum motion / nominal posture, eq. 47: joint accelerations
///   qdd = Kp (q_nom - q) + Kd (v_nom - qd),  A = [[0 I] 0]  (v_nom = 0).
template <class ModelT, class TaskT, int Legs>
void postureTask(const ContactSet<Legs>& cs, const typename ModelT::ConfigVector& q,
                 const typename ModelT::TangentVector& v, const typename ModelT::JointVector& q_nom, double kp,
                 double kd, TaskT& t) {
  constexpr int nj = ModelT::nj;
  t.resize(cs.numVariables(ModelT::nv), nj, 0);
  t.A.template block<nj, nj>(0, 6).setIdentity();
  t.b = kp * (q_nom - q.template tail<nj>()) - kd * v.template tail<nj>();
}

// ---- the paper's tasks as task types (task_context.hpp), in TaskId order --------

namespace builtin {

/// Eq. 35 (corrected): the floating-base rows of the equations of motion (6 rows).
template <class ModelT>
struct DynamicConsistency {
  static constexpr TaskId kId = TaskId::DynamicConsistency;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 6, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    dynamicConsistencyTask(c.data, c.contacts, t);
  }
};

/// Eq. 36: joint torques of eq. 32 within +-torque_limit_scale tau_max (N m; nj rows).
template <class ModelT>
struct TorqueLimits {
  static constexpr TaskId kId = TaskId::TorqueLimits;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 0, kRowsIn = ModelT::nj;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    torqueLimitTask(c.data, c.contacts, typename ModelT::JointVector(c.config.torque_limit_scale * c.model.tau_max), t);
  }
};

/// Eq. 37: the friction pyramid of eq. 26 and f_min <= f_z <= f_max per stance foot.
template <class ModelT>
struct ContactForceLimits {
  static constexpr TaskId kId = TaskId::ContactForceLimits;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 0, kRowsIn = FrictionPyramid::kRows * ModelT::kLegs;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    contactForceLimitTask(ModelT::nv, c.contacts, c.config.mu, c.config.f_min, c.config.f_max, t);
  }
};

/// Eqs. 38-39: stance feet do not accelerate (3 rows per stance foot, world).
template <class ModelT>
struct ContactMotion {
  static constexpr TaskId kId = TaskId::ContactMotion;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 3 * ModelT::kLegs, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    contactMotionTask(c.data, c.contacts, t);
  }
};

/// Eqs. 41-43 on the CoM: acceleration = reference + PD (world rows, gains WbcGains::com_*).
template <class ModelT>
struct ComPosition {
  static constexpr TaskId kId = TaskId::ComPosition;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 3, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    const WbcGains& g = c.config.gains;
    comPositionTask(c.data, c.contacts, c.ref.com_pos, c.ref.com_vel, c.ref.com_acc, g.com_kp, g.com_kd, t);
  }
};

/// Eqs. 44-46: base angular acceleration = reference + PD on the SO(3) error (world rows, gains WbcGains::ori_*).
template <class ModelT>
struct BaseOrientation {
  static constexpr TaskId kId = TaskId::BaseOrientation;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 3, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    const WbcGains& g = c.config.gains;
    baseOrientationTask<ModelT>(c.data, c.contacts, c.v, c.ref.R, c.ref.omega, c.ref.omega_dot, g.ori_kp, g.ori_kd, t);
  }
};

/// Eqs. 41-43 on the swing feet (3 world rows per swing foot, gains WbcGains::swing_*).
template <class ModelT>
struct SwingFootPosition {
  static constexpr TaskId kId = TaskId::SwingFootPosition;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 3 * ModelT::kLegs, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    const WbcGains& g = c.config.gains;
    swingFootTask(c.data, c.contacts, c.ref.foot_pos, c.ref.foot_vel, c.ref.foot_acc, g.swing_kp, g.swing_kd, t);
  }
};

/// Eq. 40: stance forces = the planner's forces (N, world; 3 rows per stance foot).
template <class ModelT>
struct ContactForceRegularisation {
  static constexpr TaskId kId = TaskId::ContactForceRegularisation;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = 3 * ModelT::kLegs, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    contactForceRegularisationTask(ModelT::nv, c.contacts, c.ref.force, t);
  }
};

/// Eq. 47: joint accelerations towards the nominal posture (nj rows, gains WbcGains::posture_*).
template <class ModelT>
struct Posture {
  static constexpr TaskId kId = TaskId::Posture;  ///< its TaskId (index in WbcConfig::tasks)
  static constexpr const char* kName = toString(kId);  ///< name in reports
  ///@{
  static constexpr int kRowsEq = ModelT::nj, kRowsIn = 0;  ///< most equality / inequality rows it writes
  ///@}
  /// Write this tick's rows on z (contract: task_context.hpp).
  template <class Rows>
  void fill(const TaskContext<ModelT>& c, Rows& t) const {
    postureTask<ModelT>(c.contacts, c.q, c.v, c.config.q_nominal, c.config.gains.posture_kp, c.config.gains.posture_kd, t);
  }
};

}  // namespace builtin

// ---- eq. 32 ------------------------------------------------------------------------

/// Joint torques from the solution, eq. 32: tau = M_a vdot + h_a - J_ca^T lambda.
template <class ModelT, int Legs, class ZVec>
typename ModelT::JointVector jointTorques(const Data<ModelT>& d, const ContactSet<Legs>& cs, const ZVec& z) {
  constexpr int nv = ModelT::nv, nj = ModelT::nj;
  typename ModelT::JointVector tau = d.h.template tail<nj>();
  tau.noalias() += d.M.template bottomRows<nj>() * z.head(nv);
  for (int k = 0; k < cs.count; ++k)
    tau.noalias() -= d.J_foot[cs.legs[k]].template rightCols<nj>().transpose() * z.template segment<3>(nv + 3 * k);
  return tau;
}

}  // namespace quadctl::wbc
