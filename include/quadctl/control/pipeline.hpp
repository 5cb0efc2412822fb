#pragma once
// Pipeline<ModelT>: from the robot's low-level state to its low-level
// command in one call,
//
//   const LowCommand& cmd = pipeline.tick(low_state, command);   // every dt
//
// running, in order (each stage timed and reported in diagnostics()):
//   1. guards       StateWatchdog (new vs repeated / missing state) and
//                   checkPlausibility (state_guard.hpp)
//   2. attitude     IMU quaternion or Mahony filter; leg kinematics
//   3. contact      ContactEstimator: gait phase (the planner's last output)
//                   + foot force (sensor, or from joint torques) + foot
//                   height and speed -> stance per foot, touch-down events
//   4. state        kinematic-inertial KF with the contact estimate
//   5. controller   Controller::tick on the estimated state (Active, and
//                   during the hand-overs)
//   6. safety       start-up / shutdown sequencing, damping on faults,
//                   final clamps to the model's limits
//
// Modes (PipelineMode): Passive (damping; the IMU biases are calibrated
// while the robot lies still) -> requestStandUp() -> StandingUp
// (PostureTransition, startup.hpp) -> Handover (blend posture PD ->
// Controller, standing) -> Active -> requestLieDown() -> Handover back ->
// LyingDown -> Passive. Faults:
//   * no new state for <= stale_timeout: the last command is repeated;
//     longer: Damping (latched; reason StateStale).
//   * implausible state: the last command for <= hold_ticks, then Damping.
//   * Damping: Kp = 0, Kd = the damping gains, tau_ff = 0, q_des = the last
//     plausible joints. Latched until rearm(), which returns to Passive.
//   * the Controller's own safe modes (hold-last, damping) pass through.
// The Controller stays usable on its own; the Pipeline owns one and leaves
// its configuration alone except contact_source (PipelineConfig::
// use_contact_estimate: ContactSource::Estimated).
// Heap-free and fixed-size: tests/control/test_pipeline.cpp counts
// allocations over whole ticks with 4, 2 and 0 feet in stance.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "quadctl/control/controller.hpp"
#include "quadctl/control/startup.hpp"
#include "quadctl/control/state_guard.hpp"
#include "quadctl/estimation/base_state_estimator.hpp"
#include "quadctl/estimation/contact_estimator.hpp"
#include "quadctl/robot/low_command.hpp"
#include "quadctl/robot/low_state.hpp"

namespace quadctl::control {

/// The Pipeline's operating mode (file comment): Passive (damping, calibrating),
/// StandingUp, Handover (posture PD <-> Controller), Active (the Controller),
/// LyingDown, Damping (a latched fault).
enum class PipelineMode : int { Passive = 0, StandingUp, Handover, Active, LyingDown, Damping };

/// Name of a mode for logs.
inline const char* toString(PipelineMode m) {
  switch (m) {
    case PipelineMode::Passive: return "passive";
    case PipelineMode::StandingUp: return "standing-up";
    case PipelineMode::Handover: return "hand-over";
    case PipelineMode::Active: return "active";
    case PipelineMode::LyingDown: return "lying-down";
    case PipelineMode::Damping: return "damping";
  }
  return "unknown";
}

/// Stages of a Pipeline tick, the index of PipelineDiagnostics::stage_us.
enum class PipelineStage : int { Guards = 0, Attitude, Contact, State, Controller, Safety, Total, Count };
inline constexpr int kPipelineStageCount = static_cast<int>(PipelineStage::Count);  ///< number of PipelineStage values (Count excluded)

/// Name of a stage for logs.
inline const char* toString(PipelineStage s) {
  switch (s) {
    case PipelineStage::Guards: return "guards";
    case PipelineStage::Attitude: return "attitude";
    case PipelineStage::Contact: return "contact";
    case PipelineStage::State: return "state";
    case PipelineStage::Controller: return "controller";
    case PipelineStage::Safety: return "safety";
    case PipelineStage::Total: return "total";
    case PipelineStage::Count: break;
  }
  return "unknown";
}

/// Settings of the Pipeline's own stages (the Controller's are its ControllerConfig).
template <class ModelT>
struct PipelineConfig {
  static constexpr int L = ModelT::kLegs;  ///< legs
  double dt = 0.002;                    ///< s, tick period (the Controller's)
  GuardConfig guards;  ///< watchdog and plausibility checks
  StartupConfig<ModelT::kJointsPerLeg> startup;  ///< stand-up / lie-down transitions
  estimation::ContactParams contact;  ///< contact estimator
  estimation::BaseStateParams<L> state;  ///< base state estimator
  bool use_contact_estimate = false;    ///< the WBC's contact set from the estimate (ContactSource::Estimated)
  bool calibrate_at_start = true;       ///< average IMU biases in Passive before the first stand-up
};

/// What one Pipeline tick did (Pipeline::diagnostics()).
template <int Legs>
struct PipelineDiagnostics {
  std::uint64_t tick = 0;  ///< ticks since construction
  PipelineMode mode = PipelineMode::Passive;  ///< mode after this tick
  const char* mode_text = "passive";  ///< toString(mode)
  GuardFault fault = GuardFault::None;  ///< this tick's guard fault (StateStale also while holding)
  const char* fault_text = "none";  ///< toString(fault)
  GuardFault latched = GuardFault::None;  ///< the fault that put the pipeline in Damping
  int fault_joint = -1;  ///< joint index of the failed check, -1: none or not a joint
  bool new_state = true;                ///< the watchdog saw a new sample
  double state_age = 0.0;               ///< s since the newest state
  int implausible_ticks = 0;  ///< consecutive implausible states so far
  bool held_last = false;               ///< the last command was repeated this tick
  std::array<estimation::ContactLegEstimate, Legs> contact{};  ///< the contact estimate per foot
  std::array<bool, Legs> planned_stance{};  ///< the planner's stance flags the contact estimator used
  ///@{
  int early_touchdowns = 0, late_touchdowns = 0, missed_touchdowns = 0;  ///< this tick, feet
  ///@}
  estimation::BaseStateDiagnostics state;  ///< the base state estimator's report
  bool controller_ran = false;          ///< Controller::tick this tick (its diagnostics: controller())
  bool controller_safe_mode = false;  ///< the Controller reported a safe mode this tick
  double handover_alpha = 0.0;          ///< 0 posture PD .. 1 Controller
  double max_torque_step = 0.0;         ///< N m, max |tau_i(k) - tau_i(k-1)| at the measured joints
  double max_torque = 0.0;              ///< N m, max |tau_i| at the measured joints
  std::array<double, kPipelineStageCount> stage_us{};  ///< us of wall time per PipelineStage (for logs, not asserted)
};

/// Sensors to motors in one call: guards, state estimation, contact estimation,
/// the Controller, start-up / shutdown and fault handling (file comment).
/// Heap-free after construction.
template <class ModelT>
class Pipeline {
 public:
  static constexpr int L = ModelT::kLegs;  ///< legs
  static constexpr int J = ModelT::kJointsPerLeg;  ///< joints per leg
  static constexpr int nj = ModelT::nj;  ///< joints
  using Ctl = Controller<ModelT>;  ///< the Controller it owns
  using LowState = robot::LowState<L, J>;  ///< input record (IMU in the base frame)
  using LowCommand = robot::LowCommand<L, J>;  ///< output record (eq. 61 per joint)
  using Config = PipelineConfig<ModelT>;  ///< its settings
  using JointVector = typename ModelT::JointVector;  ///< per joint
  using Diag = PipelineDiagnostics<L>;  ///< its report

  /// Defaults: makePipelineConfig(model, ctl_cfg).
  Pipeline(const ModelT& model, const typename Ctl::Config& ctl_cfg)
      : Pipeline(model, ctl_cfg, defaultConfig(model, ctl_cfg)) {}
  explicit Pipeline(const ModelT& model) : Pipeline(model, makeControllerConfig(model)) {}  ///< With the Controller's defaults for the model.
  /// With explicit Controller and Pipeline settings; starts Passive (calibrating if
  /// cfg.calibrate_at_start).
  Pipeline(const ModelT& model, const typename Ctl::Config& ctl_cfg, const Config& cfg)
      : model_(model), cfg_(cfg), ctl_(model, ctl_cfg), contact_(cfg.contact), state_(model, cfg.state),
        watchdog_(cfg.guards.stale_timeout) {
    q_nominal_ = ctl_cfg.q_nominal;
    tau_stand_ = standingTorque(model, nominalConfiguration(model, ctl_cfg.base_height, q_nominal_,
                                                            ctl_cfg.ground_height));
    for (int l = 0; l < L; ++l) q_lie_.template segment<J>(J * l) = cfg.startup.q_lie;
    last_q_ = q_nominal_;
    enterPassive();
    if (cfg_.calibrate_at_start) state_.calibrateBegin();
  }

  /// The model-dependent defaults: the KF's foot plane and dt from the Controller's configuration.
  static Config defaultConfig(const ModelT& model, const typename Ctl::Config& ctl_cfg) {
    Config c;
    c.dt = ctl_cfg.dt;
    c.state.kf.ground_height = ctl_cfg.ground_height + model.foot_radius;
    return c;
  }

  /// Stand up from Passive (ignored in other modes). Returns whether accepted.
  bool requestStandUp() {
    if (mode_ != PipelineMode::Passive) return false;
    stand_requested_ = true;
    return true;
  }
  /// Lie down from Active (or abort a stand-up). Returns whether accepted.
  bool requestLieDown() {
    if (mode_ == PipelineMode::Active) {
      handover_to_ctl_ = false;
      alpha_ = 1.0;
      hold_pd_.q_des = last_q_;
      mode_ = PipelineMode::Handover;
      return true;
    }
    if (mode_ == PipelineMode::StandingUp) {
      startLieDown();
      return true;
    }
    return false;
  }
  /// Leave a latched Damping for Passive (the operator's decision).
  void rearm() {
    if (mode_ != PipelineMode::Damping) return;
    latched_ = GuardFault::None;
    watchdog_.reset();
    implausible_ = 0;
    enterPassive();
  }

  /// One tick: the low-level state s in, the motor command out (every dt, heap-free).
  const LowCommand& tick(const LowState& s, const MotionCommand& command);

  PipelineMode mode() const { return mode_; }  ///< current mode
  const Diag& diagnostics() const { return diag_; }  ///< the last tick's report
  Ctl& controller() { return ctl_; }  ///< the Controller (its config, diagnostics)
  const Ctl& controller() const { return ctl_; }  ///< the Controller
  const estimation::ContactEstimator<L>& contactEstimator() const { return contact_; }  ///< the contact estimator
  estimation::BaseStateEstimator<ModelT>& stateEstimator() { return state_; }  ///< the base state estimator
  const estimation::BaseStateEstimator<ModelT>& stateEstimator() const { return state_; }  ///< the base state estimator
  Config& config() { return cfg_; }  ///< settings (read each tick)
  const Config& config() const { return cfg_; }  ///< settings
  const LowCommand& output() const { return out_; }  ///< the last command

 private:
  template <class T>
  static double us(T a, T b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  }

  void enterPassive() {
    mode_ = PipelineMode::Passive;
    dampingCommand(jc_);
  }
  void dampingCommand(JointCommand<nj>& c) const {
    dampingJointCommand<ModelT>(last_q_, JointVector::Zero(), ctl_.config().gains, c);
  }
  void startLieDown() {
    const JointVector tau0 = mode_ == PipelineMode::StandingUp ? jc_.tau_ff : tau_stand_;
    posture_.begin(PostureTransition<ModelT>::Kind::LieDown, last_q_, q_lie_, tau0, JointVector::Zero(),
                   cfg_.startup);
    mode_ = PipelineMode::LyingDown;
  }
  void latchDamping(GuardFault f) {
    mode_ = PipelineMode::Damping;
    latched_ = f;
    dampingCommand(jc_);
  }

  void footForcesTorque(const LowState& s, std::array<double, L>& f) {
    estimation::footForcesFromTorque(model_, fdata_, state_.q(), state_.v(), s.tau_est, f);
  }

  void toLow(const JointCommand<nj>& c, std::uint64_t seq) {
    out_.sequence = seq;
    out_.mode = robot::MotorMode::Servo;
    out_.q_des = c.q_des;
    out_.dq_des = c.v_des;
    out_.kp = c.kp;
    out_.kd = c.kd;
    out_.tau_ff = c.tau_ff;
  }

  ModelT model_;
  Config cfg_;
  Ctl ctl_;
  estimation::ContactEstimator<L> contact_;
  estimation::BaseStateEstimator<ModelT> state_;
  StateWatchdog watchdog_;
  Data<ModelT> fdata_;
  PostureTransition<ModelT> posture_;
  typename estimation::ContactEstimator<L>::Inputs contact_in_{};
  typename Ctl::State cstate_;
  MotionCommand ccmd_;
  JointCommand<nj> jc_, hold_pd_, blended_;
  LowCommand out_;
  JointVector q_nominal_ = JointVector::Zero(), q_lie_ = JointVector::Zero(), tau_stand_ = JointVector::Zero();
  JointVector last_q_ = JointVector::Zero(), last_dq_ = JointVector::Zero(), last_tau_ = JointVector::Zero();
  PipelineMode mode_ = PipelineMode::Passive;
  GuardFault latched_ = GuardFault::None;
  int implausible_ = 0;
  bool stand_requested_ = false;
  bool handover_to_ctl_ = true;
  bool have_tau_ = false;
  double alpha_ = 0.0;
  std::uint64_t ticks_ = 0;
  Diag diag_;
};

template <class ModelT>
auto Pipeline<ModelT>::tick(const LowState& s, const MotionCommand& command) -> const LowCommand& {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Diag& dg = diag_;
  dg = Diag();
  dg.tick = ticks_++;
  const double dt = cfg_.dt;
  watchdog_.setTimeout(cfg_.guards.stale_timeout);

  // ---- 1. guards ---------------------------------------------------------------------
  const bool fresh = watchdog_.update(s.sequence, s.time, dt);
  dg.new_state = fresh;
  dg.state_age = watchdog_.age();
  GuardFault fault = GuardFault::None;
  if (!fresh) {
    fault = GuardFault::StateStale;
  } else {
    fault = checkPlausibility(model_, s, cfg_.guards, &dg.fault_joint);
  }
  bool skip = false;  // no trustworthy new state: no estimation, no controller
  if (mode_ == PipelineMode::Damping) {
    skip = true;
  } else if (fault == GuardFault::StateStale) {
    skip = true;
    if (watchdog_.stale()) latchDamping(GuardFault::StateStale);
    else dg.held_last = true;  // jc_ unchanged: the last command again
  } else if (fault != GuardFault::None) {
    skip = true;
    if (++implausible_ > cfg_.guards.hold_ticks) latchDamping(fault);
    else dg.held_last = true;
  } else {
    implausible_ = 0;
  }
  dg.implausible_ticks = implausible_;
  const auto t1 = clock::now();
  dg.stage_us[static_cast<int>(PipelineStage::Guards)] = us(t0, t1);

  auto t2 = t1, t3 = t1, t4 = t1, t5 = t1;
  if (!skip) {
    last_q_ = s.q;
    last_dq_ = s.dq;
    // ---- 2. attitude + leg kinematics ------------------------------------------------
    if (mode_ == PipelineMode::Passive && cfg_.calibrate_at_start && !state_.calibrated()) {
      const Quat qi(s.quat[3], s.quat[0], s.quat[1], s.quat[2]);
      state_.calibrateSample(s.gyro, s.accel,
                             (s.has_quaternion && cfg_.state.use_imu_quaternion) ? &qi : nullptr);
    }
    state_.attitude(s.quat, s.has_quaternion, s.gyro, s.accel, dt);
    state_.kinematics(s.q, s.dq, dt);
    t2 = clock::now();

    // ---- 3. contact ------------------------------------------------------------------------
    const bool ctl_running = mode_ == PipelineMode::Active || mode_ == PipelineMode::Handover;
    const auto& po = ctl_.planner().output();
    std::array<double, L> force{};
    if (s.has_foot_force) {
      force = s.foot_force;
    } else {
      footForcesTorque(s, force);
    }
    contact_.force_from_torque = !s.has_foot_force;
    for (int l = 0; l < L; ++l) {
      auto& ci = contact_in_[l];
      const bool planned = ctl_running && ctl_.diagnostics().planner_ran;
      ci.planned_stance = planned ? po.stance[l] : true;
      ci.phase = planned ? po.phase[l] : 0.0;
      ci.scheduled = planned && std::isfinite(po.time_left[l]);
      ci.force = force[l];
      ci.height = state_.footHeight(l);
      ci.speed = state_.footSpeed(l);
      dg.planned_stance[l] = ci.planned_stance;
    }
    const auto& ce = contact_.update(contact_in_, dt);
    std::array<bool, L> stance{};
    for (int l = 0; l < L; ++l) {
      // Off the controller the feet are on the ground by assumption (lying, posture moves).
      stance[l] = ctl_running ? ce[l].contact : true;
      dg.contact[l] = ce[l];
      dg.early_touchdowns += ce[l].event == estimation::ContactEvent::EarlyTouchDown;
      dg.late_touchdowns += ce[l].event == estimation::ContactEvent::LateTouchDown;
      dg.missed_touchdowns += ce[l].event == estimation::ContactEvent::Missed;
    }
    t3 = clock::now();

    // ---- 4. state estimation ---------------------------------------------------------------
    state_.correct(stance, dt);
    dg.state = state_.diagnostics();
    t4 = clock::now();

    // ---- 5. controller and sequencing -------------------------------------------------------
    if (mode_ == PipelineMode::Passive) {
      dampingCommand(jc_);
      const bool ready = !cfg_.calibrate_at_start || state_.calibrated();
      if (stand_requested_ && ready) {
        stand_requested_ = false;
        posture_.begin(PostureTransition<ModelT>::Kind::StandUp, s.q, q_nominal_, JointVector::Zero(), tau_stand_,
                       cfg_.startup);
        mode_ = PipelineMode::StandingUp;
      }
    }
    if (mode_ == PipelineMode::StandingUp) {
      if (!posture_.step(dt, jc_, ctl_.config().gains.damping.kd.template replicate<L, 1>())) {
        // Posture reached: hold it with the PD and blend the Controller in.
        hold_pd_ = jc_;
        hold_pd_.v_des.setZero();
        ctl_.reset();
        handover_to_ctl_ = true;
        alpha_ = 0.0;
        mode_ = PipelineMode::Handover;
      }
    }
    if (mode_ == PipelineMode::Handover || mode_ == PipelineMode::Active) {
      ctl_.config().contact_source = cfg_.use_contact_estimate ? ContactSource::Estimated : ContactSource::Planned;
      cstate_.q = state_.q();
      cstate_.v = state_.v();
      cstate_.time = s.time;
      for (int l = 0; l < L; ++l) {
        cstate_.contact[l] = ce[l].contact;
        cstate_.swing_extension[l] = ce[l].extension;
      }
      ccmd_ = command;
      if (mode_ == PipelineMode::Handover) ccmd_.gait = planner::GaitType::Stand;  // stand while blending
      const JointCommand<nj>& cc = ctl_.tick(cstate_, ccmd_);
      dg.controller_ran = true;
      dg.controller_safe_mode = ctl_.diagnostics().safe_mode;
      if (mode_ == PipelineMode::Active) {
        jc_ = cc;
      } else {
        const double step = dt / std::max(cfg_.startup.handover_time, dt);
        alpha_ = std::clamp(alpha_ + (handover_to_ctl_ ? step : -step), 0.0, 1.0);
        blendJointCommands(hold_pd_, cc, alpha_, jc_);
        dg.handover_alpha = alpha_;
        if (handover_to_ctl_ && alpha_ >= 1.0) mode_ = PipelineMode::Active;
        if (!handover_to_ctl_ && alpha_ <= 0.0) startLieDown();
      }
    }
    if (mode_ == PipelineMode::LyingDown) {
      if (!posture_.step(dt, jc_, ctl_.config().gains.damping.kd.template replicate<L, 1>())) enterPassive();
    }
    t5 = clock::now();
    dg.stage_us[static_cast<int>(PipelineStage::Attitude)] = us(t1, t2);
    dg.stage_us[static_cast<int>(PipelineStage::Contact)] = us(t2, t3);
    dg.stage_us[static_cast<int>(PipelineStage::State)] = us(t3, t4);
    dg.stage_us[static_cast<int>(PipelineStage::Controller)] = us(t4, t5);
  }

  // ---- 6. safety: finite, within limits --------------------------------------------------
  if (!jc_.allFinite()) latchDamping(GuardFault::StateNotFinite);
  for (int i = 0; i < nj; ++i) {
    jc_.q_des[i] = std::clamp(jc_.q_des[i], model_.q_min[i], model_.q_max[i]);
    jc_.v_des[i] = std::clamp(jc_.v_des[i], -model_.v_max[i], model_.v_max[i]);
    jc_.tau_ff[i] = std::clamp(jc_.tau_ff[i], -model_.tau_max[i], model_.tau_max[i]);
  }
  toLow(jc_, s.sequence);
  const JointVector tau = jc_.torque(last_q_, last_dq_);
  for (int i = 0; i < nj; ++i) {
    dg.max_torque = std::max(dg.max_torque, std::abs(tau[i]));
    if (have_tau_) dg.max_torque_step = std::max(dg.max_torque_step, std::abs(tau[i] - last_tau_[i]));
  }
  last_tau_ = tau;
  have_tau_ = true;
  dg.fault = fault;
  dg.fault_text = toString(fault);
  dg.latched = latched_;
  dg.mode = mode_;
  dg.mode_text = toString(mode_);
  const auto t6 = clock::now();
  dg.stage_us[static_cast<int>(PipelineStage::Safety)] = us(skip ? t1 : t5, t6);
  dg.stage_us[static_cast<int>(PipelineStage::Total)] = us(t0, t6);
  return out_;
}

}  // namespace quadctl::control
