#pragma once
// Model<Legs, JointsPerLeg>: an immutable floating-base legged robot.
//
// Tree: one floating base; each leg is a serial chain of revolute joints
// hanging off the base, ending in a point foot.  Joint (and moving body)
// index i = leg * JointsPerLeg + k, k = 0 nearest the base.  Body i is the
// link moved by joint i; its frame is the joint frame (axis through origin).
//
// Configuration convention (the one place it is defined, see
// configuration.hpp for integrate/difference):
//   q = [ p_base (world, 3) | quat_base (x, y, z, w), base->world | joints ]
//   v = [ v_base: linear velocity of the base origin, world frame (3)
//       | w_base: angular velocity of the base, world frame (3)
//       | joint rates ]
//   vdot = d/dt v, so vdot[0:3] is the classical acceleration of the base
//   origin and vdot[3:6] the angular acceleration, both in world.
//   Generalised forces dual to v: [force on base (world) | moment about the
//   base origin (world) | joint torques].
// Legs are ordered as the paper's feet: FL, FR, RL, RR for a quadruped.
#include <array>
#include "quadctl/spatial/inertia.hpp"

namespace quadctl {

/// A floating-base robot with Legs serial legs of JointsPerLeg revolute joints
/// (conventions of q, v and the indices: this file's comment and docs/api.md).
/// Built once (loadUrdf, io/urdf.hpp), then read-only.
template <int Legs, int JointsPerLeg>
struct Model {
  static_assert(Legs >= 1 && JointsPerLeg >= 1, "a legged robot needs legs with joints");
  static constexpr int kLegs = Legs;  ///< number of legs (feet)
  static constexpr int kJointsPerLeg = JointsPerLeg;  ///< revolute joints per leg
  static constexpr int nj = Legs * JointsPerLeg;  ///< actuated joints
  static constexpr int nv = 6 + nj;               ///< velocity dimension
  static constexpr int nq = 7 + nj;               ///< configuration dimension

  using ConfigVector = Eigen::Matrix<double, nq, 1>;  ///< q = [p world (m), quat xyzw base -> world, joints (rad)]
  using TangentVector = Eigen::Matrix<double, nv, 1>;  ///< v = [v_base world (m/s), omega world (rad/s), qd (rad/s)]; also vdot and generalised forces
  using JointVector = Eigen::Matrix<double, nj, 1>;  ///< one value per joint, order of model.hpp (leg by leg, hip first)
  using MassMatrix = Eigen::Matrix<double, nv, nv>;  ///< M(q) on the v of this convention
  using Jacobian3 = Eigen::Matrix<double, 3, nv>;  ///< world-aligned linear (or angular) Jacobian: J v in world
  using Jacobian6 = Eigen::Matrix<double, 6, nv>;  ///< world-aligned [linear; angular] Jacobian

  Inertia base_inertia;                      ///< in the base frame
  std::array<SE3, nj> joint_placement;       ///< joint frame in its parent's frame at q = 0 (m)
  std::array<Vec3, nj> joint_axis;           ///< unit axis in the joint frame
  std::array<Inertia, nj> body_inertia;      ///< in the joint (body) frame
  std::array<Vec3, Legs> foot_offset;        ///< m, foot point in the frame of the leg's last body (footBody)
  double foot_radius = 0.0;                  ///< m, contact sphere radius (0: a point)

  JointVector q_min = JointVector::Constant(-1e10);  ///< rad, lower joint limit (default: none)
  JointVector q_max = JointVector::Constant(1e10);  ///< rad, upper joint limit (default: none)
  JointVector v_max = JointVector::Constant(1e10);  ///< rad/s, joint speed limit (default: none)
  JointVector tau_max = JointVector::Constant(1e10);  ///< N m, joint torque limit (eq. 36; default: none)
  /// Actuator model (what the rigid bodies leave out), per joint: viscous
  /// damping (N m s/rad) and Coulomb friction (N m) from the URDF's
  /// `<dynamics damping friction>`, used by the joint command's friction
  /// compensation; armature (kg m^2) = reflected rotor inertia N^2 I_rotor,
  /// added to M's joint diagonal by crba (URDF has no tag for it: set it
  /// after loading).
  JointVector damping = JointVector::Zero();  ///< N m s/rad, viscous damping per joint
  JointVector friction = JointVector::Zero();  ///< N m, Coulomb friction per joint (see damping)
  JointVector armature = JointVector::Zero();  ///< kg m^2, reflected rotor inertia per joint (see damping)

  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< m/s^2, world frame

  /// Leg of joint (or body) i.
  static constexpr int leg(int joint) { return joint / JointsPerLeg; }
  /// Joint index of the k-th joint (k = 0 at the hip) of a leg.
  static constexpr int jointIndex(int leg, int k) { return leg * JointsPerLeg + k; }
  /// The last body of a leg, the one that carries the foot.
  static constexpr int footBody(int leg) { return leg * JointsPerLeg + JointsPerLeg - 1; }
  /// Parent body of joint i: -1 is the base.
  static constexpr int parent(int joint) { return joint % JointsPerLeg == 0 ? -1 : joint - 1; }
  /// Velocity index of joint i.
  static constexpr int vIndex(int joint) { return 6 + joint; }

  /// kg, base plus every link.
  double totalMass() const {
    double m = base_inertia.m;
    for (const auto& I : body_inertia) m += I.m;
    return m;
  }

  /// Position of the first joint of each leg (the hip) in the base frame.
  Vec3 hipPosition(int l) const { return joint_placement[jointIndex(l, 0)].p; }
};

}  // namespace quadctl
