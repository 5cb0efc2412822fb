#pragma once
// Controller<ModelT>: one control tick of the paper's framework (Fig. 1):
//
//   state (q, v, contact flags, time) + command (body twist, gait)
//     -> input checks (safety.hpp)
//     -> robot terms: FK, M, h, Jacobians, CoM (computeAllTerms, one FK pass)
//     -> MotionPlanner (planner/planner.hpp): body reference, gait,
//        footholds, swing references, SRB contact forces
//     -> WholeBodyController (wbc/): tasks, strict hierarchy, eq. 32
//     -> hybrid joint command (eqs. 59-61), safe mode on faults
//
//   auto model = quadctl::loadUrdf<4, 3>(path).model;
//   quadctl::control::Controller<decltype(model)> ctl(model);   // A1 defaults
//   ctl.config().wbc.mode = wbc::WbcMode::Weighted;              // optional
//   const auto& cmd = ctl.tick(state, command);                  // every dt
//   // cmd.q_des, v_des, tau_ff, kp, kd -> motors; ctl.diagnostics() -> log
//
// Configuration: control/controller_config.hpp (what is derived from the
// model, what may change between ticks, what needs reconfigure()).
//
// Extra WBC tasks (wbc/task_context.hpp): Controller<Model, MyTask<Model>>;
// cfg.wbc.extra_tasks[0] = {priority, weight}; ctl.extraTask<0>() is the
// task object.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>

#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/diagnostics.hpp"
#include "quadctl/control/disturbance_observer.hpp"
#include "quadctl/control/joint_command.hpp"
#include "quadctl/control/safety.hpp"
#include "quadctl/dynamics/all_terms.hpp"
#include "quadctl/dynamics/centroidal_momentum.hpp"
#include "quadctl/estimation/joint_friction_estimator.hpp"
#include "quadctl/planner/planner.hpp"
#include "quadctl/wbc/whole_body_controller.hpp"

namespace quadctl::control {

/// Measured state, per the convention of model.hpp.
template <class ModelT>
struct ControllerState {
  typename ModelT::ConfigVector q = ModelT::ConfigVector::Zero();  ///< q = [p_base (m), quat xyzw base -> world, joints (rad)], world frame
  typename ModelT::TangentVector v = ModelT::TangentVector::Zero();  ///< v = [v_base (m/s), omega (rad/s), both world (not Pinocchio's local frame, not the gyro's base frame) | qd (rad/s)]
  std::array<bool, ModelT::kLegs> contact{};  ///< measured contact flags per foot (used per ControllerConfig::contact_source)
  std::array<double, ModelT::kLegs> swing_extension{};              ///< m, lowering of a late foot's reference below the planned foothold (ContactSource::Estimated only)
  double time = 0.0;  ///< s, the state's time stamp
};

/// The operator command is the planner's MotionCommand (planner/state.hpp):
/// linear velocity in the heading frame, angular velocity in the body frame,
/// and an optional forced gait (GaitType::Stand to stand).
using planner::MotionCommand;


/// One control tick of the paper's framework (Fig. 1; file comment): state and
/// command in, the hybrid joint command (eqs. 59-61) out. Heap-free and noexcept
/// in tick(); construct once, outside the control loop.
template <class ModelT, class... ExtraTasks>
class Controller {
 public:
  static constexpr int kLegs = ModelT::kLegs;  ///< legs
  static constexpr int nj = ModelT::nj;  ///< joints
  using Config = ControllerConfig<ModelT>;  ///< configuration (controller_config.hpp)
  using State = ControllerState<ModelT>;  ///< measured state in
  using Command = MotionCommand;  ///< operator command (planner::MotionCommand)
  using Output = JointCommand<nj>;  ///< joint command out
  using Wbc = wbc::WholeBodyController<ModelT, ExtraTasks...>;  ///< the whole-body controller it runs
  using Planner = planner::MotionPlanner<kLegs>;  ///< the motion planner it runs
  using JointVector = typename ModelT::JointVector;  ///< per joint

  explicit Controller(const ModelT& model) : Controller(model, Config()) {}  ///< With the defaults completed from the model (throws ConfigError if they do not fit it).
  /// cfg is completed from the model and validated (configureFromModel,
  /// controller_config.hpp): throws ConfigError naming a bad field.
  Controller(const ModelT& model, const Config& cfg)
      : model_(model), cfg_(configured(model, cfg)), planner_(cfg_.planner), wbc_(model, cfg_.wbc),
        safety_(cfg_.safety) {
    frozen_.c = cfg_;
    valid_gains_ = cfg_.gains;
  }

  /// A new configuration for the construction-time fields (inputs, planner):
  /// completed and validated like the constructor's (throws ConfigError,
  /// the controller unchanged), then the controller is reset. Not real-time.
  void reconfigure(const Config& cfg) {
    Config c = configured(model_, cfg);
    cfg_ = c;
    planner_ = Planner(cfg_.planner);
    wbc_.reset(cfg_.wbc);  // in place: Wbc(model_, cfg) would be a ~430 KB temporary on the stack
    safety_ = SafetySupervisor(cfg_.safety);
    frozen_.c = cfg_;
    valid_gains_ = cfg_.gains;
    config_issue_ = ConfigIssue();
    reset();
  }

  /// Why the last tick reported SafetyReason::ConfigInvalid (ok() otherwise).
  const ConfigIssue& configIssue() const { return config_issue_; }

  /// One tick. Never allocates, never throws; always returns a finite command.
  const Output& tick(const State& in, const Command& command) noexcept;

  /// Forget the last valid command, the safety state and re-anchor the planner at the next tick.
  void reset() {
    safety_.reset();
    divergence_.reset();
    have_last_valid_ = false;
    reset_planner_ = true;
  }

  Config& config() { return cfg_; }  ///< configuration: live fields apply at the next tick, the others need reconfigure()
  const Config& config() const { return cfg_; }  ///< configuration
  const Diagnostics<kLegs>& diagnostics() const { return diag_; }  ///< the last tick's diagnostics
  const Output& output() const { return out_; }  ///< the last tick's command
  Planner& planner() { return planner_; }  ///< the motion planner
  const Planner& planner() const { return planner_; }  ///< the motion planner
  const Wbc& wholeBodyController() const { return wbc_; }  ///< the whole-body controller (report() for per-level details)
  /// The i-th extra WBC task object (its parameters and state; its priority
  /// and weight are config().wbc.extra_tasks[i]).
  template <int I>
  auto& extraTask() {
    return wbc_.template extraTask<I>();
  }
  const wbc::WbcReference<kLegs>& reference() const { return ref_; }  ///< the last tick's WBC reference (world frame)
  const Data<ModelT>& data() const { return data_; }  ///< the rigid-body terms of the last tick (computeAllTerms)
  /// Joint damping, Coulomb friction and armature error identified so far (joint_friction_estimator.hpp).
  const estimation::JointFrictionEstimator<ModelT>& frictionEstimator() const { return friction_; }
  const ModelT& model() const { return model_; }  ///< the robot

 private:
  static Config configured(const ModelT& model, Config cfg) {
    configureFromModel(model, cfg);
    return cfg;
  }

  // Live fields valid and construction-time ones unchanged; else config_issue_ says which.
  bool checkConfig() {
    config_issue_ = validateLiveConfig(cfg_);
    if (config_issue_.ok()) {
      if (const char* f = frozen_.changedField(cfg_)) {
        config_issue_.field = f;
        config_issue_.rule = "unchanged after construction (apply it with reconfigure())";
        config_issue_.value = 0.0;
      }
    }
    return config_issue_.ok();
  }

  template <class T>
  static double us(T a, T b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  }

  void limitCommand(const Command& c, planner::MotionCommand& pc, Diagnostics<kLegs>& dg, SafetyReason& warning) {
    pc.gait = c.gait;
    if (!c.lin_vel.allFinite() || !c.ang_vel.allFinite()) {
      pc.lin_vel.setZero();
      pc.ang_vel.setZero();
      dg.command_rejected = true;
      warning = SafetyReason::CommandNotFinite;
      return;
    }
    const Vec3& lv = cfg_.safety.max_lin_cmd;
    const Vec3& av = cfg_.safety.max_ang_cmd;
    for (int i = 0; i < 3; ++i) {
      pc.lin_vel[i] = std::clamp(c.lin_vel[i], -lv[i], lv[i]);
      pc.ang_vel[i] = std::clamp(c.ang_vel[i], -av[i], av[i]);
    }
    if (pc.lin_vel != c.lin_vel || pc.ang_vel != c.ang_vel) {
      dg.command_clamped = true;
      warning = SafetyReason::CommandClamped;
    }
  }

  void fillReference(const planner::PlannerOutput<kLegs>& po, const std::array<bool, kLegs>& measured,
                     const std::array<double, kLegs>& extension) {
    ref_.com_pos = po.com_pos;
    ref_.com_vel = po.com_vel;
    ref_.com_acc = po.com_acc;
    ref_.R = po.R;
    ref_.omega = po.omega;
    ref_.omega_dot = po.omega_dot;
    for (int l = 0; l < kLegs; ++l) {
      ref_.stance[l] = po.stance[l] && (cfg_.contact_source == ContactSource::Planned || measured[l]);
      ref_.foot_pos[l] = po.foot_pos[l];
      if (cfg_.contact_source == ContactSource::Estimated) {
        ref_.stance[l] = measured[l];
        if (po.stance[l] && !measured[l] && std::isfinite(extension[l])) ref_.foot_pos[l].z() -= extension[l];
      }
      ref_.foot_vel[l] = po.foot_vel[l];
      ref_.foot_acc[l] = po.foot_acc[l];
      ref_.force[l] = po.force[l];
    }
  }

  // Joint friction identification from the swing legs: the last command's
  // motor law, averaged over the last tick, against the rigid-body torque.
  void identifyFriction(const State& in) {
    const auto& fc = cfg_.friction_estimator;
    if (!friction_.started()) friction_.reset(fc, model_.damping, model_.friction, model_.armature);
    if (!sent_ || !fc.enabled) return;
    // Eq. 61 (JointCommand::torque) at both ends of the tick, each saturated as the motor does.
    const JointVector a = out_.torque(last_q_.template tail<nj>(), last_v_.template tail<nj>());
    const JointVector b = out_.torque(q_.template tail<nj>(), v_.template tail<nj>());
    JointVector tau_app;
    for (int i = 0; i < nj; ++i) {
      const double lim = model_.tau_max[i];
      tau_app[i] = 0.5 * (std::clamp(a[i], -lim, lim) + std::clamp(b[i], -lim, lim));
    }
    std::array<bool, kLegs> sampling{};
    for (int l = 0; l < kLegs; ++l) sampling[l] = !ref_.stance[l] && !in.contact[l] && !last_contact_[l];
    friction_.update(fc, data_.M, data_.h, v_, tau_app, sampling, planner_.params().dt);
  }

  // Damping: Kp = 0, Kd > 0; q_des the measured joints (valid state) or the
  // last commanded ones; tau_ff leg gravity compensation (valid state) or 0.
  void damping(bool state_ok) {
    JointVector q_hold = have_last_valid_ ? last_valid_.q_des : JointVector(JointVector::Zero());
    JointVector tau = JointVector::Zero();
    if (state_ok) {
      q_hold = q_.template tail<nj>();
      if (cfg_.safety.damping_torque == DampingTorque::LegGravity) {
        gravityTerm(model_, data_, q_);
        tau = data_.g.template tail<nj>();
        for (int i = 0; i < nj; ++i) tau[i] = std::clamp(tau[i], -model_.tau_max[i], model_.tau_max[i]);
      }
    }
    if (!q_hold.allFinite()) q_hold.setZero();
    if (!tau.allFinite()) tau.setZero();
    dampingJointCommand<ModelT>(q_hold, tau, valid_gains_, out_);
  }

  ModelT model_;
  Config cfg_;
  Data<ModelT> data_;
  Planner planner_;
  Wbc wbc_;
  SafetySupervisor safety_;
  DivergenceMonitor<kLegs> divergence_;
  planner::MeasuredState<kLegs> measured_;
  wbc::WbcReference<kLegs> ref_;
  typename ModelT::ConfigVector q_ = ModelT::ConfigVector::Zero();
  typename ModelT::TangentVector v_ = ModelT::TangentVector::Zero();
  JointVector w_ref_ = JointVector::Zero();  // reference joint velocity of the friction feed-forward
  DisturbanceObserver observer_;
  estimation::JointFrictionEstimator<ModelT> friction_;
  typename ModelT::ConfigVector last_q_ = ModelT::ConfigVector::Zero();  // state of the last tick
  typename ModelT::TangentVector last_v_ = ModelT::TangentVector::Zero();
  std::array<bool, kLegs> last_contact_{};
  bool sent_ = false;  // out_ went to the motors last tick
  Eigen::Matrix<double, 6, 1> observer_u_ = Eigen::Matrix<double, 6, 1>::Zero();  // wrench of the last forces
  Output out_, candidate_, last_valid_;
  bool have_last_valid_ = false;
  bool reset_planner_ = true;
  bool ticked_ = false;
  Diagnostics<kLegs> diag_;
  FrozenConfig<ModelT> frozen_;
  JointGainConfig<ModelT::kJointsPerLeg> valid_gains_;  // of the last valid configuration
  ConfigIssue config_issue_;
};

template <class ModelT, class... ExtraTasks>
auto Controller<ModelT, ExtraTasks...>::tick(const State& in, const Command& command) noexcept -> const Output& {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Diagnostics<kLegs>& dg = diag_;
  const std::uint64_t tick_no = dg.tick + (ticked_ ? 1 : 0);
  dg = Diagnostics<kLegs>();
  dg.tick = tick_no;
  ticked_ = true;
  dg.time = in.time;
  // Live configuration: applied when valid; otherwise the previous one stays and the tick is a fault.
  const bool config_ok = checkConfig();
  if (config_ok) {
    wbc_.config() = cfg_.wbc;
    safety_.config() = cfg_.safety;
    valid_gains_ = cfg_.gains;
  }

  // ---- input ------------------------------------------------------------------
  SafetyReason fault = SafetyReason::None;
  q_ = in.q;
  v_ = in.v;
  if (!config_ok) {
    fault = SafetyReason::ConfigInvalid;
  } else if (!in.q.allFinite() || !in.v.allFinite() || !std::isfinite(in.time)) {
    fault = SafetyReason::StateNotFinite;
  } else {
    const double qn = in.q.template segment<4>(3).norm();
    if (std::abs(qn - 1.0) > cfg_.safety.quaternion_tolerance) {
      fault = SafetyReason::QuaternionNotUnit;
    } else {
      q_.template segment<4>(3) /= qn;
      dg.quaternion_renormalised = std::abs(qn - 1.0) > 1e-12;  // more than round-off
    }
  }
  planner::MotionCommand pc;
  SafetyReason warning = SafetyReason::None;
  limitCommand(command, pc, dg, warning);
  if (divergence_.standing()) pc.gait = planner::GaitType::Stand;  // escalation (divergence_monitor.hpp)
  const auto t1 = clock::now();
  dg.stage_us[static_cast<int>(Stage::Input)] = us(t0, t1);

  auto t2 = t1, t3 = t1, t4 = t1;
  if (fault == SafetyReason::None) {
    // ---- robot terms ---------------------------------------------------------------
    computeAllTerms(model_, data_, q_, v_);  // one FK pass
    if (std::acos(std::clamp(data_.oMb.R(2, 2), -1.0, 1.0)) > cfg_.safety.max_tilt)
      fault = SafetyReason::BaseTiltExceeded;
    identifyFriction(in);
    t2 = clock::now();
    dg.stage_us[static_cast<int>(Stage::RobotTerms)] = us(t1, t2);
  } else {
    friction_.interrupt();
  }
  if (fault == SafetyReason::None) {
    // ---- planner ---------------------------------------------------------------------
    measured_.com_pos = data_.com;
    measured_.com_vel = data_.com_vel;
    measured_.R = data_.oMb.R;
    measured_.omega = v_.template segment<3>(3);
    measured_.foot_pos = data_.foot_pos;
    // Base-wrench disturbance observer: the centroidal momentum now against
    // the wrench the last tick's WBC forces should have produced.
    if (reset_planner_) observer_.stop();
    measured_.disturbance = cfg_.disturbance.gain * observer_.update(cfg_.disturbance, centroidalMomentum(model_, data_),
                                                                     observer_u_, planner_.params().dt);
    dg.disturbance = measured_.disturbance;
    if (reset_planner_) {
      planner_.reset(measured_);
      reset_planner_ = false;
      dg.planner_reset = true;
    }
    const planner::PlannerOutput<kLegs>& po = planner_.update(measured_, pc);
    dg.planner_ran = true;
    dg.planner = po.status;
    dg.gait = po.gait;
    t3 = clock::now();
    dg.stage_us[static_cast<int>(Stage::Planner)] = us(t2, t3);

    // ---- divergence monitor: reference vs measured, before the WBC acts ------------
    {
      const double e_R = logSO3(po.R.transpose() * data_.oMb.R).norm();
      const double e_c = (po.com_pos - data_.com).norm();
      const auto& ds = divergence_.update(cfg_.safety.divergence, e_R, e_c, po.stance, in.contact, planner_.params().dt);
      dg.divergence = ds.level;
      dg.orientation_error = ds.orientation_error;
      dg.com_error = ds.com_error;
      dg.missing_contact = ds.missing_contact;
      if (ds.level == DivergenceLevel::Damping) fault = SafetyReason::Diverged;
      else if (warning == SafetyReason::None && ds.level == DivergenceLevel::Stand) warning = SafetyReason::DivergenceStand;
      else if (warning == SafetyReason::None && ds.level == DivergenceLevel::Warning) warning = SafetyReason::DivergenceWarning;
    }

    // ---- whole-body controller -------------------------------------------------------
    fillReference(po, in.contact, in.swing_extension);
    dg.stance = ref_.stance;
    const typename Wbc::Solution& sol = wbc_.solve(data_, q_, v_, ref_);
    dg.wbc_ran = true;
    dg.wbc = wbc_.summary();
    if (!sol.success) fault = SafetyReason::WbcFailed;
    dg.constraints_relaxed = dg.wbc.hard_relaxed;
    if (dg.constraints_relaxed && warning == SafetyReason::None) warning = SafetyReason::ConstraintsRelaxed;
    t4 = clock::now();
    dg.stage_us[static_cast<int>(Stage::Wbc)] = us(t3, t4);

    if (fault == SafetyReason::None) {
      observer_u_.template head<3>() = data_.mass * model_.gravity;  // dh/dt of the commanded forces
      observer_u_.template tail<3>().setZero();
      for (int l = 0; l < kLegs; ++l) {
        observer_u_.template head<3>() += sol.force[l];
        observer_u_.template tail<3>() += (data_.foot_pos[l] - data_.com).cross(sol.force[l]);
      }
      referenceJointVelocity(model_, data_, ref_, 1e-4, w_ref_);
      const bool est = cfg_.friction_estimator.enabled;
      hybridJointCommand(model_, q_, v_, sol.vdot, sol.tau, ref_.stance, cfg_.gains, planner_.params().dt, candidate_,
                         &w_ref_, est ? &friction_.damping() : nullptr, est ? &friction_.coulomb() : nullptr,
                         est ? &friction_.armatureError() : nullptr);
      if (!candidate_.allFinite()) fault = SafetyReason::OutputNotFinite;
    }
  }

  // ---- safety and output -------------------------------------------------------------
  const bool state_ok = fault == SafetyReason::None || fault == SafetyReason::WbcFailed ||
                        fault == SafetyReason::OutputNotFinite || fault == SafetyReason::BaseTiltExceeded ||
                        fault == SafetyReason::Diverged;
  if (fault == SafetyReason::None) {
    bool resumed = false;
    const SafetyMode m = safety_.onGood(resumed);
    if (m == SafetyMode::Normal) {
      out_ = candidate_;
      last_valid_ = candidate_;
      have_last_valid_ = true;
    } else {
      damping(true);
    }
    if (resumed) reset_planner_ = true;  // re-anchor after a damping episode
    dg.reason = warning;
  } else {
    observer_.stop();  // its model of the applied wrench is void: restart on the next good tick
    const SafetyMode m = safety_.onFault(have_last_valid_);
    if (m == SafetyMode::HoldLast)
      out_ = last_valid_;
    else
      damping(state_ok);
    dg.reason = fault;
    if (m == SafetyMode::Damping) reset_planner_ = true;
  }
  last_q_ = q_;
  last_v_ = v_;
  last_contact_ = in.contact;
  sent_ = out_.allFinite();
  dg.joint_damping_estimate = friction_.damping().mean();
  dg.joint_coulomb_estimate = friction_.coulomb().mean();
  dg.joint_armature_error_estimate = friction_.armatureError().mean();
  dg.mode = safety_.mode();
  dg.safe_mode = dg.mode != SafetyMode::Normal;
  dg.fault_ticks = safety_.faultTicks();
  dg.reason_text = toString(dg.reason);
  for (int i = 0; i < nj; ++i)
    dg.max_torque_ratio = std::max(dg.max_torque_ratio, std::abs(out_.tau_ff[i]) / model_.tau_max[i]);
  const auto t5 = clock::now();
  dg.stage_us[static_cast<int>(Stage::JointCommand)] = us(fault == SafetyReason::None ? t4 : t1, t5);
  dg.stage_us[static_cast<int>(Stage::Total)] = us(t0, t5);
  return out_;
}

}  // namespace quadctl::control
