#pragma once
// Spatial motion and force vectors (Featherstone), stored as two 3-vectors.
//   Motion {w, v}: angular velocity and linear velocity of the body point at
//   the frame origin.  Force {n, f}: moment about the frame origin and force.
// Transforms use an SE3 X = {R, p} that maps frame B coordinates to frame A.
#include "quadctl/spatial/se3.hpp"

namespace quadctl {

/// A spatial motion vector (twist or spatial acceleration) in the coordinates
/// of one frame; see the file comment for which frame each user stores.
struct Motion {
  Vec3 w = Vec3::Zero();  ///< angular part, rad/s (rad/s^2 for an acceleration)
  Vec3 v = Vec3::Zero();  ///< linear part at the frame origin, m/s (m/s^2)
  Motion() = default;
  Motion(const Vec3& w_, const Vec3& v_) : w(w_), v(v_) {}  ///< From the angular and linear parts.
  static Motion Zero() { return Motion(); }  ///< The zero motion.
  Motion operator+(const Motion& o) const { return Motion(w + o.w, v + o.v); }  ///< Sum (same frame).
  Motion operator-(const Motion& o) const { return Motion(w - o.w, v - o.v); }  ///< Difference (same frame).
  Motion operator*(double s) const { return Motion(w * s, v * s); }  ///< Scaled by s.
  Motion& operator+=(const Motion& o) { w += o.w; v += o.v; return *this; }  ///< In-place sum (same frame).
  /// Linear velocity of the body point at r (coordinates of this frame).
  Vec3 pointVelocity(const Vec3& r) const { return v + w.cross(r); }
};

/// A spatial force vector (wrench, or momentum) in the coordinates of one frame.
struct Force {
  Vec3 n = Vec3::Zero();  ///< moment about the frame origin, N m (angular momentum: kg m^2/s)
  Vec3 f = Vec3::Zero();  ///< force, N (linear momentum: kg m/s)
  Force() = default;
  Force(const Vec3& n_, const Vec3& f_) : n(n_), f(f_) {}  ///< From the moment and the force.
  static Force Zero() { return Force(); }  ///< The zero force.
  Force operator+(const Force& o) const { return Force(n + o.n, f + o.f); }  ///< Sum (same frame).
  Force operator-(const Force& o) const { return Force(n - o.n, f - o.f); }  ///< Difference (same frame).
  Force& operator+=(const Force& o) { n += o.n; f += o.f; return *this; }  ///< In-place sum (same frame).
  Force& operator-=(const Force& o) { n -= o.n; f -= o.f; return *this; }  ///< In-place difference (same frame).
  double dot(const Motion& m) const { return n.dot(m.w) + f.dot(m.v); }  ///< Power f . m (W) for a wrench and a twist in the same frame.
};

/// Motion cross product m1 x m2 (derivative of a motion in a moving frame).
inline Motion crossMotion(const Motion& a, const Motion& b) {
  return Motion(a.w.cross(b.w), a.w.cross(b.v) + a.v.cross(b.w));
}
/// Force cross product m x* f.
inline Force crossForce(const Motion& a, const Force& b) {
  return Force(a.w.cross(b.n) + a.v.cross(b.f), a.w.cross(b.f));
}

/// Motion given in B, expressed in A.
inline Motion actMotion(const SE3& X, const Motion& m) {
  const Vec3 w = X.R * m.w;
  return Motion(w, X.R * m.v + X.p.cross(w));
}
/// Motion given in A, expressed in B.
inline Motion actInvMotion(const SE3& X, const Motion& m) {
  return Motion(X.R.transpose() * m.w, X.R.transpose() * (m.v - X.p.cross(m.w)));
}
/// Force given in B, expressed in A.
inline Force actForce(const SE3& X, const Force& f) {
  const Vec3 fa = X.R * f.f;
  return Force(X.R * f.n + X.p.cross(fa), fa);
}
/// Force given in A, expressed in B.
inline Force actInvForce(const SE3& X, const Force& f) {
  return Force(X.R.transpose() * (f.n - X.p.cross(f.f)), X.R.transpose() * f.f);
}

/// 6-vector forms, ordered [angular; linear] as in Featherstone.
inline Eigen::Matrix<double, 6, 1> toVector(const Motion& m) {
  Eigen::Matrix<double, 6, 1> x;
  x << m.w, m.v;
  return x;
}
/// The 6-vector [n; f] of a force.
inline Eigen::Matrix<double, 6, 1> toVector(const Force& f) {
  Eigen::Matrix<double, 6, 1> x;
  x << f.n, f.f;
  return x;
}

/// 6x6 matrix of actMotion (Plucker transform from B to A coordinates).
inline Eigen::Matrix<double, 6, 6> motionMatrix(const SE3& X) {
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.topLeftCorner<3, 3>() = X.R;
  M.bottomRightCorner<3, 3>() = X.R;
  M.bottomLeftCorner<3, 3>() = skew(X.p) * X.R;
  return M;
}

}  // namespace quadctl
