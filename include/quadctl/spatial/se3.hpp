#pragma once
// Rigid transforms SE(3) and their exponential.
// An SE3 {R, p} maps coordinates in frame B to frame A: x_A = R x_B + p.
#include "quadctl/spatial/so3.hpp"

namespace quadctl {

/// A rigid transform {R, p} from frame B to frame A: x_A = R x_B + p
/// (a placement: the pose of B in A).
struct SE3 {
  Mat3 R = Mat3::Identity();  ///< rotation, B -> A
  Vec3 p = Vec3::Zero();  ///< origin of B in A coordinates (m)

  SE3() = default;
  SE3(const Mat3& R_, const Vec3& p_) : R(R_), p(p_) {}  ///< From the rotation B -> A and B's origin in A.
  static SE3 Identity() { return SE3(); }  ///< B = A.

  Vec3 act(const Vec3& x) const { return R * x + p; }  ///< Point x given in B, expressed in A.
  Vec3 actInv(const Vec3& x) const { return R.transpose() * (x - p); }  ///< Point x given in A, expressed in B.
  SE3 operator*(const SE3& o) const { return SE3(R * o.R, R * o.p + p); }  ///< Composition: (A <- B) * (B <- C) = (A <- C).
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }  ///< The transform from A to B.
};

/// Exp on SE(3) for a body twist (omega, v) (both in the moving frame):
/// X(t) = X(0) * expSE3(omega t, v t) is the exact motion under a constant
/// body twist.  Uses the left Jacobian V of SO(3): p = V(omega) v.
inline SE3 expSE3(const Vec3& omega, const Vec3& v) {
  const double t2 = omega.squaredNorm();
  const double t = std::sqrt(t2);
  double b, c;  // V = I + b W + c W^2
  if (t < 1e-4) {
    b = 0.5 - t2 / 24.0;
    c = 1.0 / 6.0 - t2 / 120.0;
  } else {
    b = (1.0 - std::cos(t)) / t2;
    c = (t - std::sin(t)) / (t2 * t);
  }
  const Mat3 W = skew(omega);
  const Mat3 V = Mat3::Identity() + b * W + c * W * W;
  return SE3(expSO3(omega), V * v);
}

}  // namespace quadctl
