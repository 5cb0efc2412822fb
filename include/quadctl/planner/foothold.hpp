#pragma once
// Foothold planner (paper Sect. 2.3, eq. 10; Raibert heuristic + capture-point term):
//   p_i = p_B + Rz(yaw) l_i + T_st/2 v_i + K (v_i - v_i^cmd)
// v_i is the measured hip velocity, v_i^cmd the desired one (from the body
// reference), both horizontal and including the yaw-rate term w_z x (Rz l_i).
// Re-planned every tick of the swing. The paper evaluates p_B and yaw now;
// with predict_touchdown (default) they are moved along the reference to the
// expected touch-down time (now + swing time left), which keeps the target
// still during a steady swing instead of sliding with the body. The result is
// put on the ground (z = ground_height) and clamped to max_reach around the
// hip's ground projection at touch-down (kinematic reach).
#include <algorithm>
#include <array>
#include <cmath>

#include "quadctl/spatial/so3.hpp"

namespace quadctl::planner {

/// A1 hip offsets l_i from the CoM in the body frame, legs FL, FR, RL, RR:
/// hip joints at (+-0.1805, +-0.047) plus the 0.0838 m thigh offset, so the
/// nominal foot sits under the thigh.
inline std::array<Vec3, 4> a1HipOffsets() {
  return {Vec3(0.1805, 0.1308, 0.0), Vec3(0.1805, -0.1308, 0.0), Vec3(-0.1805, 0.1308, 0.0),
          Vec3(-0.1805, -0.1308, 0.0)};
}

/// Gains and limits of the foothold rule, eq. 10 (units per field).
template <int Legs>
struct FootholdParams {
  std::array<Vec3, Legs> hip_offset{};  ///< l_i, body frame, from the CoM (z unused)
  double K = 0.03;                      ///< eq. 10 velocity-error gain, s
  double ground_height = 0.0;  ///< m, world z of the flat ground
  double max_reach = 0.18;              ///< m, horizontal, around the hip projection
  bool predict_touchdown = true;  ///< move p_B and yaw along the reference to the expected touch-down (file comment)

  FootholdParams() {
    if constexpr (Legs == 4) hip_offset = a1HipOffsets();
  }
};

/// Landing points by eq. 10 (Raibert + capture-point term), world frame.
template <int Legs>
class FootholdPlanner {
 public:
  using Params = FootholdParams<Legs>;  ///< settings
  explicit FootholdPlanner(const Params& p = Params()) : p_(p) {}  ///< With the given settings.

  /// Landing point of `leg` (world).
  ///  p_com, v_com, yaw, yaw_rate: measured; v_des, yaw_rate_des: the body
  ///  reference (world); T_st: the stance duration ahead; t_left: swing time left.
  Vec3 plan(int leg, const Vec3& p_com, const Vec3& v_com, double yaw, double yaw_rate, const Vec3& v_des,
            double yaw_rate_des, double T_st, double t_left) const {
    Vec3 p_b = p_com;
    double psi = yaw;
    if (p_.predict_touchdown) {
      const double t = std::max(0.0, t_left);
      p_b += v_des * t;
      psi += yaw_rate_des * t;
    }
    const Vec3 l = rotZ(psi) * Vec3(p_.hip_offset[leg].x(), p_.hip_offset[leg].y(), 0.0);
    const Vec3 ez(0.0, 0.0, 1.0);
    Vec3 v_i = v_com + (yaw_rate * ez).cross(l);
    Vec3 v_c = v_des + (yaw_rate_des * ez).cross(l);
    v_i.z() = 0.0;
    v_c.z() = 0.0;
    const Vec3 hip = p_b + l;
    Vec3 d = 0.5 * T_st * v_i + p_.K * (v_i - v_c);
    d.z() = 0.0;
    const double n = d.norm();
    if (n > p_.max_reach) d *= p_.max_reach / n;
    Vec3 out = hip + d;
    out.z() = p_.ground_height;
    return out;
  }

  const Params& params() const { return p_; }  ///< settings
  Params& params() { return p_; }  ///< settings; changes apply at the next plan()

 private:
  Params p_;
};

}  // namespace quadctl::planner
