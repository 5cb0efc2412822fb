#pragma once
// Rotations: skew, SO(3) Exp/Log, their Jacobians, quaternion helpers.
// Conventions: R maps body coordinates to world coordinates (p_W = R p_B).
// Quaternions are Eigen's (coeffs x, y, z, w), always unit when they reach
// these functions; Exp/Log follow Sola et al., "A micro Lie theory" (2018).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace quadctl {

using Vec3 = Eigen::Matrix<double, 3, 1>;  ///< 3-vector; the frame and unit are the user's (see docs/api.md)
using Mat3 = Eigen::Matrix<double, 3, 3>;  ///< 3x3 matrix; as a rotation, body -> world (p_W = R p_B)
using Quat = Eigen::Quaternion<double>;  ///< unit quaternion, coeffs() (x, y, z, w), body -> world

/// [w]x such that skew(w) * u = w.cross(u).
inline Mat3 skew(const Vec3& w) {
  Mat3 S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

/// Inverse of skew for a skew-symmetric matrix (the antisymmetric part of S).
inline Vec3 unskew(const Mat3& S) {
  return 0.5 * Vec3(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

/// Exp: R^3 -> SO(3), Rodrigues' formula; Taylor series near 0 (no 0/0).
inline Mat3 expSO3(const Vec3& w) {
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double a, b;  // R = I + a [w]x + b [w]x^2
  if (t < 1e-4) {
    a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
    b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
  } else {
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  const Mat3 W = skew(w);
  return Mat3::Identity() + a * W + b * W * W;
}

/// Log: SO(3) -> R^3, the rotation vector with norm in [0, pi].
/// Near 0 uses the antisymmetric part; near pi reads the axis from the
/// symmetric part (where the antisymmetric part vanishes).
inline Vec3 logSO3(const Mat3& R) {
  const double c = std::min(1.0, std::max(-1.0, 0.5 * (R.trace() - 1.0)));
  const Vec3 s = unskew(R);  // = sin(t) * axis
  const double sn = s.norm();
  const double t = std::atan2(sn, c);
  if (t < 1e-4) return (1.0 + t * t / 6.0) * s;  // t/sin t ~ 1 + t^2/6
  if (t < M_PI - 1e-3) return (t / sn) * s;
  // Near pi: R = 2 a a^T - I + O(pi - t); take the largest diagonal column.
  const Mat3 B = 0.5 * (R + R.transpose()) - c * Mat3::Identity();  // (1-c) a a^T
  int k;
  B.diagonal().maxCoeff(&k);
  Vec3 a = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
  a.normalize();
  if (a.dot(s) < 0.0) a = -a;  // sign from the (small) antisymmetric part
  return t * a;
}

/// Right Jacobian of SO(3): Exp(w + dw) ~= Exp(w) Exp(Jr(w) dw).
inline Mat3 rightJacobianSO3(const Vec3& w) {
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double a, b;
  if (t < 1e-4) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  const Mat3 W = skew(w);
  return Mat3::Identity() - a * W + b * W * W;
}

/// Inverse of the right Jacobian: Log(R Exp(d)) ~= Log(R) + JrInv(Log R) d.
inline Mat3 rightJacobianInvSO3(const Vec3& w) {
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double b;
  if (t < 1e-4) {
    b = 1.0 / 12.0 + t2 / 720.0;
  } else {
    b = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  const Mat3 W = skew(w);
  return Mat3::Identity() + 0.5 * W + b * W * W;
}

/// Quaternion from a rotation matrix, normalised, with w >= 0.
inline Quat quatFromRotation(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

inline Mat3 rotationFromQuat(const Quat& q) { return q.normalized().toRotationMatrix(); }  ///< Rotation matrix of q, normalised first (a slightly non-unit q is tolerated).

/// Rotation by a rad about the x axis.
inline Mat3 rotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 rotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }  ///< Rotation by a rad about the y axis.
inline Mat3 rotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }  ///< Rotation by a rad about the z axis.
/// Yaw (rad, in [-pi, pi]) of R in the Z-Y-X Euler convention (paper eq. 17):
/// the heading of the body's x axis in the world's horizontal plane.
inline double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// Z-Y-X Euler angles (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll).
/// Used for the body reference's tilt limit and for logs; control errors go
/// through logSO3 (no singularity at pitch +-pi/2).
inline Vec3 rpyFromRotation(const Mat3& R) {
  const double pitch = std::asin(std::min(1.0, std::max(-1.0, -R(2, 0))));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}
/// Inverse of rpyFromRotation: R = Rz(yaw) Ry(pitch) Rx(roll), rpy = (roll, pitch, yaw) rad.
inline Mat3 rotationFromRpy(const Vec3& rpy) {
  return rotZ(rpy.z()) * rotY(rpy.y()) * rotX(rpy.x());
}

/// Shortest-arc rotation taking the direction of a onto the direction of b
/// (q * a/|a| = b/|b|), normalised, w >= 0. Antiparallel a, b: a half turn
/// about an axis orthogonal to a. Zero or non-finite input: identity.
/// (Eigen's Quaternion::FromTwoVectors does the same but instantiates a
/// JacobiSVD for the antiparallel case: ~7 s of compile time in every
/// translation unit that includes a header calling it.)
inline Quat quatFromTwoVectors(const Vec3& a, const Vec3& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0) || !std::isfinite(na) || !std::isfinite(nb)) return Quat::Identity();
  const Vec3 u = a / na, w = b / nb;
  const double c = u.dot(w);
  if (c < -1.0 + 1e-12) {  // antiparallel: any axis orthogonal to u
    const Vec3 axis = u.unitOrthogonal();
    return Quat(0.0, axis.x(), axis.y(), axis.z());
  }
  // q = (1 + c, u x w) / |.|: the half-angle form of the rotation by acos(c) about u x w.
  const Vec3 x = u.cross(w);
  Quat q(1.0 + c, x.x(), x.y(), x.z());
  q.normalize();
  return q;
}

/// Re-orthonormalise a rotation that accumulated round-off (polar via quaternion).
inline Mat3 orthonormalize(const Mat3& R) { return quatFromRotation(R).toRotationMatrix(); }

}  // namespace quadctl
