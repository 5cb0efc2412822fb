#pragma once
// Start-up and shutdown postures: PostureTransition<ModelT> moves the joints
// from where they are to a goal posture with a joint PD whose gains are
// ramped, so the commanded torque starts (or ends) at zero and changes
// smoothly -- no torque spike when the motors are switched on (a user
// complaint with other stacks: 35 N m at start-up).
//
//   stand up (from lying):           lie down (from standing):
//     [0, T_ramp]   q_des = q_start     [0, T_move]   q_des: q_start -> q_goal
//                   kp, kd: 0 -> K                    tau_ff: tau_start -> 0
//     [.., +T_move] q_des: q_start ->   [.., +T_ramp] q_des = q_goal
//                   q_goal, tau_ff:                   kp, kd: K -> 0 (kd to the damping kd)
//                   0 -> tau_stand
//     [.., +T_hold] hold q_goal         then done (the caller goes passive)
//
// The posture path is a quintic smoothstep s(tau) (zero velocity and
// acceleration at both ends); v_des is its time derivative. tau_ff is the
// static standing torque at the nominal posture (standingTorque: each foot
// carrying m g / legs, plus the legs' gravity), scaled by s, so the PD only
// corrects the residual. The torque change per tick is bounded by the gain
// ramp rate times the tracking error plus K times the posture step: see
// tests/control/test_pipeline.cpp for the asserted bound.
#include <algorithm>
#include <cmath>

#include "quadctl/control/joint_command.hpp"
#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/rnea.hpp"
#include "quadctl/model/configuration.hpp"

namespace quadctl::control {

/// Timing, gains and the lying posture of the start-up / shutdown transitions.
template <int JointsPerLeg>
struct StartupConfig {
  using LegVec = Eigen::Matrix<double, JointsPerLeg, 1>;  ///< one leg's joints (rad)
  double ramp_time = 0.4;    ///< s, gain ramp (start of stand-up, end of lie-down)
  double move_time = 1.2;    ///< s, posture interpolation
  double hold_time = 0.3;    ///< s, hold at the nominal posture before the hand-over
  double handover_time = 0.3;  ///< s, linear blend from the posture PD to the Controller (and back)
  LegGains<JointsPerLeg> gains = LegGains<JointsPerLeg>::constant(80.0, 3.0);  ///< posture PD
  /// Lying posture per leg: legs folded under the body (A1: calf near its lower limit).
  LegVec q_lie = LegVec::Zero();
  StartupConfig() {
    if constexpr (JointsPerLeg == 3) q_lie << 0.0, 1.15, -2.65;
  }
};

/// Quintic smoothstep: 0 -> 1 on [0, 1] with zero first and second derivatives at the ends.
inline double smoothstep5(double x, double* dx = nullptr) {
  x = std::clamp(x, 0.0, 1.0);
  if (dx) *dx = 30.0 * x * x * (x - 1.0) * (x - 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

/// Static joint torques standing level at q (base pose in q), each foot
/// carrying total mass * g / legs vertically: tau = g_j(q) - J_j' F.
template <class ModelT>
typename ModelT::JointVector standingTorque(const ModelT& model, const typename ModelT::ConfigVector& q) {
  Data<ModelT> d;
  gravityTerm(model, d, q);
  computeFootJacobians(model, d);
  typename ModelT::JointVector tau = d.g.template tail<ModelT::nj>();
  const Vec3 F = -model.gravity * model.totalMass() / ModelT::kLegs;
  for (int l = 0; l < ModelT::kLegs; ++l)
    tau -= (d.J_foot[l].transpose() * F).template tail<ModelT::nj>();
  for (int i = 0; i < ModelT::nj; ++i) tau[i] = std::clamp(tau[i], -model.tau_max[i], model.tau_max[i]);
  return tau;
}

/// Stand-up or lie-down with ramped gains and a quintic posture path (file
/// comment): the torque starts and ends smoothly. Heap-free.
template <class ModelT>
class PostureTransition {
 public:
  static constexpr int nj = ModelT::nj;  ///< joints
  static constexpr int J = ModelT::kJointsPerLeg;  ///< joints per leg
  using JointVector = typename ModelT::JointVector;  ///< per joint
  using Config = StartupConfig<J>;  ///< timing and gains
  /// StandUp: gains up, then move; LieDown: move, then gains down.
  enum class Kind : int { StandUp = 0, LieDown };

  /// Starts a transition at the measured joints q_start.
  void begin(Kind kind, const JointVector& q_start, const JointVector& q_goal, const JointVector& tau_start,
             const JointVector& tau_goal, const Config& cfg) {
    kind_ = kind;
    q0_ = q_start;
    q1_ = q_goal;
    tau0_ = tau_start;
    tau1_ = tau_goal;
    cfg_ = cfg;
    t_ = 0.0;
    active_ = true;
  }

  /// The command at the current elapsed time, then advance by dt. Returns
  /// true while the transition runs (its last command included).
  bool step(double dt, JointCommand<nj>& cmd, const JointVector& kd_floor) {
    if (!active_) return false;
    const double Tr = std::max(cfg_.ramp_time, 1e-9), Tm = std::max(cfg_.move_time, 1e-9);
    double gain = 1.0, s = 0.0, ds = 0.0;
    if (kind_ == Kind::StandUp) {
      gain = smoothstep5(t_ / Tr);
      if (t_ > Tr) s = smoothstep5((t_ - Tr) / Tm, &ds), ds /= Tm;
    } else {
      s = smoothstep5(t_ / Tm, &ds);
      ds /= Tm;
      if (t_ > Tm) gain = 1.0 - smoothstep5((t_ - Tm) / Tr), ds = 0.0;
    }
    cmd.q_des = q0_ + s * (q1_ - q0_);
    cmd.v_des = ds * (q1_ - q0_);
    cmd.tau_ff = tau0_ + s * (tau1_ - tau0_);
    if (kind_ == Kind::LieDown) cmd.tau_ff *= gain;  // the torque leaves with the gains
    for (int l = 0; l < ModelT::kLegs; ++l) {
      cmd.kp.template segment<J>(J * l) = gain * cfg_.gains.kp;
      Eigen::Matrix<double, J, 1> floor = Eigen::Matrix<double, J, 1>::Zero();
      if (kind_ == Kind::LieDown) floor = kd_floor.template segment<J>(J * l);
      cmd.kd.template segment<J>(J * l) = (gain * cfg_.gains.kd).cwiseMax(floor);
    }
    t_ += dt;
    const double total = Tr + Tm + (kind_ == Kind::StandUp ? cfg_.hold_time : 0.0);
    if (t_ > total + 1e-12) active_ = false;
    return true;
  }

  bool active() const { return active_; }  ///< a transition is running
  double elapsed() const { return t_; }  ///< s since begin()
  Kind kind() const { return kind_; }  ///< the running (or last) transition

 private:
  Kind kind_ = Kind::StandUp;
  JointVector q0_ = JointVector::Zero(), q1_ = JointVector::Zero();
  JointVector tau0_ = JointVector::Zero(), tau1_ = JointVector::Zero();
  Config cfg_;
  double t_ = 0.0;
  bool active_ = false;
};

/// Linear blend of two joint commands (every field), alpha in [0, 1]: the
/// applied torque is continuous in alpha (bilinear in kp and q_des).
template <int Nj>
void blendJointCommands(const JointCommand<Nj>& a, const JointCommand<Nj>& b, double alpha, JointCommand<Nj>& out) {
  alpha = std::clamp(alpha, 0.0, 1.0);
  out.q_des = (1.0 - alpha) * a.q_des + alpha * b.q_des;
  out.v_des = (1.0 - alpha) * a.v_des + alpha * b.v_des;
  out.tau_ff = (1.0 - alpha) * a.tau_ff + alpha * b.tau_ff;
  out.kp = (1.0 - alpha) * a.kp + alpha * b.kp;
  out.kd = (1.0 - alpha) * a.kd + alpha * b.kd;
}

}  // namespace quadctl::control
