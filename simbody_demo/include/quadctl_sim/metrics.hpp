#pragma once
// ScenarioMetrics: what a run measured. The runner (runner.hpp) hands it
// one TickSample per control tick (ground truth, the controller's
// references and flags); finish() turns the accumulators into the named
// metrics of metrics.json. Every metric is taken over scenario time ts >= 0
// (after the settle).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "quadctl/spatial/so3.hpp"
#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/scenarios.hpp"

namespace quadctl_sim {

/// One tick as the metrics see it.
template <int L>
struct TickSample {
  double t = 0, ts = 0;
  quadctl::Vec3 base_pos = quadctl::Vec3::Zero();
  quadctl::Mat3 R = quadctl::Mat3::Identity();
  quadctl::Vec3 rpy = quadctl::Vec3::Zero();  ///< roll, pitch and unwrapped yaw
  quadctl::Vec3 rpy_ref = quadctl::Vec3::Zero();
  quadctl::Vec3 e_ori = quadctl::Vec3::Zero();  ///< Log(R_ref^T R)
  double v_fwd = 0, v_lat = 0, yaw_rate = 0;    ///< heading frame, body yaw rate
  double height = 0, height_ref = 0;
  double fz_sum = 0;
  double torque_ratio = 0;  ///< max |tau demanded| / tau_max
  bool saturated = false;
  std::array<quadctl::Vec3, L> foot_pos{};
  MotionCommand command;
  int gait = 0;
  bool qp_failed = false, safe_mode = false, command_finite = true;
  double ctrl_time = 0;
  std::array<double, kMaxStages> stage_time{};
  std::array<double, 4> estimates{NAN, NAN, NAN, NAN};  ///< ControllerOutput::estimates
  quadctl::Vec3 base_vel = quadctl::Vec3::Zero();  ///< true trunk origin velocity, world
  // The controller's state estimate (ControllerOutput::has_state_estimate).
  bool has_est = false;
  quadctl::Vec3 est_pos = quadctl::Vec3::Zero(), est_vel = quadctl::Vec3::Zero();
  quadctl::Mat3 est_R = quadctl::Mat3::Identity();
  // Start-up and stale-state scenarios.
  double nominal_height = 0;                 ///< the controller's nominal trunk height
  double tau_abs_max = 0, tau_step_max = 0;  ///< N m, max |tau applied| and max |tau(k) - tau(k-1)| over the joints
  double cmd_tau_ff_max = 0, cmd_kp_max = 0; ///< the command's max |tau_ff| and max Kp
  ModeStatus modes;                          ///< ControllerOutput::modes
};

template <int L>
class ScenarioMetrics {
 public:
  ScenarioMetrics(const Scenario& sc, const std::vector<Push>& pushes, double mg)
      : sc_(sc), pushes_(pushes), mg_(mg), dist_at_return_(pushes.size(), NAN), last_far_(pushes.size(), NAN),
        torque_defl_(sc.torques.size(), quadctl::Vec3::Zero()), torque_n_(sc.torques.size(), 0),
        R_before_(sc.torques.size(), quadctl::Mat3::Identity()) {}

  void add(const TickSample<L>& s) {
    if (!s.command_finite) ++bad_cmd_;
    last_modes_ = s.modes;
    if (sc_.start_lying && s.ts < -1e-9) addStartup(s);
    if (s.ts < -1e-9) return;
    // From the outage on only the outage's own metrics: the rest (tracking,
    // estimate, modes, QP) describe the trot before it.
    if (sc_.outage_start >= 0 && s.ts >= sc_.outage_start - 1e-9) {
      addOutage(s);
      return;
    }
    estimates_ = s.estimates;
    if (s.has_est) addEstimate(s);
    if (!have_start_) {
      p_start_ = s.base_pos;
      foot_start_ = s.foot_pos;
      have_start_ = true;
    }
    ++n_;
    const double oe = s.e_ori.norm();
    ori_max_ = std::max(ori_max_, oe);
    ori_sq_ += oe * oe;
    for (int a = 0; a < 3; ++a) {
      ori_axis_max_[a] = std::max(ori_axis_max_[a], std::abs(s.e_ori[a]));
      amp_ref_[a] = std::max(amp_ref_[a], std::abs(s.rpy_ref[a]));
      amp_meas_[a] = std::max(amp_meas_[a], std::abs(s.rpy[a]));
    }
    const double ef = s.command.lin_vel.x() - s.v_fwd, el = s.command.lin_vel.y() - s.v_lat, ey = s.command.ang_vel.z() - s.yaw_rate;
    fwd_sq_ += ef * ef;
    lat_sq_ += el * el;
    yaw_sq_ += ey * ey;
    const double he = std::abs(s.height - s.height_ref);
    h_all_ = std::max(h_all_, he);
    if (s.gait != 4) h_ = std::max(h_, he);  // trot-run has a flight phase
    tr_ = std::max(tr_, s.torque_ratio);
    sat_ += s.saturated ? 1 : 0;
    gaits_.insert(s.gait);
    qp_fail_ += s.qp_failed ? 1 : 0;
    safe_ += s.safe_mode ? 1 : 0;
    if (s.ts >= 0.5) {
      const double e = std::abs(s.fz_sum - mg_) / mg_;
      fz_max_ = std::max(fz_max_, e);
      fz_sum_ += e;
      ++fz_n_;
    }
    ctrl_sum_ += s.ctrl_time;
    ctrl_max_ = std::max(ctrl_max_, s.ctrl_time);
    for (int i = 0; i < kMaxStages; ++i) stage_sum_[i] += s.stage_time[i];
    const double dist = (s.base_pos.template head<2>() - p_start_.template head<2>()).norm();
    max_dev_ = std::max(max_dev_, dist);
    last_dist_ = dist;
    for (size_t i = 0; i < pushes_.size(); ++i) {
      const double tk = pushes_[i].start;
      const double tend = i + 1 < pushes_.size() ? pushes_[i + 1].start : 1e10;
      if (s.t >= tk && s.t < tend && dist > sc_.max_return_distance) last_far_[i] = s.t - tk;
      if (std::isnan(dist_at_return_[i]) && s.t >= tk + sc_.return_window - 1e-9) dist_at_return_[i] = dist;
    }
    if (sc_.gait == 0)
      for (int l = 0; l < L; ++l)
        slip_ = std::max(slip_, (s.foot_pos[l] - foot_start_[l]).template head<2>().norm());
    for (size_t i = 0; i < sc_.torques.size(); ++i) {
      const TorqueStep& st = sc_.torques[i];
      if (s.ts < st.start) R_before_[i] = s.R;  // last attitude before the step
      const double end = st.start + st.duration;
      if (s.ts >= end - st.measure && s.ts < end) {
        torque_defl_[i] += quadctl::logSO3(R_before_[i].transpose() * s.R);
        ++torque_n_[i];
      }
    }
  }

  /// The named metrics; `full` is false for a run shortened by --duration.
  void finish(std::map<std::string, double>& M, double settle, double duration) const {
    const double nw = std::max<long>(1, n_);
    M["max_orientation_error_rad"] = ori_max_;
    M["rms_orientation_error_rad"] = std::sqrt(ori_sq_ / nw);
    M["max_orientation_error_x_rad"] = ori_axis_max_[0];
    M["max_orientation_error_y_rad"] = ori_axis_max_[1];
    M["max_orientation_error_z_rad"] = ori_axis_max_[2];
    M["ref_amplitude_roll_rad"] = amp_ref_[0];
    M["ref_amplitude_pitch_rad"] = amp_ref_[1];
    M["ref_amplitude_yaw_rad"] = amp_ref_[2];
    M["amplitude_roll_rad"] = amp_meas_[0];
    M["amplitude_pitch_rad"] = amp_meas_[1];
    M["amplitude_yaw_rad"] = amp_meas_[2];
    M["rms_velocity_error_mps"] = std::sqrt((fwd_sq_ + lat_sq_) / nw);
    M["rms_forward_speed_error_mps"] = std::sqrt(fwd_sq_ / nw);
    M["rms_lateral_speed_error_mps"] = std::sqrt(lat_sq_ / nw);
    M["rms_yaw_rate_error_radps"] = std::sqrt(yaw_sq_ / nw);
    M["max_height_error_m"] = h_;
    M["max_height_error_all_gaits_m"] = h_all_;
    M["max_torque_ratio"] = tr_;
    M["saturated_tick_fraction"] = sat_ / nw;
    M["qp_failures"] = static_cast<double>(qp_fail_);
    M["safe_mode_ticks"] = static_cast<double>(safe_);
    M["final_joint_damping_estimate"] = estimates_[0];
    M["final_joint_coulomb_estimate"] = estimates_[1];
    M["final_disturbance_force_N"] = estimates_[2];
    M["final_disturbance_moment_Nm"] = estimates_[3];
    M["non_finite_commands"] = static_cast<double>(bad_cmd_);
    M["max_force_sum_error"] = fz_n_ ? fz_max_ : NAN;
    M["mean_force_sum_error"] = fz_n_ ? fz_sum_ / fz_n_ : NAN;
    M["ctrl_time_mean_ms"] = 1e3 * ctrl_sum_ / nw;
    M["ctrl_time_max_ms"] = 1e3 * ctrl_max_;
    M["max_deviation_m"] = max_dev_;
    M["base_drift_m"] = have_start_ ? last_dist_ : NAN;
    if (est_n_ > 0) {
      // Estimated vs true (docs/simulation.md): the estimator in the loop.
      M["est_velocity_rms_error_mps"] = std::sqrt(est_v_sq_ / est_n_);
      M["est_height_rms_error_m"] = std::sqrt(est_h_sq_ / est_n_);
      M["est_height_max_error_m"] = est_h_max_;
      M["est_tilt_rms_error_rad"] = std::sqrt(est_tilt_sq_ / est_n_);
      M["est_yaw_drift_rad"] = est_yaw_last_ - est_yaw0_;
      M["est_position_drift_m"] = est_drift_;
      M["distance_walked_m"] = walked_;
      M["est_position_drift_per_m"] = walked_ > 0.5 ? est_drift_ / walked_ : NAN;
    }
    if (sc_.gait == 0) M["max_foot_slip_m"] = slip_;
    if (!pushes_.empty()) {
      // A kick whose return window ends after a run shortened by --duration is
      // not evaluated; in a full run every kick is (NaN, e.g. after a fall, fails).
      double rd = 0, rt = 0, imp = 1e10;
      int evaluated = 0;
      for (size_t i = 0; i < pushes_.size(); ++i) {
        imp = std::min(imp, pushes_[i].impulse());
        if (pushes_[i].start + sc_.return_window > settle + duration + 1e-9) continue;
        ++evaluated;
        rd = std::max(rd, std::isnan(dist_at_return_[i]) ? INFINITY : dist_at_return_[i]);
        rt = std::max(rt, std::isnan(last_far_[i]) ? 0.0 : last_far_[i]);
      }
      M["return_distance_m"] = evaluated ? rd : NAN;
      M["pushes_evaluated"] = evaluated;
      M["return_time_s"] = rt;
      M["push_impulse_Ns"] = imp;
      M["pushes"] = static_cast<double>(pushes_.size());
    }
    if (sc_.start_lying) {
      M["standup_start_height_m"] = su_h0_;
      M["standup_min_height_m"] = su_min_h_;
      M["standup_handover_time_s"] = su_done_ ? su_time_ : NAN;  // simulation time (from lying)
      M["standup_height_error_m"] = su_done_ ? su_h_err_ : NAN;
      M["standup_peak_torque_Nm"] = su_peak_;
      M["standup_max_torque_step_Nm"] = su_step_;
    }
    if (sc_.outage_start >= 0) {
      M["outage_start_s"] = sc_.outage_start;
      M["outage_duration_s"] = sc_.outage_duration;
      M["outage_held_ticks"] = static_cast<double>(out_held_);
      M["outage_latch_delay_s"] = out_latched_ ? out_latch_ts_ - sc_.outage_start : NAN;
      M["outage_final_damping"] = out_n_ && last_modes_.damping ? 1.0 : 0.0;
      M["outage_stale_latched"] = out_n_ && last_modes_.stale_latched ? 1.0 : 0.0;
      M["outage_damped_time_s"] = out_latched_ ? out_last_ts_ - out_latch_ts_ : 0.0;
      M["outage_ticks_not_damping_after_latch"] = static_cast<double>(out_undamped_);
      M["outage_max_tau_ff_after_latch_Nm"] = out_latched_ ? out_tau_ff_ : NAN;
      M["outage_max_kp_after_latch"] = out_latched_ ? out_kp_ : NAN;
      M["outage_max_applied_torque_after_latch_Nm"] = out_latched_ ? out_tau_ : NAN;
      M["outage_final_height_m"] = out_n_ ? out_h_ : NAN;
    }
    static const char* axis[3] = {"roll", "pitch", "yaw"};
    for (size_t i = 0; i < sc_.torques.size(); ++i) {
      const TorqueStep& st = sc_.torques[i];
      const int a = st.axis;
      const double defl = torque_n_[i] ? torque_defl_[i][a] / torque_n_[i] : NAN;
      M[std::string("deflection_") + axis[a] + "_rad"] = defl;
      M[std::string("stiffness_") + axis[a] + "_Nm_per_rad"] =
          torque_n_[i] && std::abs(defl) > 1e-9 ? st.torque[a] / defl : (torque_n_[i] ? INFINITY : NAN);
    }
  }

  const std::set<int>& gaitsSeen() const { return gaits_; }
  const std::array<double, kMaxStages>& stageSum() const { return stage_sum_; }
  long samples() const { return n_; }
  /// The controller's mode machine at the last tick (ModeStatus).
  const ModeStatus& lastModes() const { return last_modes_; }
  /// The stand-up has handed over (ModeStatus::following seen in the settle).
  bool standupDone() const { return su_done_; }
  /// Damping was latched at or after the outage's start.
  bool outageLatched() const { return out_latched_; }

 private:
  const Scenario& sc_;
  std::vector<Push> pushes_;
  double mg_;
  long n_ = 0;
  double ori_max_ = 0, ori_sq_ = 0;
  std::array<double, 3> ori_axis_max_{0, 0, 0}, amp_ref_{0, 0, 0}, amp_meas_{0, 0, 0};
  double fwd_sq_ = 0, lat_sq_ = 0, yaw_sq_ = 0;
  double h_ = 0, h_all_ = 0, tr_ = 0;
  long sat_ = 0, qp_fail_ = 0, safe_ = 0, bad_cmd_ = 0;
  std::array<double, 4> estimates_{NAN, NAN, NAN, NAN};
  // Estimated vs true.
  long est_n_ = 0;
  double est_v_sq_ = 0, est_h_sq_ = 0, est_h_max_ = 0, est_tilt_sq_ = 0;
  double est_yaw0_ = 0, est_yaw_last_ = 0, est_drift_ = 0, walked_ = 0;
  quadctl::Vec3 est_e0_ = quadctl::Vec3::Zero(), p_prev_ = quadctl::Vec3::Zero();

  // Stand-up: everything from lying until the hand-over completes.
  double su_h0_ = NAN, su_min_h_ = INFINITY, su_time_ = NAN, su_h_err_ = NAN, su_peak_ = 0, su_step_ = 0;
  bool su_done_ = false;
  void addStartup(const TickSample<L>& s) {
    if (su_done_) return;
    if (std::isnan(su_h0_)) su_h0_ = s.base_pos.z();
    su_min_h_ = std::min(su_min_h_, s.base_pos.z());
    su_peak_ = std::max(su_peak_, s.tau_abs_max);
    su_step_ = std::max(su_step_, s.tau_step_max);
    if (s.modes.following) {
      su_done_ = true;
      su_time_ = s.t;
      su_h_err_ = std::abs(s.base_pos.z() - s.nominal_height);
    }
  }

  // Outage: from its start to the end of the run.
  ModeStatus last_modes_;
  long out_n_ = 0, out_held_ = 0, out_undamped_ = 0;
  bool out_latched_ = false;
  double out_latch_ts_ = NAN, out_last_ts_ = NAN, out_tau_ff_ = 0, out_kp_ = 0, out_tau_ = 0, out_h_ = NAN;
  void addOutage(const TickSample<L>& s) {
    ++out_n_;
    out_last_ts_ = s.ts;
    out_h_ = s.base_pos.z();
    if (s.modes.held_last) ++out_held_;
    if (!out_latched_ && s.modes.damping) {
      out_latched_ = true;
      out_latch_ts_ = s.ts;
    }
    if (!out_latched_) return;
    if (!s.modes.damping) ++out_undamped_;
    out_tau_ff_ = std::max(out_tau_ff_, s.cmd_tau_ff_max);
    out_kp_ = std::max(out_kp_, s.cmd_kp_max);
    out_tau_ = std::max(out_tau_, s.tau_abs_max);
  }

  void addEstimate(const TickSample<L>& s) {
    const quadctl::Vec3 e = s.est_pos - s.base_pos;
    const quadctl::Vec3 eR = quadctl::logSO3(s.R.transpose() * s.est_R);  // body-frame rotation error
    const double yaw_err = std::remainder(quadctl::yawOf(s.est_R) - quadctl::yawOf(s.R), 2.0 * M_PI);
    if (est_n_ == 0) {
      est_e0_ = e;
      est_yaw0_ = yaw_err;
      p_prev_ = s.base_pos;
    }
    ++est_n_;
    est_v_sq_ += (s.est_vel - s.base_vel).squaredNorm();
    est_h_sq_ += e.z() * e.z();
    est_h_max_ = std::max(est_h_max_, std::abs(e.z()));
    est_tilt_sq_ += eR.template head<2>().squaredNorm();
    est_yaw_last_ = est_yaw0_ + std::remainder(yaw_err - est_yaw0_, 2.0 * M_PI);
    est_drift_ = (e - est_e0_).template head<2>().norm();  // horizontal, since the scenario started
    walked_ += (s.base_pos - p_prev_).template head<2>().norm();
    p_prev_ = s.base_pos;
  }

  std::set<int> gaits_;
  double fz_max_ = 0, fz_sum_ = 0;
  long fz_n_ = 0;
  double ctrl_sum_ = 0, ctrl_max_ = 0;
  std::array<double, kMaxStages> stage_sum_{};
  quadctl::Vec3 p_start_ = quadctl::Vec3::Zero();
  std::array<quadctl::Vec3, L> foot_start_{};
  bool have_start_ = false;
  double max_dev_ = 0, last_dist_ = 0, slip_ = 0;
  std::vector<double> dist_at_return_, last_far_;
  std::vector<quadctl::Vec3> torque_defl_;
  std::vector<long> torque_n_;
  std::vector<quadctl::Mat3> R_before_;
};

}  // namespace quadctl_sim
