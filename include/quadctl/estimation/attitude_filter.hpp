#pragma once
// AttitudeFilter: base orientation from a 6-axis IMU, the explicit
// complementary filter of Mahony, Hamel and Pflimlin (IEEE TAC 2008):
//
//   v_hat = R' e_z                    expected direction of the specific force (body)
//   e     = (a / |a|) x v_hat         tilt error seen by the accelerometer
//   w     = gyro - b + kp c e         c: accelerometer trust, 0 when |a| is far from g
//   b'    = -ki c e                   gyro bias (integral term), clamped to max_bias
//   q    <- q * exp(w dt)             (body-frame increment)
//
// Roll and pitch converge to the accelerometer's gravity direction; yaw is
// unobservable without a magnetometer, so a yaw gyro bias integrates into a
// yaw drift (reported by the estimator's users, not corrected). With
// kp = ki = 0 the filter is plain gyro integration.
// When the IMU reports its own quaternion, setFromImu() takes it instead
// (the gyro bias of the rate output is then held at its calibrated value).
// Heap-free, noexcept.
#include <algorithm>
#include <cmath>

#include "quadctl/spatial/so3.hpp"

namespace quadctl::estimation {

/// Gains and gates of the Mahony filter (file comment).
struct AttitudeFilterParams {
  double kp = 1.0;            ///< 1/s, proportional gain on the tilt error
  double ki = 0.02;           ///< 1/s^2, gyro-bias gain
  double gravity = 9.81;      ///< m/s^2
  double accel_gate = 0.2;    ///< | |a|/g - 1 | above which the accelerometer is ignored (linearly faded)
  double max_bias = 0.2;      ///< rad/s, bias estimate clamp
};

/// Mahony complementary filter: base orientation (base -> world) from gyro and
/// accelerometer, both in the base (IMU) frame.
class AttitudeFilter {
 public:
  AttitudeFilterParams params;  ///< may be changed between updates

  explicit AttitudeFilter(const AttitudeFilterParams& p = AttitudeFilterParams()) noexcept : params(p) {}  ///< Identity attitude, zero bias.

  /// Restart at attitude q (base -> world) with a gyro bias (rad/s, base frame).
  void reset(const Quat& q = Quat::Identity(), const Vec3& gyro_bias = Vec3::Zero()) noexcept {
    q_ = q.normalized();
    b_ = gyro_bias;
    w_body_.setZero();
    trust_ = 0.0;
  }

  /// Initial tilt from one accelerometer sample at rest (yaw = 0).
  void alignToGravity(const Vec3& accel) noexcept {
    if (!accel.allFinite() || accel.norm() < 1e-6) return;
    const Vec3 up_body = accel.normalized();  // R' e_z
    q_ = quatFromTwoVectors(up_body, Vec3::UnitZ());  // rotates body "up" onto world up
  }

  /// One Mahony step. Returns false (state kept) on non-finite input.
  bool update(const Vec3& gyro, const Vec3& accel, double dt) noexcept {
    if (!gyro.allFinite() || !accel.allFinite() || !(dt > 0.0)) return false;
    const double an = accel.norm();
    Vec3 e = Vec3::Zero();
    trust_ = 0.0;
    if (an > 1e-6 && params.accel_gate > 0.0) {
      trust_ = std::clamp(1.0 - std::abs(an / params.gravity - 1.0) / params.accel_gate, 0.0, 1.0);
      const Vec3 v_hat = q_.conjugate() * Vec3::UnitZ();
      e = (accel / an).cross(v_hat);
    }
    b_ -= params.ki * trust_ * dt * e;
    for (int i = 0; i < 3; ++i) b_[i] = std::clamp(b_[i], -params.max_bias, params.max_bias);
    w_body_ = gyro - b_;
    const Vec3 w = w_body_ + params.kp * trust_ * e;
    q_ = (q_ * Quat(expSO3(w * dt))).normalized();
    return true;
  }

  /// The IMU's own attitude (base -> world); the rate output is gyro - bias.
  bool setFromImu(const Quat& q_imu, const Vec3& gyro) noexcept {
    const double n = q_imu.norm();
    if (!q_imu.coeffs().allFinite() || !gyro.allFinite() || std::abs(n - 1.0) > 0.1) return false;
    q_ = Quat(q_imu.coeffs() / n);
    w_body_ = gyro - b_;
    trust_ = 0.0;
    return true;
  }

  /// Gyro bias from a stationary average (e.g. while the robot lies still).
  void setGyroBias(const Vec3& b) noexcept { b_ = b; }

  const Quat& quaternion() const noexcept { return q_; }  ///< attitude, base -> world
  Mat3 rotation() const noexcept { return q_.toRotationMatrix(); }  ///< attitude as R, base -> world
  const Vec3& gyroBias() const noexcept { return b_; }  ///< rad/s, estimated gyro bias, base frame
  const Vec3& angularVelocityBody() const noexcept { return w_body_; }  ///< rad/s, gyro - bias, base frame (what an IMU measures)
  Vec3 angularVelocityWorld() const noexcept { return q_ * w_body_; }  ///< rad/s, R (gyro - bias), world frame (the omega of v)
  double accelTrust() const noexcept { return trust_; }  ///< accelerometer weight c of the last update, in [0, 1]

 private:
  Quat q_ = Quat::Identity();
  Vec3 b_ = Vec3::Zero();
  Vec3 w_body_ = Vec3::Zero();
  double trust_ = 0.0;
};

}  // namespace quadctl::estimation
