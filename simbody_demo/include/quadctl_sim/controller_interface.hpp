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

/// Operator command: body-frame twist and an optional gait override.
struct VelocityCommand {
  quadctl::Vec3 lin = quadctl::Vec3::Zero();  ///< m/s, body frame (x forward, y left)
  quadctl::Vec3 ang = quadctl::Vec3::Zero();  ///< rad/s, body frame
  int gait = -1;  ///< -1: chosen by the controller; else quadctl::planner::GaitType value
};

inline constexpr int kMaxStages = 8;

template <class ModelT>
struct ControllerOutput {
  static constexpr int L = ModelT::kLegs;
  MotorCommand<ModelT::nj> cmd;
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
};

template <class ModelT>
class ControllerBase {
 public:
  virtual ~ControllerBase() = default;
  virtual std::string name() const = 0;
  /// Called once at the start, on the initial state.
  virtual void reset(const ControllerInput<ModelT>& in) = 0;
  virtual const ControllerOutput<ModelT>& tick(const ControllerInput<ModelT>& in, const VelocityCommand& cmd) = 0;
  virtual std::vector<std::string> stageNames() const { return {}; }
  /// Nominal standing joint angles and base (trunk origin) height.
  virtual typename ModelT::JointVector nominalJoints() const = 0;
  virtual double nominalHeight() const = 0;
  /// Gait names indexed by ControllerOutput::gait.
  virtual std::vector<std::string> gaitNames() const { return {"stand"}; }
};

}  // namespace quadctl_sim
