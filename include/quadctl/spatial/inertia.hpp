#pragma once
// Spatial inertia of a rigid body: mass m, centre of mass c (in the body
// frame) and rotational inertia Ic about the centre of mass, frame-aligned.
#include "quadctl/spatial/motion.hpp"

namespace quadctl {

/// Spatial inertia of a rigid body (or of a composite of bodies) in one frame.
struct Inertia {
  double m = 0.0;  ///< mass, kg
  Vec3 c = Vec3::Zero();  ///< centre of mass in this frame, m
  Mat3 Ic = Mat3::Zero();  ///< rotational inertia about the CoM, axes of this frame, kg m^2

  Inertia() = default;
  Inertia(double m_, const Vec3& c_, const Mat3& Ic_) : m(m_), c(c_), Ic(Ic_) {}  ///< From mass, CoM and inertia about the CoM.
  static Inertia Zero() { return Inertia(); }  ///< No mass (the identity of operator+).

  /// Momentum h = I * v: linear m (v - c x w), angular about the origin.
  Force operator*(const Motion& mv) const {
    const Vec3 lin = m * (mv.v - c.cross(mv.w));
    return Force(Ic * mv.w + c.cross(lin), lin);
  }

  /// Sum of two inertias expressed in the same frame (parallel-axis theorem).
  Inertia operator+(const Inertia& o) const {
    const double mt = m + o.m;
    if (mt <= 0.0) return Inertia();
    const Vec3 ct = (m * c + o.m * o.c) / mt;
    const Vec3 d1 = c - ct, d2 = o.c - ct;
    const Mat3 I = Ic + o.Ic + m * (d1.squaredNorm() * Mat3::Identity() - d1 * d1.transpose()) +
                   o.m * (d2.squaredNorm() * Mat3::Identity() - d2 * d2.transpose());
    return Inertia(mt, ct, I);
  }
  Inertia& operator+=(const Inertia& o) { return *this = *this + o; }  ///< In-place operator+.

  /// Rotational inertia about the frame origin.
  Mat3 inertiaAboutOrigin() const {
    return Ic + m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }

  /// 6x6 matrix, [angular; linear] ordering (Featherstone eq. 2.63).
  Eigen::Matrix<double, 6, 6> matrix() const {
    Eigen::Matrix<double, 6, 6> M;
    const Mat3 C = skew(c);
    M.topLeftCorner<3, 3>() = inertiaAboutOrigin();
    M.topRightCorner<3, 3>() = m * C;
    M.bottomLeftCorner<3, 3>() = -m * C;
    M.bottomRightCorner<3, 3>() = m * Mat3::Identity();
    return M;
  }
};

/// Inertia given in frame B, expressed in frame A (X maps B to A).
inline Inertia actInertia(const SE3& X, const Inertia& I) {
  return Inertia(I.m, X.act(I.c), X.R * I.Ic * X.R.transpose());
}

}  // namespace quadctl
