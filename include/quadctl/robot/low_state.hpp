#pragma once
// LowState<Legs, J>: what a quadruped's low-level interface reports every
// tick (the record every deployed stack exposes: Unitree's LowState,
// legged_control's HybridJointHandle + ImuSensorHandle, Quad-SDK's
// HardwareInterface): joint encoders and estimated torques, the IMU, foot
// force sensors, and a stamp that tells a new sample from a repeated one.
//
// Layer: robot/ sits below control/ and estimation/ and depends on Eigen
// only (plus math); it is the boundary record between a robot SDK (or a
// simulator) and quadctl::control::Pipeline. docs/robot_interface.md maps
// Unitree's fields onto it.
//
// Conventions (those of model.hpp): joints ordered leg by leg, k = 0 nearest
// the base; IMU values in the IMU frame, which is assumed aligned with the
// base frame (rotate upstream otherwise); quaternion base -> world.
#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace quadctl::robot {

/// One sample of a robot's low-level state (file comment): joints, IMU in the
/// base frame, foot forces. The input of control::Pipeline.
template <int Legs, int JointsPerLeg>
struct LowState {
  static constexpr int kLegs = Legs;  ///< legs
  static constexpr int kJointsPerLeg = JointsPerLeg;  ///< joints per leg
  static constexpr int nj = Legs * JointsPerLeg;  ///< joints
  using JointVector = Eigen::Matrix<double, nj, 1>;  ///< per joint, order of model.hpp
  using Vec3 = Eigen::Matrix<double, 3, 1>;  ///< 3-vector (frame per field)
  using Vec4 = Eigen::Matrix<double, 4, 1>;  ///< quaternion coefficients (x, y, z, w)

  // Stamp. A sample whose sequence AND time equal the previous one's is a
  // repeat (the transport re-delivered its buffer): the watchdog counts it as
  // no new state.
  std::uint64_t sequence = 0;  ///< incremented by the transport per new sample
  double time = 0.0;           ///< s, the robot's clock at sampling

  // Joints.
  JointVector q = JointVector::Zero();        ///< rad, encoders
  JointVector dq = JointVector::Zero();       ///< rad/s
  JointVector tau_est = JointVector::Zero();  ///< N m, motor-current torque estimate (0 if none)

  // IMU (base frame).
  bool has_quaternion = true;      ///< the IMU's own attitude estimate is valid
  Vec4 quat = Vec4(0, 0, 0, 1);    ///< (x, y, z, w), base -> world; yaw drifts on a real IMU
  Vec3 gyro = Vec3::Zero();        ///< rad/s, angular velocity in the base frame
  Vec3 accel = Vec3(0, 0, 9.81);   ///< m/s^2, specific force in the base frame (at rest: R' (0, 0, +g))

  // Feet.
  bool has_foot_force = true;              ///< false: no sensors, forces come from tau_est
  std::array<double, Legs> foot_force{};   ///< N, normal force (sensor units converted upstream)
};

}  // namespace quadctl::robot
