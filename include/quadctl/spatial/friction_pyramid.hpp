#pragma once
// FrictionPyramid: the linearised Coulomb cone of one point contact on flat
// ground with normal world z (paper eq. 26) and the normal-force bounds of
// eqs. 26 / 37, in one place for every user: the planner's contact-force QP,
// its final projection and the WBC's force-limit task.
//
//   |f_x| <= mu f_z,  |f_y| <= mu f_z,  f_min <= f_z <= f_max
//
// as kRows linear rows on f = (f_x, f_y, f_z), the force of the ground ON
// the robot (world frame). The four faces are written as outward normals
// with upper bound 0 (n_k . f <= 0), the last row two-sided.
#include <algorithm>
#include <cmath>
#include <limits>

#include "quadctl/spatial/so3.hpp"

namespace quadctl {

/// Linearised friction cone and normal-force bounds of one point contact
/// (eq. 26; file comment); forces in N, world frame.
struct FrictionPyramid {
  static constexpr int kRows = 5;  ///< rows per contact

  double mu = 0.6;       ///< friction coefficient of the faces
  double f_min = 0.0;    ///< N, lower normal-force bound
  double f_max = std::numeric_limits<double>::infinity();  ///< N, upper normal-force bound

  /// Writes the kRows rows of the force at columns [col, col + 3) into
  /// rows [row, row + kRows) of C (lower/upper their bounds). The other
  /// entries of those rows are left as they are (callers zero them).
  template <class CMat, class LVec, class UVec>
  void writeRows(CMat& C, LVec& lower, UVec& upper, int row, int col) const {
    C(row + 0, col + 0) = 1.0;  // f_x - mu f_z <= 0
    C(row + 0, col + 2) = -mu;
    C(row + 1, col + 0) = -1.0;  // -f_x - mu f_z <= 0
    C(row + 1, col + 2) = -mu;
    C(row + 2, col + 1) = 1.0;  // f_y - mu f_z <= 0
    C(row + 2, col + 2) = -mu;
    C(row + 3, col + 1) = -1.0;  // -f_y - mu f_z <= 0
    C(row + 3, col + 2) = -mu;
    for (int k = 0; k < 4; ++k) upper[row + k] = 0.0;
    C(row + 4, col + 2) = 1.0;  // f_min <= f_z <= f_max
    lower[row + 4] = f_min;
    upper[row + 4] = f_max;
  }

  /// Largest violation of any row (N; <= 0 inside); NaN for a non-finite f.
  double violation(const Vec3& f) const {
    if (!f.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    const double t = mu * f.z();
    return std::max({std::abs(f.x()) - t, std::abs(f.y()) - t, f_min - f.z(), f.z() - f_max});
  }
  /// Inside within tol (N).
  bool contains(const Vec3& f, double tol = 0.0) const { return violation(f) <= tol; }

  /// f moved into the pyramid: f_z clamped to the bounds, then f_x, f_y to
  /// +-mu f_z; a non-finite component becomes f_min (normal) or 0 (tangential).
  Vec3 clip(const Vec3& f) const {
    const double fz = std::clamp(std::isfinite(f.z()) ? f.z() : f_min, f_min, f_max);
    const double t = mu * fz;
    const double fx = std::isfinite(f.x()) ? std::clamp(f.x(), -t, t) : 0.0;
    const double fy = std::isfinite(f.y()) ? std::clamp(f.y(), -t, t) : 0.0;
    return Vec3(fx, fy, fz);
  }
};

}  // namespace quadctl
