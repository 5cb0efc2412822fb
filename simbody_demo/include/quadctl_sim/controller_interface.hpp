#pragma once
// What the harness needs from a controller: one tick on the (measured)
// robot state and the operator command, returning the hybrid joint command
// and, for logging and metrics, whatever references it planned.
// Implemented by StandController (stand_controller.hpp, the fallback) and by
// the adapter of quadctl's Controller (quadctl_controller.hpp).
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "quadctl/planner/state.hpp"
#include "quadctl/spatial/so3.hpp"
#include "quadctl_sim/motor.hpp"

namespace quadctl_sim {

template <class ModelT>
struct SimMeasurement;  // simulation.hpp

/// The state the controller sees (ground truth, or noisy and delayed).
template <class ModelT>
struct ControllerInput {
  double t = 0.0;
  typename ModelT::ConfigVector q;
  typename ModelT::TangentVector v;
  std::array<bool, ModelT::kLegs> contact{};
  /// The simulator's raw measurement of this tick, when the harness has one
  /// (controllers that model their own sensors from it: pipeline_controller.hpp).
  const SimMeasurement<ModelT>* measurement = nullptr;
};

/// The operator command is quadctl's own (planner/state.hpp): heading-frame
/// linear and body-frame angular velocity, an optional forced gait.
using quadctl::planner::MotionCommand;

inline constexpr int kMaxStages = 8;

/// The mode machine between robot and Controller, for a controller that has
/// one (the Pipeline: start-up, watchdog, latched damping); the standup and
/// outage scenarios are gated on it. has_modes false: no such machine.
struct ModeStatus {
  bool has_modes = false;
  bool following = true;           ///< following the operator's commands (the Pipeline: Active)
  bool damping = false;            ///< in a latched damping mode
  bool stale_latched = false;      ///< the latched fault is a stale (missing) state
  bool held_last = false;          ///< this tick repeated the last command (no new state)
  const char* mode = "";           ///< mode name
  const char* latched = "none";    ///< the latched fault's name
};

template <class ModelT>
struct ControllerOutput {
  static constexpr int L = ModelT::kLegs;
  JointCommand<ModelT::nj> cmd;
  // Planned references (valid when has_reference).
  bool has_reference = false;
  quadctl::Vec3 com_ref = quadctl::Vec3::Zero();
  quadctl::Vec3 com_vel_ref = quadctl::Vec3::Zero();
  quadctl::Mat3 R_ref = quadctl::Mat3::Identity();
  quadctl::Vec3 omega_ref = quadctl::Vec3::Zero();  ///< world frame
  std::array<bool, L> stance_ref{};
  std::array<double, L> phase{};
  std::array<quadctl::Vec3, L> foot_ref{};
  std::array<quadctl::Vec3, L> force_ref{};  ///< planned ground reaction on each foot, world
  std::array<quadctl::Vec3, L> force_wbc{};  ///< the whole-body controller's contact forces (if any), world
  int gait = 0;                               ///< quadctl::planner::GaitType value
  // Diagnostics.
  std::array<double, kMaxStages> stage_time{};  ///< s, per stage (names: stageNames())
  double total_time = 0.0;                      ///< s, whole tick as measured by the controller
  bool qp_failed = false;
  bool safe_mode = false;
  int safety_reason = 0;        ///< controller-specific code (quadctl: SafetyReason)
  /// Controller's own estimates (NaN when it has none): mean identified joint
  /// damping N m s/rad and Coulomb N m, base-wrench disturbance |force| N and |moment| N m.
  std::array<double, 4> estimates{NAN, NAN, NAN, NAN};
  /// The controller's own base state estimate (has_state_estimate: it runs
  /// from sensors, not from ground truth): trunk origin position and linear
  /// velocity in the world frame, trunk orientation.
  bool has_state_estimate = false;
  quadctl::Vec3 est_base_pos = quadctl::Vec3::Zero();
  quadctl::Vec3 est_base_vel = quadctl::Vec3::Zero();
  quadctl::Mat3 est_R = quadctl::Mat3::Identity();
  ModeStatus modes;  ///< start-up and latched-fault state (ModeStatus)
};

template <class ModelT>
class ControllerBase {
 public:
  virtual ~ControllerBase() = default;
  virtual std::string name() const = 0;
  /// Called once at the start, on the initial state.
  virtual void reset(const ControllerInput<ModelT>& in) = 0;
  virtual const ControllerOutput<ModelT>& tick(const ControllerInput<ModelT>& in, const MotionCommand& cmd) = 0;
  virtual std::vector<std::string> stageNames() const { return {}; }
  /// Nominal standing joint angles and base (trunk origin) height.
  virtual typename ModelT::JointVector nominalJoints() const = 0;
  virtual double nominalHeight() const = 0;
  /// Gait names indexed by ControllerOutput::gait.
  virtual std::vector<std::string> gaitNames() const { return {"stand"}; }
  /// s the controller needs before it follows commands (a stand-up); the
  /// runner adds it to the settle time.
  virtual double startupTime() const { return 0.0; }
  /// The folded "lying" joint angles a stand-up starts from (false: the
  /// controller has no stand-up; the standup scenario needs one).
  virtual bool lyingJoints(typename ModelT::JointVector&) const { return false; }
  /// Stops (false) or resumes the robot's state reaching the controller, as a
  /// dead transport would (false: the controller has no robot interface to cut).
  virtual bool setStateDelivery(bool) { return false; }
};

}  // namespace quadctl_sim
