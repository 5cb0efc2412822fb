#pragma once
// LowCommand<Legs, J>: the per-joint hybrid command a motor driver closes
// (paper eq. 61): tau = kp (q_des - q) + kd (dq_des - dq) + tau_ff, the
// record every deployed stack sends (Unitree's MotorCmd, legged_control's
// HybridJointHandle::setCommand). Same layer and conventions as low_state.hpp.
#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace quadctl::robot {

/// What the motors should do with the command (Unitree: mode 0x0A servo, 0x00 off).
enum class MotorMode : int {
  Off = 0,     ///< motors unpowered (free-wheeling); the command is ignored
  Servo,       ///< the hybrid command applies
};

/// The hybrid per-joint command sent to the motor drivers (eq. 61), the output
/// of control::Pipeline.
template <int Legs, int JointsPerLeg>
struct LowCommand {
  static constexpr int kLegs = Legs;  ///< legs
  static constexpr int kJointsPerLeg = JointsPerLeg;  ///< joints per leg
  static constexpr int nj = Legs * JointsPerLeg;  ///< joints
  using JointVector = Eigen::Matrix<double, nj, 1>;  ///< per joint, order of model.hpp

  std::uint64_t sequence = 0;  ///< the LowState::sequence this command answers
  MotorMode mode = MotorMode::Servo;  ///< Off: the drivers ignore the other fields
  JointVector q_des = JointVector::Zero();   ///< rad
  JointVector dq_des = JointVector::Zero();  ///< rad/s
  JointVector kp = JointVector::Zero();      ///< N m / rad
  JointVector kd = JointVector::Zero();      ///< N m s / rad
  JointVector tau_ff = JointVector::Zero();  ///< N m

  /// Eq. 61 at a joint state: what the driver applies (before its saturation).
  JointVector torque(const JointVector& q, const JointVector& dq) const {
    return kp.cwiseProduct(q_des - q) + kd.cwiseProduct(dq_des - dq) + tau_ff;
  }
  /// Every field finite (a command safe to send).
  bool allFinite() const {
    return q_des.allFinite() && dq_des.allFinite() && kp.allFinite() && kd.allFinite() && tau_ff.allFinite();
  }
};

}  // namespace quadctl::robot
