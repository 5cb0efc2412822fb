#pragma once
// PipelineController<ModelT>: quadctl's Pipeline (control/pipeline.hpp)
// behind the harness interface. The robot side is simulated by SimRobotIo
// (robot_io.hpp): each tick the harness's raw measurement
// (ControllerInput::measurement, ground truth) becomes a noisy, biased,
// one-tick-late LowState; the Pipeline estimates contacts and the base
// state from it, runs the Controller and returns a LowCommand, which is
// applied by the simulated drivers. Ground truth is used for nothing else.
// Without a measurement (a harness that does not fill it) the LowState is
// built from ControllerInput's q, v without sensor errors.
// auto_stand: request the stand-up whenever the pipeline is Passive (the
// scenario starts lying or standing; either way it stands up first).
#include <string>
#include <vector>

#include "quadctl/control/pipeline.hpp"
#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/quadctl_controller.hpp"
#include "quadctl_sim/robot_io.hpp"

namespace quadctl_sim {

template <class ModelT>
class PipelineController : public ControllerBase<ModelT> {
 public:
  static constexpr int L = ModelT::kLegs;
  static constexpr int nj = ModelT::nj;
  using Pipe = quadctl::control::Pipeline<ModelT>;
  using JV = typename ModelT::JointVector;

  PipelineController(const ModelT& model, const typename Pipe::Ctl::Config& ctl_cfg,
                     const typename Pipe::Config& pipe_cfg, const RobotIoNoise& noise = RobotIoNoise(),
                     unsigned seed = 7, std::string label = "quadctl::control::Pipeline")
      : pipe_(model, ctl_cfg, pipe_cfg), io_(pipe_cfg.dt, noise, seed), label_(std::move(label)) {}
  explicit PipelineController(const ModelT& model)
      : PipelineController(model, quadctl::control::makeControllerConfig(model),
                           Pipe::defaultConfig(model, quadctl::control::makeControllerConfig(model))) {}

  bool auto_stand = true;

  Pipe& pipeline() { return pipe_; }
  SimRobotIo<ModelT>& io() { return io_; }
  const typename Pipe::LowState& lastLowState() const { return *ls_; }

  std::string name() const override { return label_; }
  double startupTime() const override {
    const auto& c = pipe_.config();
    const auto& su = c.startup;
    const double cal = c.calibrate_at_start ? 0.002 * c.state.calibration_ticks + 0.1 : 0.0;
    return cal + su.ramp_time + su.move_time + su.hold_time + su.handover_time + 0.1;
  }
  JV nominalJoints() const override { return pipe_.controller().config().q_nominal; }
  double nominalHeight() const override { return pipe_.controller().config().base_height; }
  std::vector<std::string> stageNames() const override {
    std::vector<std::string> n;
    for (int i = 0; i < quadctl::control::kPipelineStageCount && i < kMaxStages; ++i)
      n.push_back(quadctl::control::toString(static_cast<quadctl::control::PipelineStage>(i)));
    return n;
  }
  std::vector<std::string> gaitNames() const override { return quadctlGaitNames(); }

  void reset(const ControllerInput<ModelT>&) override { io_.reset(); }
  bool lyingJoints(JV& q) const override {
    for (int l = 0; l < L; ++l) q.template segment<ModelT::kJointsPerLeg>(ModelT::kJointsPerLeg * l) = pipe_.config().startup.q_lie;
    return true;
  }
  bool setStateDelivery(bool on) override {
    io_.setDelivering(on);
    return true;
  }

  const ControllerOutput<ModelT>& tick(const ControllerInput<ModelT>& in, const MotionCommand& cmd) override {
    if (in.measurement) {
      ls_ = &io_.read(*in.measurement);
    } else {
      fallback_.sequence++;
      fallback_.time = in.t;
      fallback_.q = in.q.template tail<nj>();
      fallback_.dq = in.v.template tail<nj>();
      fallback_.quat = in.q.template segment<4>(3);
      const quadctl::Mat3 R = quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(in.q));
      fallback_.gyro = R.transpose() * in.v.template segment<3>(3);
      fallback_.accel = R.transpose() * quadctl::Vec3(0, 0, 9.81);
      fallback_.has_foot_force = false;
      ls_ = &fallback_;
    }
    if (auto_stand && pipe_.mode() == quadctl::control::PipelineMode::Passive) pipe_.requestStandUp();
    const auto& lc = pipe_.tick(*ls_, cmd);
    auto& o = out_;
    o.cmd.q_des = lc.q_des;
    o.cmd.v_des = lc.dq_des;
    o.cmd.tau_ff = lc.tau_ff;
    o.cmd.kp = lc.kp;
    o.cmd.kd = lc.kd;
    const auto& pd = pipe_.diagnostics();
    const auto& ctl = pipe_.controller();
    if (pd.controller_ran) fillFromController(ctl, o);
    o.has_reference = pd.controller_ran && ctl.diagnostics().planner_ran;
    o.safe_mode = pd.mode != quadctl::control::PipelineMode::Active || pd.controller_safe_mode;
    o.safety_reason = pd.latched != quadctl::control::GuardFault::None ? 100 + static_cast<int>(pd.latched)
                                                                         : static_cast<int>(ctl.diagnostics().reason);
    if (!pd.controller_ran) o.qp_failed = false;
    for (int i = 0; i < quadctl::control::kPipelineStageCount && i < kMaxStages; ++i) o.stage_time[i] = 1e-6 * pd.stage_us[i];
    o.total_time = 1e-6 * pd.stage_us[static_cast<int>(quadctl::control::PipelineStage::Total)];
    using quadctl::control::GuardFault;
    using quadctl::control::PipelineMode;
    o.modes.has_modes = true;
    o.modes.following = pd.mode == PipelineMode::Active;
    o.modes.damping = pd.mode == PipelineMode::Damping;
    o.modes.stale_latched = pd.latched == GuardFault::StateStale;
    o.modes.held_last = pd.held_last;
    o.modes.mode = pd.mode_text;
    o.modes.latched = quadctl::control::toString(pd.latched);
    const auto& est = pipe_.stateEstimator();
    o.has_state_estimate = true;
    o.est_base_pos = est.q().template head<3>();
    o.est_base_vel = est.v().template head<3>();
    o.est_R = quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(est.q()));
    return o;
  }

 private:
  Pipe pipe_;
  SimRobotIo<ModelT> io_;
  std::string label_;
  typename Pipe::LowState fallback_;
  const typename Pipe::LowState* ls_ = &fallback_;
  ControllerOutput<ModelT> out_;
};

}  // namespace quadctl_sim
