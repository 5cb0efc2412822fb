#pragma once
// Pass / fail of a run: the scenario's targets (issue 6 and issue 9) on the
// metrics of metrics.hpp, plus gates every run must pass whatever the
// scenario: no fall, every controller command finite, no QP failure (WBC
// or the planner's force QP falling back), no tick outside the normal
// mode, and with a state estimator in the loop its velocity, height and
// tilt errors. A run shortened by --duration skips the targets that need the
// whole profile (reference amplitudes, every gait, unevaluated kicks).
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "quadctl_sim/scenarios.hpp"

namespace quadctl_sim {

struct GateInput {
  bool fell = false;
  std::string fall_reason;
  bool full = true;                       ///< the whole scenario ran
  const std::map<std::string, double>* m = nullptr;
  const std::set<int>* gaits_seen = nullptr;
  bool strict_modes = true;               ///< gate on QP failures and safe-mode ticks
};

// Estimation gates (runs with a state estimate in the loop).
inline constexpr double kMaxEstVelocityRms = 0.1;  ///< m/s, world linear velocity of the trunk
inline constexpr double kMaxEstHeightRms = 0.01;   ///< m
inline constexpr double kMaxEstTiltRms = 0.02;     ///< rad, roll and pitch

/// The missed targets, one line each (empty: pass).
inline std::vector<std::string> evaluateGates(const Scenario& sc, const GateInput& in) {
  std::vector<std::string> f;
  const auto& M = *in.m;
  auto get = [&](const char* k) {
    auto it = M.find(k);
    return it == M.end() ? NAN : it->second;
  };
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) f.push_back(what);
  };
  char buf[200];
  need(!in.fell, "no fall (" + in.fall_reason + ")");
  need(get("non_finite_commands") == 0, "finite controller output");
  if (in.strict_modes) {
    std::snprintf(buf, sizeof buf, "no QP failure (%.0f ticks)", get("qp_failures"));
    need(get("qp_failures") == 0, buf);
    std::snprintf(buf, sizeof buf, "normal mode throughout (%.0f safe-mode ticks)", get("safe_mode_ticks"));
    need(get("safe_mode_ticks") == 0, buf);
  }
  // A controller that runs from sensors (the Pipeline) is also held to its
  // estimate: the tracking targets are on the true state, so a poor estimate
  // shows there too, but these name the cause. Yaw and horizontal position are
  // unobservable (they drift) and are reported, not gated.
  if (sc.gate_estimate && M.count("est_velocity_rms_error_mps")) {
    std::snprintf(buf, sizeof buf, "estimated base velocity RMS error %.3f <= %.2f m/s",
                  get("est_velocity_rms_error_mps"), kMaxEstVelocityRms);
    need(get("est_velocity_rms_error_mps") <= kMaxEstVelocityRms, buf);
    std::snprintf(buf, sizeof buf, "estimated height RMS error %.4f <= %.3f m", get("est_height_rms_error_m"),
                  kMaxEstHeightRms);
    need(get("est_height_rms_error_m") <= kMaxEstHeightRms, buf);
    std::snprintf(buf, sizeof buf, "estimated tilt RMS error %.4f <= %.3f rad", get("est_tilt_rms_error_rad"),
                  kMaxEstTiltRms);
    need(get("est_tilt_rms_error_rad") <= kMaxEstTiltRms, buf);
  }
  if (sc.max_yaw_drift >= 0 && M.count("est_yaw_drift_rad")) {
    std::snprintf(buf, sizeof buf, "estimated yaw drift %.4f <= %.2f rad", get("est_yaw_drift_rad"), sc.max_yaw_drift);
    need(std::abs(get("est_yaw_drift_rad")) <= sc.max_yaw_drift, buf);
  }
  if (sc.start_lying) {
    // Issue 10: from lying to the nominal height, no torque spike, then the
    // Controller (the trot after it is gated like any run: normal mode).
    need(!std::isnan(get("standup_handover_time_s")), "stand-up handed over to the Controller before the scenario clock");
    std::snprintf(buf, sizeof buf, "stand-up height error at the hand-over %.4f <= %.2f m", get("standup_height_error_m"),
                  sc.max_standup_height_error);
    need(get("standup_height_error_m") <= sc.max_standup_height_error, buf);
    std::snprintf(buf, sizeof buf, "stand-up max torque step %.3f <= %.1f N m/tick (peak |tau| %.1f N m)",
                  get("standup_max_torque_step_Nm"), sc.max_standup_torque_step, get("standup_peak_torque_Nm"));
    need(get("standup_max_torque_step_Nm") <= sc.max_standup_torque_step, buf);
  }
  if (sc.outage_start >= 0) {
    // Issue 10: a stale state ends in a safe, stated mode: latched damping
    // for a stale state, no feed-forward torque, no stiffness.
    need(get("outage_held_ticks") >= 1, "the last command held while the state was fresh enough");
    need(get("outage_stale_latched") == 1, "latched fault: state stale");
    need(get("outage_final_damping") == 1, "ends in damping");
    std::snprintf(buf, sizeof buf, "damping latched %.3f s into the %.3f s outage", get("outage_latch_delay_s"),
                  sc.outage_duration);
    need(get("outage_latch_delay_s") <= sc.outage_duration + 1e-9, buf);
    std::snprintf(buf, sizeof buf, "stays in damping after the latch (%.0f ticks not)",
                  get("outage_ticks_not_damping_after_latch"));
    need(get("outage_ticks_not_damping_after_latch") == 0, buf);
    std::snprintf(buf, sizeof buf, "zero feed-forward torque and stiffness after the latch (max |tau_ff| %g N m, max Kp %g)",
                  get("outage_max_tau_ff_after_latch_Nm"), get("outage_max_kp_after_latch"));
    need(get("outage_max_tau_ff_after_latch_Nm") == 0 && get("outage_max_kp_after_latch") == 0, buf);
    if (in.full) {
      std::snprintf(buf, sizeof buf, "damped for %.3f s >= %.2f s", get("outage_damped_time_s"),
                    sc.duration - sc.outage_start - sc.outage_duration - 0.01);
      need(get("outage_damped_time_s") >= sc.duration - sc.outage_start - sc.outage_duration - 0.01, buf);
    }
  }
  if (sc.name == "twist") {
    const double e = get("max_orientation_error_rad");
    std::snprintf(buf, sizeof buf, "max orientation error %.4f <= %.2f rad", e, sc.max_orientation_error);
    need(e <= sc.max_orientation_error, buf);
    if (in.full) {
      const double r = get("ref_amplitude_roll_rad"), p = get("ref_amplitude_pitch_rad"), y = get("ref_amplitude_yaw_rad");
      std::snprintf(buf, sizeof buf, "reference amplitude %.2f/%.2f/%.2f >= %.2f/%.2f/%.2f rad", r, p, y,
                    sc.min_amplitude[0], sc.min_amplitude[1], sc.min_amplitude[2]);
      need(r >= sc.min_amplitude[0] && p >= sc.min_amplitude[1] && y >= sc.min_amplitude[2], buf);
    }
  } else if (sc.name == "turn") {
    std::snprintf(buf, sizeof buf, "yaw-rate RMS error %.3f <= %.2f rad/s", get("rms_yaw_rate_error_radps"),
                  sc.max_rms_yaw_rate_error);
    need(get("rms_yaw_rate_error_radps") <= sc.max_rms_yaw_rate_error, buf);
    std::snprintf(buf, sizeof buf, "forward-speed RMS error %.3f <= %.2f m/s", get("rms_forward_speed_error_mps"),
                  sc.max_rms_forward_error);
    need(get("rms_forward_speed_error_mps") <= sc.max_rms_forward_error, buf);
  } else if (sc.name == "gaits") {
    std::snprintf(buf, sizeof buf, "height error outside trot-run %.3f <= %.2f m", get("max_height_error_m"),
                  sc.max_height_error);
    need(get("max_height_error_m") <= sc.max_height_error, buf);
    if (in.full && in.gaits_seen) {
      const auto& g = *in.gaits_seen;
      need(g.count(1) && g.count(2) && g.count(3) && g.count(4), "every moving gait appears");
    }
  } else if (sc.name == "push") {
    std::snprintf(buf, sizeof buf, "return distance %.3f <= %.2f m within %.0f s", get("return_distance_m"),
                  sc.max_return_distance, sc.return_window);
    if (in.full || get("pushes_evaluated") > 0) need(get("return_distance_m") <= sc.max_return_distance, buf);
    std::snprintf(buf, sizeof buf, "impulse %.2f >= %.1f N s", get("push_impulse_Ns"), sc.min_impulse);
    need(get("push_impulse_Ns") >= sc.min_impulse - 1e-9, buf);
  } else if (sc.name == "stand") {
    std::snprintf(buf, sizeof buf, "contact force sum error %.4f <= %.2f", get("max_force_sum_error"),
                  sc.max_force_sum_error);
    need(get("max_force_sum_error") <= sc.max_force_sum_error, buf);
  } else if (sc.name == "stiffness") {
    for (const char* a : {"roll", "pitch"}) {
      const double k = get((std::string("stiffness_") + a + "_Nm_per_rad").c_str());
      std::snprintf(buf, sizeof buf, "%s stiffness %.1f >= %.0f N m/rad", a, k, sc.min_stiffness_roll_pitch);
      if (in.full) need(k >= sc.min_stiffness_roll_pitch, buf);
    }
  }
  return f;
}

}  // namespace quadctl_sim
