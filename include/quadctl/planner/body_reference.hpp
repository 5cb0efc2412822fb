#pragma once
// Body motion reference (paper Sect. 2.2, eqs. 6-9).
//
// The commanded twist (v_cmd in the heading frame, w_cmd in the reference's
// body frame; the two agree for a level body) is limited
// (speed per axis, acceleration per axis; non-finite commands are replaced
// by zero) and integrated on SO(3)/SE(3) with Exp:
//   R_{k+1} = R_k Exp(w dt)                                    (eq. 9)
//   heading pose H = (Rz(yaw), p):  H_{k+1} = H_k expSE3((0,0,w_z) dt, (v_x, v_y, 0) dt)
// The translation uses the heading (yaw-only) frame rather than the full R
// of eq. 6, so that commanded roll/pitch (body twisting, paper Sect. 4.1)
// neither tilts the walking direction nor lifts the body; for a level body
// both are the same, and the step is the exact SE(3) exponential, not the
// first-order eq. 7. The height is held at ground_height + nominal_height
// (v_cmd.z is ignored). Roll and pitch of the reference are kept within
// max_tilt. R is re-orthonormalised each tick by one Newton-Schulz step
// R <- R (3 I - R^T R) / 2 (two 3x3 products; exact-rotation fixed point).
// The reference is re-anchored to the measured state: the horizontal
// position is kept within reanchor_position of the measured CoM (a pushed
// robot drags it along instead of being pulled back the whole way: issue 9,
// a 20 N s kick displaces the A1 by 0.3 m and pulling that back with the
// position PD made the stance feet slip), and beyond reanchor_orientation
// (|Log(R_des^T R)|) the heading jumps to the measured yaw (the commanded
// roll/pitch are kept).
#include <algorithm>
#include <cmath>

#include "quadctl/spatial/se3.hpp"

namespace quadctl::planner {

/// Limits and anchoring of the body reference (units per field).
struct BodyReferenceParams {
  double nominal_height = 0.30;  ///< CoM height above the ground, m (A1 trot height)
  double ground_height = 0.0;    ///< world z of the (flat) ground
  Vec3 max_lin_vel = Vec3(1.5, 0.6, 0.0);   ///< |v_cmd| per heading axis, m/s (z: ignored)
  Vec3 max_ang_vel = Vec3(2.5, 2.5, 2.5);   ///< |w_cmd| per body axis, rad/s
  Vec3 max_lin_acc = Vec3(1.5, 1.5, 0.0);   ///< m/s^2 on the commanded velocity, per heading axis
  Vec3 max_ang_acc = Vec3(8.0, 8.0, 8.0);   ///< rad/s^2 per body axis (Sect. 4.1 swings -2..2 rad/s in 1 s)
  double max_tilt = 0.5;                    ///< |roll|, |pitch| of the reference, rad
  /// m, horizontal: the largest CoM position error the reference keeps. A
  /// robot pushed farther drags the reference along (it stays this far
  /// behind, on the line to the robot) instead of being pulled all the way
  /// back: after a push the planner's position PD asks for at most
  /// Kp * reanchor_position, which the stance can deliver without slipping.
  double reanchor_position = 0.10;
  double reanchor_orientation = 0.6;        ///< rad
};

/// Desired body motion, world frame unless noted.
struct BodyReferenceState {
  Vec3 pos = Vec3::Zero();        ///< CoM position
  Vec3 vel = Vec3::Zero();        ///< CoM velocity
  Vec3 acc = Vec3::Zero();        ///< CoM acceleration
  Mat3 R = Mat3::Identity();      ///< body -> world
  Vec3 omega = Vec3::Zero();      ///< angular velocity
  Vec3 omega_dot = Vec3::Zero();  ///< angular acceleration
  Vec3 v_body = Vec3::Zero();     ///< m/s, the limited linear command actually integrated, heading frame
  Vec3 w_body = Vec3::Zero();  ///< rad/s, the limited angular command actually integrated, body frame of R
};

/// What the last update() did to the command.
struct BodyReferenceFlags {
  bool command_clamped = false;   ///< a speed limit or the tilt limit cut the command
  bool accel_limited = false;     ///< the acceleration limit is ramping the command (normal operation)
  bool command_rejected = false;  ///< the command was not finite and was replaced by zero
  bool reanchored = false;        ///< the reference was moved towards the measured state this tick
};

/// The desired body motion of eqs. 6-9, integrated on SE(3) from the operator's
/// twist (file comment).
class BodyReference {
 public:
  explicit BodyReference(const BodyReferenceParams& p = BodyReferenceParams()) : p_(p) {}  ///< At the origin, level, at rest until reset().

  /// Start at the measured horizontal position and heading, level, at rest.
  void reset(const Vec3& p_meas, const Mat3& R_meas) {
    s_ = BodyReferenceState();
    const Vec3 p = finite(p_meas) ? p_meas : Vec3::Zero();
    s_.pos = Vec3(p.x(), p.y(), height());
    s_.R = finite(R_meas) ? rotZ(yawOf(R_meas)) : Mat3::Identity();
    flags_ = BodyReferenceFlags();
  }

  /// One tick. Non-finite measured values skip the re-anchoring check.
  void update(double dt, const Vec3& v_cmd, const Vec3& w_cmd, const Vec3& p_meas, const Mat3& R_meas) {
    flags_ = BodyReferenceFlags();
    if (!(dt > 0.0) || !std::isfinite(dt)) return;
    Vec3 v_t = v_cmd, w_t = w_cmd;
    if (!finite(v_t) || !finite(w_t)) {
      flags_.command_rejected = true;
      v_t.setZero();
      w_t.setZero();
    }
    v_t.z() = 0.0;
    const Vec3 v_prev = s_.v_body, w_prev = s_.w_body;
    s_.v_body = limit(v_prev, v_t, p_.max_lin_vel, p_.max_lin_acc * dt, flags_.command_clamped, flags_.accel_limited);
    s_.w_body = limit(w_prev, w_t, p_.max_ang_vel, p_.max_ang_acc * dt, flags_.command_clamped, flags_.accel_limited);

    // Heading-frame translation on SE(3), then orientation (eq. 9).
    const double yaw = yawOf(s_.R);
    const SE3 step = expSE3(Vec3(0.0, 0.0, s_.w_body.z() * dt), s_.v_body * dt);
    s_.pos += rotZ(yaw) * step.p;
    s_.pos.z() = height();
    Mat3 R = s_.R * expSO3(s_.w_body * dt);
    R = 0.5 * R * (3.0 * Mat3::Identity() - R.transpose() * R);

    // Tilt limit: project back and stop the roll/pitch motion (no feed-forward
    // of that stop: it is a saturation, not a planned acceleration).
    Vec3 w_dot = (s_.w_body - w_prev) / dt;
    const Vec3 rpy = rpyFromRotation(R);
    if (std::abs(rpy.x()) > p_.max_tilt || std::abs(rpy.y()) > p_.max_tilt) {
      const Vec3 c(std::clamp(rpy.x(), -p_.max_tilt, p_.max_tilt),
                   std::clamp(rpy.y(), -p_.max_tilt, p_.max_tilt), rpy.z());
      R = rotationFromRpy(c);
      s_.w_body.x() = s_.w_body.y() = 0.0;
      w_dot.x() = w_dot.y() = 0.0;
      flags_.command_clamped = true;
    }
    s_.R = R;

    // Re-anchor when the robot is far from the reference.
    if (finite(p_meas) && finite(R_meas)) {
      const Vec3 dp = p_meas - s_.pos;
      const double e = std::hypot(dp.x(), dp.y());
      if (e > p_.reanchor_position) {
        const double k = 1.0 - p_.reanchor_position / e;  // move by the excess, along dp
        s_.pos.x() += k * dp.x();
        s_.pos.y() += k * dp.y();
        flags_.reanchored = true;
      }
      if (logSO3(s_.R.transpose() * R_meas).norm() > p_.reanchor_orientation) {
        s_.R = rotZ(yawOf(R_meas) - yawOf(s_.R)) * s_.R;
        flags_.reanchored = true;
      }
    }

    // World-frame derivatives: v = Rz v_b (heading frame), w = R w_b,
    // d/dt(R w_b) = R w_b' since w_b x w_b = 0.
    const Mat3 Rz = rotZ(yawOf(s_.R));
    s_.vel = Rz * s_.v_body;
    s_.omega = s_.R * s_.w_body;
    s_.acc = Rz * ((s_.v_body - v_prev) / dt) + Vec3(0.0, 0.0, s_.omega.z()).cross(s_.vel);
    s_.omega_dot = s_.R * w_dot;
  }

  const BodyReferenceState& state() const { return s_; }  ///< the reference after the last update()
  const BodyReferenceFlags& flags() const { return flags_; }  ///< the last update()'s flags
  const BodyReferenceParams& params() const { return p_; }  ///< the limits
  BodyReferenceParams& params() { return p_; }  ///< the limits; changes apply at the next update()
  double height() const { return p_.ground_height + p_.nominal_height; }  ///< m, world z of the reference CoM: ground_height + nominal_height

 private:
  template <class T>
  static bool finite(const T& m) {
    return m.allFinite();
  }
  // Clamp the target to the speed box, then move towards it by at most max_step per axis.
  static Vec3 limit(const Vec3& prev, const Vec3& target, const Vec3& vmax, const Vec3& max_step, bool& clamped,
                    bool& rate_limited) {
    Vec3 out;
    for (int k = 0; k < 3; ++k) {
      double t = std::clamp(target[k], -vmax[k], vmax[k]);
      if (t != target[k]) clamped = true;
      const double d = std::clamp(t - prev[k], -max_step[k], max_step[k]);
      if (d != t - prev[k]) rate_limited = true;
      out[k] = prev[k] + d;
    }
    return out;
  }

  BodyReferenceParams p_;
  BodyReferenceState s_;
  BodyReferenceFlags flags_;
};

}  // namespace quadctl::planner
