#pragma once
// Hybrid joint command (paper Sect. 3.4, eqs. 59-61).
//
// From the WBC's optimal accelerations vdot* and torques tau* (eq. 32):
//   v_des = v_j + vdot*_j dt                         (eq. 59)
//   q_des = q_j + v_j dt + 1/2 vdot*_j dt^2          (eq. 60)
// and the joint drive applies (eq. 61, done by the motor / simulator)
//   tau = Kp (q_des - q) + Kd (v_des - qd) + tau_ff,   tau_ff = tau*.
// Kp and Kd are per joint, chosen per leg from the stance or swing gains.
// Joint friction compensation (not in the paper): the rigid-body torque
// tau* does not include the gearbox's friction, so
//   tau_ff = tau* + c (D w + Fc tanh(w / v_c) + dI vdot)
// with D, Fc the model's <dynamics> damping and friction (or the identified
// ones), dI the identified armature error (the WBC's vdot at the plant's
// rotor inertia instead of the model's; 0 without identification), c the
// compensation fraction (JointGainConfig::friction_compensation) and w the
// reference joint velocity (referenceJointVelocity below: what the planned
// base and swing-foot motion asks of each joint). A velocity from the
// reference, not v_des = v + vdot dt, because v_des is the measured velocity
// plus one tick: feeding D v_des forward is positive velocity feedback, and a
// D larger than the robot's own damping minus Kd destabilises the stance
// legs. From the reference, a wrong D costs tracking, never stability. The
// tanh keeps the Coulomb term continuous through zero velocity.
// q_des, v_des and tau_ff are clamped to the model's joint limits.
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

namespace quadctl::control {

/// The hybrid joint command of eqs. 59-61, per joint in the order of model.hpp:
/// the motor applies tau = kp (q_des - q) + kd (v_des - qd) + tau_ff.
template <int Nj>
struct JointCommand {
  using JointVector = Eigen::Matrix<double, Nj, 1>;  ///< per joint
  JointVector q_des = JointVector::Zero();  ///< rad, desired joint angles (eq. 60)
  JointVector v_des = JointVector::Zero();  ///< rad/s, desired joint rates (eq. 59)
  JointVector tau_ff = JointVector::Zero();  ///< N m, feed-forward torque: tau* of eq. 32 plus friction compensation, within tau_max
  JointVector kp = JointVector::Zero();  ///< N m/rad, position gain
  JointVector kd = JointVector::Zero();  ///< N m s/rad, velocity gain

  /// Eq. 61 at the measured joint state.
  JointVector torque(const JointVector& q, const JointVector& qd) const {
    return kp.cwiseProduct(q_des - q) + kd.cwiseProduct(v_des - qd) + tau_ff;
  }
  /// Every field finite (a command safe to send).
  bool allFinite() const {
    return q_des.allFinite() && v_des.allFinite() && tau_ff.allFinite() && kp.allFinite() && kd.allFinite();
  }
};

/// Gains of one leg's joints (k = 0 nearest the base: hip, thigh, calf on the A1).
template <int JointsPerLeg>
struct LegGains {
  using Vec = Eigen::Matrix<double, JointsPerLeg, 1>;  ///< one leg's joints
  Vec kp = Vec::Zero();  ///< N m/rad per joint of the leg
  Vec kd = Vec::Zero();  ///< N m s/rad per joint of the leg
  /// The same kp (N m/rad) and kd (N m s/rad) on every joint of the leg.
  static LegGains constant(double kp, double kd) {
    LegGains g;
    g.kp.setConstant(kp);
    g.kd.setConstant(kd);
    return g;
  }
};

/// Joint gains for stance legs, swing legs and the damping (safe) mode.
/// Defaults: a stance leg is torque-controlled (its position is fixed by the
/// contact; a stiff Kp would fight the WBC), a light Kd; a swing leg gets a
/// moderate PD around the one-tick prediction of eq. 60, which stiffens it
/// against model error between ticks; damping: Kp = 0, Kd only.
template <int JointsPerLeg>
struct JointGainConfig {
  LegGains<JointsPerLeg> stance = LegGains<JointsPerLeg>::constant(0.0, 1.0);  ///< legs in stance
  LegGains<JointsPerLeg> swing = LegGains<JointsPerLeg>::constant(25.0, 1.0);  ///< legs in swing
  LegGains<JointsPerLeg> damping = LegGains<JointsPerLeg>::constant(0.0, 2.0);  ///< the damping (safe) mode
  double friction_compensation = 1.0;  ///< c: fraction of the model's joint friction fed forward (0: off)
  double coulomb_velocity = 0.05;      ///< v_c, rad/s: width of the Coulomb term's tanh
};

/// Reference joint velocity w of every leg: the joint velocity that moves
/// the base with the reference twist (com_vel, omega; the CoM velocity stands
/// in for the base origin's) while each stance foot stays still and each
/// swing foot follows its reference velocity:
///   J_l w_l = v_foot_ref - J_b,l [v_ref; omega_ref]
/// with J_foot = [J_b,l  J_l] (world frame, v = [v_lin; omega] world). A
/// damped least-squares solve (mu) keeps a straight leg finite. Needs
/// data.J_foot (computeAllTerms).
template <class ModelT, class DataT, class RefT>
void referenceJointVelocity(const ModelT& model, const DataT& data, const RefT& ref, double mu,
                            typename ModelT::JointVector& w) {
  constexpr int J = ModelT::kJointsPerLeg;
  Eigen::Matrix<double, 6, 1> twist;
  twist << ref.com_vel, ref.omega;
  for (int l = 0; l < ModelT::kLegs; ++l) {
    Eigen::Matrix<double, 3, 1> rhs = -data.J_foot[l].template leftCols<6>() * twist;
    if (!ref.stance[l]) rhs += ref.foot_vel[l];
    const Eigen::Matrix<double, 3, J> Jl = data.J_foot[l].template block<3, J>(0, 6 + l * J);
    Eigen::Matrix<double, J, J> A = Jl.transpose() * Jl;
    A.diagonal().array() += mu;
    w.template segment<J>(l * J) = A.ldlt().solve(Jl.transpose() * rhs);
  }
  for (int i = 0; i < ModelT::nj; ++i) w[i] = std::clamp(w[i], -model.v_max[i], model.v_max[i]);
}

/// Eqs. 59-61: fills cmd from the measured (q, v), the WBC's vdot and tau,
/// the stance flags and dt. ModelT supplies sizes and joint limits. w_ref is
/// the reference joint velocity of the friction feed-forward
/// (referenceJointVelocity); nullptr uses v_des. damping, coulomb: the
/// joint friction to compensate (e.g. estimation/joint_friction_estimator.hpp);
/// nullptr uses the model's `<dynamics>`. armature_error: the plant's
/// reflected rotor inertia minus the model's, fed forward as dI * vdot (the
/// WBC solved with the model's); nullptr: none.
template <class ModelT>
void hybridJointCommand(const ModelT& model, const typename ModelT::ConfigVector& q,
                        const typename ModelT::TangentVector& v, const typename ModelT::TangentVector& vdot,
                        const typename ModelT::JointVector& tau, const std::array<bool, ModelT::kLegs>& stance,
                        const JointGainConfig<ModelT::kJointsPerLeg>& gains, double dt, JointCommand<ModelT::nj>& cmd,
                        const typename ModelT::JointVector* w_ref = nullptr,
                        const typename ModelT::JointVector* damping = nullptr,
                        const typename ModelT::JointVector* coulomb = nullptr,
                        const typename ModelT::JointVector* armature_error = nullptr) {
  constexpr int nj = ModelT::nj, J = ModelT::kJointsPerLeg;
  const auto qj = q.template tail<nj>();
  const auto vj = v.template tail<nj>();
  const auto aj = vdot.template tail<nj>();
  for (int i = 0; i < nj; ++i) {
    const double vd = vj[i] + aj[i] * dt;                               // eq. 59
    const double qd = qj[i] + vj[i] * dt + 0.5 * aj[i] * dt * dt;        // eq. 60
    cmd.v_des[i] = std::clamp(vd, -model.v_max[i], model.v_max[i]);
    cmd.q_des[i] = std::clamp(qd, model.q_min[i], model.q_max[i]);
    const double w = w_ref ? (*w_ref)[i] : cmd.v_des[i];
    const double D = damping ? (*damping)[i] : model.damping[i];
    const double Fc = coulomb ? (*coulomb)[i] : model.friction[i];
    const double inertia = armature_error ? (*armature_error)[i] * aj[i] : 0.0;
    const double friction = D * w + Fc * std::tanh(w / gains.coulomb_velocity);
    cmd.tau_ff[i] =
        std::clamp(tau[i] + gains.friction_compensation * (friction + inertia), -model.tau_max[i], model.tau_max[i]);
  }
  for (int l = 0; l < ModelT::kLegs; ++l) {
    const LegGains<J>& g = stance[l] ? gains.stance : gains.swing;
    cmd.kp.template segment<J>(l * J) = g.kp;
    cmd.kd.template segment<J>(l * J) = g.kd;
  }
}

/// The damping (safe) command: Kp = 0, Kd = gains.damping.kd, v_des = 0,
/// q_des = q_hold, tau_ff = tau_ff (gravity compensation or zero).
template <class ModelT>
void dampingJointCommand(const typename ModelT::JointVector& q_hold, const typename ModelT::JointVector& tau_ff,
                         const JointGainConfig<ModelT::kJointsPerLeg>& gains, JointCommand<ModelT::nj>& cmd) {
  constexpr int J = ModelT::kJointsPerLeg;
  cmd.q_des = q_hold;
  cmd.v_des.setZero();
  cmd.tau_ff = tau_ff;
  cmd.kp.setZero();
  for (int l = 0; l < ModelT::kLegs; ++l) cmd.kd.template segment<J>(l * J) = gains.damping.kd;
}

}  // namespace quadctl::control
