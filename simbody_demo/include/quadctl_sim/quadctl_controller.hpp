#pragma once
// QuadctlController: quadctl's Controller (include/quadctl/control/) behind
// the harness interface.  State and command pass straight through (same
// conventions); the references logged are the planner's (CoM, orientation,
// feet, SRB forces) and the whole-body controller's contact forces.
// The configuration is quadctl's defaults (makeControllerConfig) unless a
// tuned one is passed; see docs/simulation.md for what was tried.
#include <cstdlib>
#include <string>
#include <vector>

#include "quadctl/control/controller.hpp"
#include "quadctl_sim/controller_interface.hpp"

namespace quadctl_sim {

/// quadctl's gait names, indexed by GaitType (ControllerOutput::gait).
inline std::vector<std::string> quadctlGaitNames() {
  std::vector<std::string> n;
  for (int g = 0; g < quadctl::planner::kGaitCount; ++g)
    n.push_back(quadctl::planner::gaitName(static_cast<quadctl::planner::GaitType>(g)));
  return n;
}

/// What the harness logs of a quadctl Controller after its tick (this
/// adapter's and the Pipeline's): the planner's references, the WBC's
/// contact forces, the identified friction and disturbance, QP failures
/// (WBC or the planner's force QP falling back) and the safe mode.
template <class ModelT, class Ctl>
void fillFromController(const Ctl& ctl, ControllerOutput<ModelT>& o) {
  const auto& dg = ctl.diagnostics();
  const auto& po = ctl.planner().output();
  o.estimates = {dg.joint_damping_estimate, dg.joint_coulomb_estimate, dg.disturbance.template head<3>().norm(),
                 dg.disturbance.template tail<3>().norm()};
  o.has_reference = dg.planner_ran;
  if (dg.planner_ran) {
    o.com_ref = po.com_pos;
    o.com_vel_ref = po.com_vel;
    o.R_ref = po.R;
    o.omega_ref = po.omega;
    for (int l = 0; l < ModelT::kLegs; ++l) {
      o.stance_ref[l] = po.stance[l];
      o.phase[l] = po.phase[l];
      o.foot_ref[l] = po.foot_pos[l];
      o.force_ref[l] = po.force[l];
    }
    o.gait = static_cast<int>(po.gait);
  }
  o.force_wbc = ctl.wholeBodyController().solution().force;
  o.safety_reason = static_cast<int>(dg.reason);
  o.qp_failed = dg.reason == quadctl::control::SafetyReason::WbcFailed || dg.planner.force_fallback;
  o.safe_mode = dg.safe_mode;
}

template <class ModelT>
class QuadctlController : public ControllerBase<ModelT> {
 public:
  static constexpr int L = ModelT::kLegs;
  static constexpr int nj = ModelT::nj;
  using Ctl = quadctl::control::Controller<ModelT>;
  using Config = typename Ctl::Config;
  using JV = typename ModelT::JointVector;

  explicit QuadctlController(const ModelT& model, std::string label = "quadctl::control::Controller (defaults)")
      : ctl_(model), label_(std::move(label)) {}
  QuadctlController(const ModelT& model, const Config& cfg, std::string label)
      : ctl_(model, cfg), label_(std::move(label)) {}

  /// Named configurations (presets) for comparisons from the command line:
  ///   default   makeControllerConfig(model): tuned planner gains, strict hierarchy, Table 3
  ///   table2    the paper's Table 2 planner PD gains (PdGains::table2())
  ///   table1    the paper's Table 1 SRB inertia instead of the composite one
  ///   weighted  one weighted QP instead of the strict hierarchy
  ///   paper     Table 3's weights as printed, no joint friction feed-forward
  ///             (the controller before issue 9)
  /// Returns false for an unknown name.
  /// ctrl_mu > 0: the friction coefficient of the planner's and the WBC's
  /// pyramids (default 0.6), e.g. 0.6 / sqrt(2) to inscribe the pyramid in the
  /// simulator's friction cone.
  static bool presetConfig(const ModelT& model, const std::string& preset, Config& cfg, double ctrl_mu = 0.0) {
    if (!presetOnly(model, preset, cfg)) return false;
    if (ctrl_mu > 0.0) {
      cfg.planner.force.mu = ctrl_mu;
      quadctl::control::configureFromModel(model, cfg);  // the WBC's mu follows the planner's
      cfg.wbc.mu = ctrl_mu;
    }
    return true;
  }

  /// One "key=value" override of a configuration (quadctl_sim --set), for
  /// experiments from the command line. Vector keys take one value (all
  /// axes) or three comma-separated ones. Keys:
  ///   wbc.com_kp wbc.com_kd wbc.ori_kp wbc.ori_kd wbc.swing_kp wbc.swing_kd
  ///   task.<task-name>.priority task.<task-name>.weight   (names: wbc::toString(TaskId))
  ///   stance_kp stance_kd swing_kp swing_kd damping_kd    (joint gains, every joint)
  ///   friction_comp coulomb_velocity                       (joint friction feed-forward)
  ///   dob.bandwidth dob.gain dob.max_force dob.max_torque  (base-wrench disturbance observer)
  ///   fe.enabled fe.forgetting fe.min_speed fe.settle_ticks fe.max_coulomb fe.max_damping fe.outlier_clip
  ///                                                        (joint friction identification)
  ///   planner.kp.<i> planner.kd.<i>                        (SRB PD, i = 0..5: x y z roll pitch yaw)
  /// Returns false (with a message in err) for an unknown key or a bad value.
  static bool applySetting(Config& cfg, const std::string& kv, std::string& err) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      err = "expected key=value, got '" + kv + "'";
      return false;
    }
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    std::vector<double> x;
    for (size_t i = 0; i <= v.size();) {
      const size_t j = std::min(v.find(',', i), v.size());
      char* end = nullptr;
      const std::string tok = v.substr(i, j - i);
      const double d = std::strtod(tok.c_str(), &end);
      if (tok.empty() || end == tok.c_str() || *end != 0 || !std::isfinite(d)) {
        err = "bad number '" + tok + "' in '" + kv + "'";
        return false;
      }
      x.push_back(d);
      i = j + 1;
    }
    auto vec3 = [&](quadctl::Vec3& t) {
      if (x.size() == 1) t.setConstant(x[0]);
      else if (x.size() == 3) t = quadctl::Vec3(x[0], x[1], x[2]);
      else return false;
      return true;
    };
    auto& g = cfg.wbc.gains;
    if (k == "wbc.com_kp") return vec3(g.com_kp);
    if (k == "wbc.com_kd") return vec3(g.com_kd);
    if (k == "wbc.ori_kp") return vec3(g.ori_kp);
    if (k == "wbc.ori_kd") return vec3(g.ori_kd);
    if (k == "wbc.swing_kp") return vec3(g.swing_kp);
    if (k == "wbc.swing_kd") return vec3(g.swing_kd);
    if (k == "stance_kp") return cfg.gains.stance.kp.setConstant(x[0]), true;
    if (k == "stance_kd") return cfg.gains.stance.kd.setConstant(x[0]), true;
    if (k == "swing_kp") return cfg.gains.swing.kp.setConstant(x[0]), true;
    if (k == "swing_kd") return cfg.gains.swing.kd.setConstant(x[0]), true;
    if (k == "damping_kd") return cfg.gains.damping.kd.setConstant(x[0]), true;
    if (k == "friction_comp") return cfg.gains.friction_compensation = x[0], true;
    if (k == "fe.enabled") return cfg.friction_estimator.enabled = x[0] != 0.0, true;
    if (k == "fe.forgetting") return cfg.friction_estimator.forgetting = x[0], true;
    if (k == "fe.min_speed") return cfg.friction_estimator.min_speed = x[0], true;
    if (k == "fe.settle_ticks") return cfg.friction_estimator.settle_ticks = static_cast<int>(x[0]), true;
    if (k == "fe.max_coulomb") return cfg.friction_estimator.max_coulomb = x[0], true;
    if (k == "fe.max_damping") return cfg.friction_estimator.max_damping = x[0], true;
    if (k == "fe.outlier_clip") return cfg.friction_estimator.outlier_clip = x[0], true;
    if (k == "dob.bandwidth") return cfg.disturbance.bandwidth = x[0], true;
    if (k == "dob.gain") return cfg.disturbance.gain = x[0], true;
    if (k == "dob.max_force") return cfg.disturbance.max_force.setConstant(x[0]), true;
    if (k == "dob.max_torque") return cfg.disturbance.max_torque.setConstant(x[0]), true;
    if (k == "coulomb_velocity") return cfg.gains.coulomb_velocity = x[0], true;
    if (k == "body.reanchor_position") return cfg.planner.body.reanchor_position = x[0], true;
    if (k == "recovery.speed") return cfg.planner.recovery.speed = x[0], true;
    if (k == "foothold.K") return cfg.planner.foothold.K = x[0], true;
    if (k == "foothold.max_reach") return cfg.planner.foothold.max_reach = x[0], true;
    if (k == "div.stand_com") return cfg.safety.divergence.stand_com = x[0], true;
    if (k == "div.warn_com") return cfg.safety.divergence.warn_com = x[0], true;
    if (k == "div.stand_orientation") return cfg.safety.divergence.stand_orientation = x[0], true;
    for (int i = 0; i < 6; ++i) {
      if (k == "planner.kp." + std::to_string(i)) return cfg.planner.force.gains.kp[i] = x[0], true;
      if (k == "planner.kd." + std::to_string(i)) return cfg.planner.force.gains.kd[i] = x[0], true;
    }
    for (int t = 0; t < quadctl::wbc::kTaskCount; ++t) {
      const std::string n = std::string("task.") + quadctl::wbc::toString(static_cast<quadctl::wbc::TaskId>(t));
      if (k == n + ".priority") return cfg.wbc.tasks[t].priority = static_cast<int>(x[0]), true;
      if (k == n + ".weight") return cfg.wbc.tasks[t].weight = x[0], true;
    }
    err = "unknown key '" + k + "'";
    return false;
  }

 private:
  static bool presetOnly(const ModelT& model, const std::string& preset, Config& cfg) {
    cfg = quadctl::control::makeControllerConfig(model);
    if (preset == "default") return true;
    if (preset == "table2") {
      cfg.planner.force.gains = quadctl::planner::PdGains::table2();
      return true;
    }
    if (preset == "table1") {
      cfg.srb_inertia = quadctl::control::SrbInertiaSource::Table1;
      quadctl::control::configureFromModel(model, cfg);
      return true;
    }
    if (preset == "paper") {  // the paper's Table 3 weights, no joint friction feed-forward
      cfg.wbc.tasks = quadctl::wbc::WbcConfig<nj>::table3();
      cfg.gains.friction_compensation = 0.0;
      return true;
    }
    if (preset == "weighted") {
      cfg.wbc.mode = quadctl::wbc::WbcMode::Weighted;
      return true;
    }
    return false;
  }

 public:
  Ctl& controller() { return ctl_; }
  std::string name() const override { return label_; }
  JV nominalJoints() const override { return ctl_.config().q_nominal; }
  double nominalHeight() const override { return ctl_.config().base_height; }
  std::vector<std::string> stageNames() const override {
    std::vector<std::string> n;
    for (int i = 0; i < quadctl::control::kStageCount && i < kMaxStages; ++i)
      n.push_back(quadctl::control::toString(static_cast<quadctl::control::Stage>(i)));
    return n;
  }
  std::vector<std::string> gaitNames() const override { return quadctlGaitNames(); }

  void reset(const ControllerInput<ModelT>&) override { ctl_.reset(); }

  const ControllerOutput<ModelT>& tick(const ControllerInput<ModelT>& in, const MotionCommand& cmd) override {
    st_.q = in.q;
    st_.v = in.v;
    st_.contact = in.contact;
    st_.time = in.t;
    const auto& jc = ctl_.tick(st_, cmd);
    auto& o = out_;
    o.cmd.q_des = jc.q_des;
    o.cmd.v_des = jc.v_des;
    o.cmd.tau_ff = jc.tau_ff;
    o.cmd.kp = jc.kp;
    o.cmd.kd = jc.kd;
    fillFromController(ctl_, o);
    const auto& dg = ctl_.diagnostics();
    for (int i = 0; i < quadctl::control::kStageCount && i < kMaxStages; ++i) o.stage_time[i] = 1e-6 * dg.stage_us[i];
    o.total_time = 1e-6 * dg.stage_us[static_cast<int>(quadctl::control::Stage::Total)];
    return o;
  }

 private:
  Ctl ctl_;
  std::string label_;
  typename Ctl::State st_;
  ControllerOutput<ModelT> out_;
};

}  // namespace quadctl_sim
