#pragma once
// Swing-foot reference (paper eqs. 11-16, as corrected in NOTES.md).
//
// B(phi) = 3 phi^2 - 2 phi^3 is the cubic Bezier with control values
// 0, 0, 1, 1 (eq. 11; the paper calls it quadratic): B(0) = 0, B(1) = 1,
// B'(0) = B'(1) = 0, so the foot leaves and lands with zero velocity.
//   horizontal (eq. 13-14): p = p_s + B(phi)(p_e - p_s), v = B'(phi)(p_e - p_s)/T_sw
//   height (eq. 15-16): up to the apex z_s + h_f on phi <= 0.5, from the apex
//   to z_e after, each half on the doubled phase (time factor 2/T_sw).
// Acceleration (B''/T_sw^2, 4 B''/T_sw^2 for z) is what the paper omits; it
// jumps at phi = 0 and 1 (B''(0) = 6) and, unless z_e = z_s, at phi = 0.5.
// p_e may be re-planned every tick: these are the derivatives for a fixed p_e.
#include <algorithm>

#include "quadctl/spatial/so3.hpp"

namespace quadctl::planner {

/// A swing-foot reference sample, world frame.
struct SwingSample {
  Vec3 pos = Vec3::Zero();  ///< m, foot position
  Vec3 vel = Vec3::Zero();  ///< m/s, foot velocity
  Vec3 acc = Vec3::Zero();  ///< m/s^2, foot acceleration (feed-forward)
};

inline double bezier(double s) { return s * s * (3.0 - 2.0 * s); }  ///< B(s) = 3 s^2 - 2 s^3, eq. 11
inline double bezierD(double s) { return 6.0 * s * (1.0 - s); }  ///< dB/ds, eq. 12
inline double bezierDD(double s) { return 6.0 - 12.0 * s; }  ///< d^2B/ds^2 (not in the paper)

/// Swing reference at phase phi in [0, 1] (clamped) of a swing of duration
/// T_sw > 0 from p_s (recorded at lift-off) to p_e with clearance h_f.
inline SwingSample swingReference(const Vec3& p_s, const Vec3& p_e, double h_f, double phi, double T_sw) {
  phi = std::min(1.0, std::max(0.0, phi));
  const double iT = 1.0 / T_sw;
  SwingSample out;
  const Vec3 d = p_e - p_s;
  out.pos = p_s + bezier(phi) * d;
  out.vel = bezierD(phi) * iT * d;
  out.acc = bezierDD(phi) * iT * iT * d;
  // Height: two Bezier halves on the doubled phase (eqs. 15-16, corrected).
  double s, dz, z0;
  if (phi <= 0.5) {
    s = 2.0 * phi;
    z0 = p_s.z();
    dz = h_f;
  } else {
    s = 2.0 * phi - 1.0;
    z0 = p_s.z() + h_f;
    dz = p_e.z() - p_s.z() - h_f;
  }
  out.pos.z() = z0 + bezier(s) * dz;
  out.vel.z() = bezierD(s) * dz * 2.0 * iT;
  out.acc.z() = bezierDD(s) * dz * 4.0 * iT * iT;
  return out;
}

}  // namespace quadctl::planner
