#pragma once
// WbcReference<Legs>: what the whole-body controller tracks, one tick.
// World frame. Filled from the motion planner's output by the Controller
// (control/controller.hpp); kept separate so that the WBC can be driven and
// tested without the planner.
#include <array>

#include "quadctl/spatial/so3.hpp"

namespace quadctl::wbc {

template <int Legs>
struct WbcReference {
  Vec3 com_pos = Vec3::Zero();    ///< desired CoM position
  Vec3 com_vel = Vec3::Zero();
  Vec3 com_acc = Vec3::Zero();    ///< feed-forward
  Mat3 R = Mat3::Identity();      ///< desired base orientation (base -> world)
  Vec3 omega = Vec3::Zero();      ///< desired base angular velocity
  Vec3 omega_dot = Vec3::Zero();  ///< feed-forward
  std::array<bool, Legs> stance{};      ///< feet in contact: they get force variables and eq. 38
  std::array<Vec3, Legs> foot_pos{};    ///< swing feet references (ignored for stance feet)
  std::array<Vec3, Legs> foot_vel{};
  std::array<Vec3, Legs> foot_acc{};
  std::array<Vec3, Legs> force{};       ///< desired contact force on the robot (eq. 40); stance feet only
};

}  // namespace quadctl::wbc
