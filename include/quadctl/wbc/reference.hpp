#pragma once
// WbcReference<Legs>: what the whole-body controller tracks, one tick.
// World frame. Filled from the motion planner's output by the Controller
// (control/controller.hpp); kept separate so that the WBC can be driven and
// tested without the planner.
#include <array>

#include "quadctl/spatial/so3.hpp"

namespace quadctl::wbc {

/// What the whole-body controller tracks in one tick; world frame, SI units.
template <int Legs>
struct WbcReference {
  Vec3 com_pos = Vec3::Zero();  ///< m, desired CoM position
  Vec3 com_vel = Vec3::Zero();  ///< m/s, desired CoM velocity
  Vec3 com_acc = Vec3::Zero();  ///< m/s^2, CoM acceleration feed-forward (eq. 43)
  Mat3 R = Mat3::Identity();      ///< desired base orientation (base -> world)
  Vec3 omega = Vec3::Zero();  ///< rad/s, desired base angular velocity, world (like v's omega)
  Vec3 omega_dot = Vec3::Zero();  ///< rad/s^2, angular acceleration feed-forward (eq. 46)
  std::array<bool, Legs> stance{};      ///< feet in contact: they get force variables and eq. 38
  std::array<Vec3, Legs> foot_pos{};  ///< m, swing feet references (ignored for stance feet)
  std::array<Vec3, Legs> foot_vel{};  ///< m/s, swing feet velocity references
  std::array<Vec3, Legs> foot_acc{};  ///< m/s^2, swing feet acceleration feed-forward (eq. 43)
  std::array<Vec3, Legs> force{};  ///< N, desired contact force of the ground on the robot (eq. 40); stance feet only
};

}  // namespace quadctl::wbc
