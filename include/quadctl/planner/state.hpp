#pragma once
// Planner inputs: the measured state and the operator command.
#include <array>
#include <optional>

#include "quadctl/planner/gait.hpp"
#include "quadctl/spatial/so3.hpp"

namespace quadctl::planner {

/// State estimate the planner runs on. World frame unless noted.
template <int Legs>
struct MeasuredState {
  Vec3 com_pos = Vec3::Zero();  ///< m, CoM position
  Vec3 com_vel = Vec3::Zero();  ///< m/s, CoM velocity
  Mat3 R = Mat3::Identity();      ///< base orientation, base -> world
  Vec3 omega = Vec3::Zero();  ///< rad/s, base angular velocity (world frame, as in v; not the gyro's base frame)
  std::array<Vec3, Legs> foot_pos{};  ///< m, measured foot points (stance: moment arms; lift-off: swing start)
  /// Estimated wrench on the body that the planned forces do not explain,
  /// [force; moment about the CoM], world (control/disturbance_observer.hpp);
  /// the force QP asks the feet for the planned wrench minus this. Zero: none.
  Eigen::Matrix<double, 6, 1> disturbance = Eigen::Matrix<double, 6, 1>::Zero();

  /// Every field finite.
  bool valid() const {
    if (!com_pos.allFinite() || !com_vel.allFinite() || !R.allFinite() || !omega.allFinite()) return false;
    if (!disturbance.allFinite()) return false;
    for (const auto& f : foot_pos)
      if (!f.allFinite()) return false;
    return true;
  }
};

/// The operator's (or a path planner's) command: one type from the joystick to
/// the planner (the Controller and the Pipeline take it as it is).
struct MotionCommand {
  Vec3 lin_vel = Vec3::Zero();   ///< v_cmd: desired linear velocity, m/s, heading frame (x forward, y left; = body frame when level, see body_reference.hpp); z ignored
  Vec3 ang_vel = Vec3::Zero();   ///< w_cmd: desired angular velocity, rad/s, body frame (of the reference)
  std::optional<GaitType> gait;  ///< force this gait (GaitType::Stand: stand still); empty: chosen by speed
};

}  // namespace quadctl::planner
