#pragma once
// ControllerConfig<ModelT>: everything a Controller is configured with, and
// how it follows from the robot Model.
//
// The configuration story (one rule per kind of field):
//
//  1. Inputs (top-level fields): dt, ground_height, friction_mu,
//     inscribe_pyramid, srb_inertia, the leg-geometry fractions, the force
//     scales. They are read by configureFromModel, which the Controller
//     constructor (and reconfigure()) runs, so a value set here always takes
//     effect. A default-constructed ControllerConfig is therefore usable:
//     Controller(model, ControllerConfig<ModelT>{}) == Controller(model).
//
//  2. Derived fields (written by configureFromModel from the inputs and the
//     Model; see deriveAll for the list and the formulas): q_nominal,
//     base_height, planner.{dt, swing_height, body.nominal_height,
//     body.ground_height, foothold.ground_height, foothold.hip_offset,
//     foothold.max_reach, force.body, force.gravity, force.mu, force.f_max,
//     force.R}, wbc.{q_nominal, mu, f_max}, safety.{max_lin_cmd, max_ang_cmd}.
//     A derived field the user has set to a value other than the one last
//     derived is an OVERRIDE: it is kept (and stays kept on later
//     re-derivations) and the fields derived from it follow it (e.g. a
//     q_nominal override moves base_height and the CoM height). The record
//     of what was derived is `derived_` (bookkeeping, not a setting).
//
//  3. Live fields, read every tick (take effect on the next tick): wbc.*
//     (the derived ones included), gains, safety, contact_source.
//     Everything else (inputs, planner.*) is copied into the planner at
//     construction: changing it in config() afterwards is detected by the
//     next tick (SafetyReason::ConfigInvalid, safe mode; the field is named by
//     Controller::configIssue()); apply such a change with reconfigure(cfg),
//     which re-derives, validates and resets the controller (not real-time).
//
//  This header (setup code) is the only part of the control layer that uses
//  strings and exceptions; nothing here runs in tick except
//  validateLiveConfig.
//
//  Validation (validateConfig): every field has a stated range. At
//  construction and reconfigure() a violation throws ConfigError naming the
//  field, the rule and the value (setup code, where an exception is the
//  only way to refuse to build). At run time (tick, noexcept, no heap) the
//  live fields are checked again and a violation (e.g. dt <= 0, a NaN gain)
//  is the fault SafetyReason::ConfigInvalid: hold-last, then damping with the
//  last valid gains; the previous valid WBC and safety settings stay active.
//
// Derivation from the Model (makeControllerConfig = defaults +
// configureFromModel):
//   * Nominal posture: for each leg (hip about x, thigh and calf about y), hip
//     0 and the thigh/calf angles that put the foot point straight under the
//     thigh joint at stance_height_fraction x the leg reach (thigh length +
//     calf-to-foot length), knee bent the way the calf range allows. The A1
//     (two 0.2 m links) gets exactly (0, 0.8, -1.6) with the default fraction
//     cos(0.8). Other leg shapes: set q_nominal (an override).
//   * base_height: base origin height that puts the lowest foot sphere on
//     the ground (0.2987 m on the A1).
//   * SRB: mass = model.totalMass(); inertia = the composite inertia about the
//     CoM at the nominal stance (SrbInertiaSource::CompositeNominal) or the
//     paper's Table 1 (SrbInertiaSource::Table1).
//   * Hip offsets l_i of eq. 10: the horizontal position of each foot at the
//     nominal stance relative to the CoM, base frame (under the foot, not the
//     hip joint). Heights: foot points are sphere centres, so the planner's
//     ground plane for them is ground_height + foot_radius.
//   * Swing height and step reach: fractions of the leg reach (0.2, 0.45:
//     the A1's 0.08 m and 0.18 m).
//   * Force limits scale with the weight m g (planner 1.1 m g per foot, WBC
//     1.85 m g: 148 N and 249 N on the A1). The contact-force QP's force
//     weight R is force_regularisation / m^2, so that its trade-off against
//     the acceleration error (f ~ m a) does not depend on the mass.
//   * Friction: the planner's and the WBC's pyramid coefficient is
//     friction_mu (or friction_mu / sqrt 2, inscribed in the cone).
//   * Torque limits: the WBC (eq. 36) and the joint command use
//     model.tau_max (the URDF efforts) directly.
//   * Not derived, on purpose: the planner's PD gains and the WBC gains are
//     accelerations (1/s^2, 1/s) and weights, so they do not scale with mass
//     or inertia; the joint PD gains (gains, N m/rad) are per-robot settings
//     (the A1 and Go2 legs are of one size: 1.9 and 2.2 kg, reach 0.40 and
//     0.43 m).
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "quadctl/control/disturbance_observer.hpp"
#include "quadctl/control/joint_command.hpp"
#include "quadctl/control/safety.hpp"
#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/estimation/joint_friction_estimator.hpp"
#include "quadctl/planner/planner.hpp"
#include "quadctl/wbc/config.hpp"

namespace quadctl::control {

/// Where the planner's single-rigid-body inertia comes from: CompositeNominal (the
/// model's composite inertia about the CoM at the nominal stance) or Table1 (the
/// paper's Table 1).
enum class SrbInertiaSource : int { CompositeNominal = 0, Table1 };
/// Which feet the WBC treats as in contact.
enum class ContactSource : int {
  Planned = 0,         ///< the planner's stance flags (default; matches its forces)
  PlannedAndMeasured,  ///< planned stance AND measured contact (late touch-down stays swing)
  Estimated,           ///< the contact estimate (estimation/contact_estimator.hpp): early touch-down
                       ///< is stance; a late one stays swing, its foot reference lowered by
                       ///< State::swing_extension
};

/// A configuration that cannot be used (thrown by setup code).
struct ConfigError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The first invalid field found by validateConfig; static strings, no heap.
struct ConfigIssue {
  const char* field = nullptr;  ///< e.g. "wbc.gains.com_kp"
  const char* rule = nullptr;   ///< e.g. "finite and >= 0"
  double value = 0.0;           ///< the offending value (NaN-safe to print)
  bool ok() const { return field == nullptr; }  ///< no invalid field
  /// "invalid controller configuration: field = value (must be rule)" (allocates: setup code and logs).
  std::string message() const {
    if (ok()) return "configuration valid";
    std::ostringstream s;
    s << "invalid controller configuration: " << field << " = " << value << " (must be " << rule << ")";
    return s.str();
  }
};

template <class ModelT>
struct ControllerConfig;

namespace config_detail {
/// What configureFromModel last wrote into each derived field, and whether
/// the user has overridden it since (then it is kept).
template <class T>
struct Derived {
  T value{};
  bool overridden = false;
};
}  // namespace config_detail

/// Everything a Controller is configured with: inputs, fields derived from the
/// Model, live fields (file comment for which is which). SI units.
template <class ModelT>
struct ControllerConfig {
  static constexpr int kLegs = ModelT::kLegs;  ///< legs
  using JointVector = typename ModelT::JointVector;  ///< per joint

  // ---- inputs (read by configureFromModel) ----------------------------------------------
  double dt = 0.002;           ///< s, tick period (500 Hz as in the paper); fixed at construction
  double ground_height = 0.0;  ///< m, world z of the flat ground
  double friction_mu = 0.6;    ///< ground friction coefficient (cone), dimensionless
  bool inscribe_pyramid = true;  ///< pyramid bound mu / sqrt(2) per axis (inside the cone) instead of mu
  SrbInertiaSource srb_inertia = SrbInertiaSource::CompositeNominal;  ///< the planner's SRB inertia (planner.force.body)
  /// Nominal foot depth below the thigh joint, as a fraction of the leg reach
  /// (straight-leg length). cos(0.8): the A1's (0, 0.8, -1.6).
  double stance_height_fraction = 0.69670670934716539;
  double swing_height_fraction = 0.2;  ///< planner.swing_height / leg reach (A1: 0.08 m)
  double step_reach_fraction = 0.45;   ///< planner.foothold.max_reach / leg reach (A1: 0.18 m)
  double planner_force_max_per_weight = 1.1;  ///< planner.force.f_max / (m g), per foot
  double wbc_force_max_per_weight = 1.85;     ///< wbc.f_max / (m g), per foot (>= the planner's)
  double force_regularisation = 1.9e-3;       ///< kg^2 (s^2/m)^2 units: planner.force.R = this / m^2

  // ---- derived (see the header; an edited value is an override) --------------------------
  double base_height = 0.30;                    ///< m, base origin above the ground at the nominal stance
  JointVector q_nominal = JointVector::Zero();  ///< rad, nominal standing joint posture

  // ---- live (read every tick) and planner (fixed at construction) ------------------------
  ContactSource contact_source = ContactSource::Planned;  ///< live: which feet the WBC treats as in contact
  planner::PlannerParams<kLegs> planner;  ///< fixed at construction (partly derived)
  wbc::WbcConfig<ModelT::nj> wbc;  ///< live (partly derived)
  JointGainConfig<ModelT::kJointsPerLeg> gains;  ///< live: joint PD gains and friction feed-forward
  DisturbanceObserverConfig disturbance;  ///< base-wrench observer (disturbance_observer.hpp)
  /// Online joint damping / Coulomb identification feeding the friction feed-forward.
  estimation::JointFrictionEstimatorConfig friction_estimator;
  SafetyConfig safety;  ///< live (command limits derived)

  /// Bookkeeping of configureFromModel (what it derived last); not a setting.
  struct DerivedRecord {
    ///@{
    /// The value configureFromModel last derived for the config field of the same
    /// name (planner_*, wbc_*: planner.force.*, wbc.*), and whether the user has
    /// overridden it since.
    config_detail::Derived<double> base_height;
    config_detail::Derived<JointVector> q_nominal;
    config_detail::Derived<double> dt, swing_height, nominal_height, body_ground, foothold_ground, max_reach;
    config_detail::Derived<std::array<Vec3, kLegs>> hip_offset;
    config_detail::Derived<double> mass;
    config_detail::Derived<Mat3> inertia;
    config_detail::Derived<Vec3> gravity;
    config_detail::Derived<double> planner_mu, planner_f_max, planner_R, wbc_mu, wbc_f_max;
    config_detail::Derived<JointVector> wbc_q_nominal;
    config_detail::Derived<Vec3> max_lin_cmd, max_ang_cmd;
    ///@}
  } derived_;  ///< bookkeeping of the derivation, not a setting

  ControllerConfig() { recordDefaults(); }  ///< Defaults (A1 values); completed from the model by the Controller.

 private:
  void recordDefaults() {
    derived_.base_height.value = base_height;
    derived_.q_nominal.value = q_nominal;
    derived_.dt.value = planner.dt;
    derived_.swing_height.value = planner.swing_height;
    derived_.nominal_height.value = planner.body.nominal_height;
    derived_.body_ground.value = planner.body.ground_height;
    derived_.foothold_ground.value = planner.foothold.ground_height;
    derived_.max_reach.value = planner.foothold.max_reach;
    derived_.hip_offset.value = planner.foothold.hip_offset;
    derived_.mass.value = planner.force.body.mass;
    derived_.inertia.value = planner.force.body.inertia;
    derived_.gravity.value = planner.force.gravity;
    derived_.planner_mu.value = planner.force.mu;
    derived_.planner_f_max.value = planner.force.f_max;
    derived_.planner_R.value = planner.force.R;
    derived_.wbc_mu.value = wbc.mu;
    derived_.wbc_f_max.value = wbc.f_max;
    derived_.wbc_q_nominal.value = wbc.q_nominal;
    derived_.max_lin_cmd.value = safety.max_lin_cmd;
    derived_.max_ang_cmd.value = safety.max_ang_cmd;
  }
};

// ---- geometry -------------------------------------------------------------------------------

/// Leg reach: thigh length (thigh joint to calf joint) + calf length (calf
/// joint to foot point), of leg l (three-joint legs).
template <class ModelT>
double legReach(const ModelT& model, int l) {
  static_assert(ModelT::kJointsPerLeg == 3, "legReach: three-joint legs (hip, thigh, calf)");
  return model.joint_placement[ModelT::jointIndex(l, 2)].p.norm() + model.foot_offset[l].norm();
}

/// The nominal posture of the header (foot under the thigh joint at
/// height_fraction x reach). Throws ConfigError for a leg that is not hip
/// about x, thigh and calf about y (set q_nominal then), or when the posture
/// is outside the joint limits.
template <class ModelT>
typename ModelT::JointVector nominalPosture(const ModelT& model, double height_fraction) {
  using JV = typename ModelT::JointVector;
  if constexpr (ModelT::kJointsPerLeg != 3) {
    (void)model;
    (void)height_fraction;
    throw ConfigError("nominalPosture: derived for three-joint legs only; set ControllerConfig::q_nominal");
    return JV::Zero();
  } else {
    if (!(height_fraction > 0.0 && height_fraction < 1.0))
      throw ConfigError("stance_height_fraction must be in (0, 1)");
    JV q = JV::Zero();
    for (int l = 0; l < ModelT::kLegs; ++l) {
      const int ih = ModelT::jointIndex(l, 0), it = ih + 1, ic = ih + 2;
      const double ax = model.joint_axis[ih].x(), sb = model.joint_axis[it].y(), sc = model.joint_axis[ic].y();
      const bool shape = std::abs(std::abs(ax) - 1.0) < 1e-9 && std::abs(std::abs(sb) - 1.0) < 1e-9 &&
                         std::abs(std::abs(sc) - 1.0) < 1e-9 &&
                         model.joint_placement[it].R.isIdentity(1e-9) && model.joint_placement[ic].R.isIdentity(1e-9);
      if (!shape)
        throw ConfigError("nominalPosture: leg " + std::to_string(l) +
                          " is not hip about x, thigh and calf about y with unrotated joint frames; set "
                          "ControllerConfig::q_nominal");
      // Sagittal plane (x, z) of the thigh frame: calf joint t, foot f in the calf frame.
      const Vec3& t3 = model.joint_placement[ic].p;
      const Vec3& f3 = model.foot_offset[l];
      const double tx = t3.x(), tz = t3.z(), fx = f3.x(), fz = f3.z();
      const double nt = std::hypot(tx, tz), nf = std::hypot(fx, fz);
      const double h = height_fraction * (nt + nf);
      // |t + Ry(c) f| = h:  |t|^2 + |f|^2 + 2 (A cos c + B sin c) = h^2.
      const double A = tx * fx + tz * fz, B = tx * fz - tz * fx;
      const double kappa = (h * h - nt * nt - nf * nf) / (2.0 * std::hypot(A, B));
      if (!(std::abs(kappa) <= 1.0))
        throw ConfigError("nominalPosture: leg " + std::to_string(l) + " cannot reach the stance height");
      const double phi = std::atan2(B, A), dc = std::acos(kappa);
      // Two knees: pick the one inside the calf range (angles in joint units: axis sign sc).
      double best_c = 0.0, best_b = 0.0;
      bool found = false;
      for (double cr : {phi - dc, phi + dc}) {
        const double kx = tx + fx * std::cos(cr) + fz * std::sin(cr);
        const double kz = tz - fx * std::sin(cr) + fz * std::cos(cr);
        const double br = std::atan2(kx, -kz);  // rotates k onto -z
        const double c = std::remainder(cr, 2.0 * M_PI) / sc, b = br / sb;
        if (c >= model.q_min[ic] && c <= model.q_max[ic] && b >= model.q_min[it] && b <= model.q_max[it] &&
            0.0 >= model.q_min[ih] && 0.0 <= model.q_max[ih]) {
          best_c = c;
          best_b = b;
          found = true;
          break;
        }
      }
      if (!found)
        throw ConfigError("nominalPosture: leg " + std::to_string(l) +
                          ": the stance posture is outside the joint limits; set ControllerConfig::q_nominal or "
                          "stance_height_fraction");
      q[ih] = 0.0;
      q[it] = best_b;
      q[ic] = best_c;
    }
    return q;
  }
}

/// The A1's nominal posture (0, 0.8, -1.6) per three-joint leg, zero
/// otherwise: what nominalPosture(a1, cos 0.8) derives. For tests and
/// benchmarks written for the A1; the Controller derives its own.
template <class ModelT>
typename ModelT::JointVector nominalPosture() {
  typename ModelT::JointVector q = ModelT::JointVector::Zero();
  if constexpr (ModelT::kJointsPerLeg == 3)
    for (int l = 0; l < ModelT::kLegs; ++l) q.template segment<3>(3 * l) = Vec3(0.0, 0.8, -1.6);
  return q;
}

/// The nominal standing configuration: base at (0, 0, ground + base_height), level.
template <class ModelT>
typename ModelT::ConfigVector nominalConfiguration(const ModelT& model, double base_height,
                                                   const typename ModelT::JointVector& q_nominal,
                                                   double ground_height = 0.0) {
  typename ModelT::ConfigVector q = neutralConfiguration(model);
  q[2] = ground_height + base_height;
  q.template tail<ModelT::nj>() = q_nominal;
  return q;
}

/// Base height that puts the lowest foot sphere on the ground at posture q_nominal.
template <class ModelT>
double standingBaseHeight(const ModelT& model, const typename ModelT::JointVector& q_nominal) {
  Data<ModelT> d;
  forwardKinematics(model, d, nominalConfiguration(model, 0.0, q_nominal));
  double low = std::numeric_limits<double>::infinity();
  for (int l = 0; l < ModelT::kLegs; ++l) low = std::min(low, d.foot_pos[l].z());
  return -low + model.foot_radius;
}

/// Whole-robot rotational inertia about the CoM at q, in the base frame.
template <class ModelT>
Mat3 compositeInertiaAboutCom(const ModelT& model, const typename ModelT::ConfigVector& q) {
  Data<ModelT> d;
  forwardKinematics(model, d, q);
  centerOfMass(model, d);
  auto add = [&](const Inertia& I, const SE3& X, Mat3& acc) {
    const Mat3 R = X.R;
    const Vec3 r = X.act(I.c) - d.com;
    acc += R * I.Ic * R.transpose() + I.m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  };
  Mat3 Ic = Mat3::Zero();
  add(model.base_inertia, d.oMb, Ic);
  for (int i = 0; i < ModelT::nj; ++i) add(model.body_inertia[i], d.oMi[i], Ic);
  const Mat3& Rb = d.oMb.R;
  return Rb.transpose() * Ic * Rb;
}

// ---- validation -------------------------------------------------------------------------------

namespace config_detail {
inline bool nonneg(double x) { return std::isfinite(x) && x >= 0.0; }
inline bool pos(double x) { return std::isfinite(x) && x > 0.0; }
template <class V>
bool nonnegAll(const V& v, double& bad) {
  for (int i = 0; i < v.size(); ++i)
    if (!nonneg(v[i])) {
      bad = v[i];
      return false;
    }
  return true;
}
/// The issue of one bad field (the validators' common exit).
inline ConfigIssue fail(const char* field, const char* rule, double value) {
  ConfigIssue e;
  e.field = field;
  e.rule = rule;
  e.value = value;
  return e;
}
}  // namespace config_detail

/// The fields read every tick (wbc, gains, safety, contact_source); no heap.
template <class ModelT>
ConfigIssue validateLiveConfig(const ControllerConfig<ModelT>& c) {
  using namespace config_detail;
  double bad = 0.0;
  const auto& w = c.wbc;
  if (!(w.mode == wbc::WbcMode::Hierarchical || w.mode == wbc::WbcMode::Weighted))
    return fail("wbc.mode", "Hierarchical or Weighted", static_cast<int>(w.mode));
  for (const auto& t : w.tasks)
    if (!nonneg(t.weight)) return fail("wbc.tasks[].weight", "finite and >= 0", t.weight);
  // The extra task types' settings (task_context.hpp), named by index: a
  // bad weight would otherwise switch the user's task off without a word.
  static constexpr const char* kExtraWeight[] = {"wbc.extra_tasks[0].weight", "wbc.extra_tasks[1].weight",
                                                 "wbc.extra_tasks[2].weight", "wbc.extra_tasks[3].weight"};
  static_assert(sizeof(kExtraWeight) / sizeof(kExtraWeight[0]) == static_cast<std::size_t>(wbc::kMaxExtraTasks),
                "one name per extra task");
  for (int i = 0; i < wbc::kMaxExtraTasks; ++i)
    if (!nonneg(w.extra_tasks[i].weight)) return fail(kExtraWeight[i], "finite and >= 0", w.extra_tasks[i].weight);
  const auto& g = w.gains;
  if (!nonnegAll(g.com_kp, bad) || !nonnegAll(g.com_kd, bad)) return fail("wbc.gains.com_kp/kd", "finite and >= 0", bad);
  if (!nonnegAll(g.ori_kp, bad) || !nonnegAll(g.ori_kd, bad)) return fail("wbc.gains.ori_kp/kd", "finite and >= 0", bad);
  if (!nonnegAll(g.swing_kp, bad) || !nonnegAll(g.swing_kd, bad))
    return fail("wbc.gains.swing_kp/kd", "finite and >= 0", bad);
  if (!nonneg(g.posture_kp)) return fail("wbc.gains.posture_kp", "finite and >= 0", g.posture_kp);
  if (!nonneg(g.posture_kd)) return fail("wbc.gains.posture_kd", "finite and >= 0", g.posture_kd);
  if (!pos(w.mu)) return fail("wbc.mu", "finite and > 0", w.mu);
  if (!nonneg(w.f_min)) return fail("wbc.f_min", "finite and >= 0", w.f_min);
  if (!(std::isfinite(w.f_max) && w.f_max > w.f_min)) return fail("wbc.f_max", "finite and > wbc.f_min", w.f_max);
  if (!(w.torque_limit_scale > 0.0 && w.torque_limit_scale <= 1.0))
    return fail("wbc.torque_limit_scale", "in (0, 1] (a fraction of the URDF efforts)", w.torque_limit_scale);
  if (!w.q_nominal.allFinite()) return fail("wbc.q_nominal", "finite", std::numeric_limits<double>::quiet_NaN());
  if (!pos(w.rank_tolerance)) return fail("wbc.rank_tolerance", "finite and > 0", w.rank_tolerance);
  if (!pos(w.feasibility_tolerance)) return fail("wbc.feasibility_tolerance", "finite and > 0", w.feasibility_tolerance);
  if (!pos(w.multiplier_tolerance)) return fail("wbc.multiplier_tolerance", "finite and > 0", w.multiplier_tolerance);
  if (!pos(w.weighted_level_ratio)) return fail("wbc.weighted_level_ratio", "finite and > 0", w.weighted_level_ratio);
  if (!pos(w.weighted_hard_slack_weight))
    return fail("wbc.weighted_hard_slack_weight", "finite and > 0", w.weighted_hard_slack_weight);
  for (const auto* lg : {&c.gains.stance, &c.gains.swing, &c.gains.damping})
    if (!nonnegAll(lg->kp, bad) || !nonnegAll(lg->kd, bad)) return fail("gains.*.kp/kd", "finite and >= 0", bad);
  if (!nonneg(c.gains.friction_compensation))
    return fail("gains.friction_compensation", "finite and >= 0", c.gains.friction_compensation);
  if (!(std::isfinite(c.gains.coulomb_velocity) && c.gains.coulomb_velocity > 0.0))
    return fail("gains.coulomb_velocity", "finite and > 0", c.gains.coulomb_velocity);
  const auto& ob = c.disturbance;
  if (!nonneg(ob.bandwidth)) return fail("disturbance.bandwidth", "finite and >= 0 rad/s", ob.bandwidth);
  if (!(ob.bandwidth * c.dt < 1.0))
    return fail("disturbance.bandwidth", "below 1 / dt (the discrete observer is stable)", ob.bandwidth);
  if (!(std::isfinite(ob.gain) && ob.gain >= 0.0 && ob.gain <= 1.0))
    return fail("disturbance.gain", "in [0, 1]", ob.gain);
  if (!nonnegAll(ob.max_force, bad) || !nonnegAll(ob.max_torque, bad))
    return fail("disturbance.max_force/max_torque", "finite and >= 0", bad);
  const auto& fe = c.friction_estimator;
  if (!(fe.forgetting > 0.9 && fe.forgetting <= 1.0)) return fail("friction_estimator.forgetting", "in (0.9, 1]", fe.forgetting);
  if (!nonneg(fe.min_speed)) return fail("friction_estimator.min_speed", "finite and >= 0", fe.min_speed);
  if (!pos(fe.coulomb_velocity)) return fail("friction_estimator.coulomb_velocity", "finite and > 0", fe.coulomb_velocity);
  if (!nonneg(fe.max_damping) || !nonneg(fe.max_coulomb))
    return fail("friction_estimator.max_damping/max_coulomb", "finite and >= 0", std::min(fe.max_damping, fe.max_coulomb));
  if (!pos(fe.prior_std_damping) || !pos(fe.prior_std_coulomb) || !pos(fe.residual_std))
    return fail("friction_estimator.*_std", "finite and > 0", fe.residual_std);
  if (fe.settle_ticks < 0) return fail("friction_estimator.settle_ticks", ">= 0", fe.settle_ticks);
  if (!pos(fe.prior_std_armature)) return fail("friction_estimator.prior_std_armature", "finite and > 0", fe.prior_std_armature);
  if (!nonneg(fe.max_armature_error))
    return fail("friction_estimator.max_armature_error", "finite and >= 0", fe.max_armature_error);
  if (!(std::isfinite(fe.outlier_clip))) return fail("friction_estimator.outlier_clip", "finite", fe.outlier_clip);
  const auto& s = c.safety;
  if (s.hold_ticks < 0) return fail("safety.hold_ticks", ">= 0", s.hold_ticks);
  if (s.recovery_ticks < 1) return fail("safety.recovery_ticks", ">= 1", s.recovery_ticks);
  if (!(s.quaternion_tolerance > 0.0 && s.quaternion_tolerance < 1.0))
    return fail("safety.quaternion_tolerance", "in (0, 1)", s.quaternion_tolerance);
  if (!(s.max_tilt > 0.0 && s.max_tilt <= M_PI)) return fail("safety.max_tilt", "in (0, pi] rad", s.max_tilt);
  if (!(s.damping_torque == DampingTorque::Zero || s.damping_torque == DampingTorque::LegGravity))
    return fail("safety.damping_torque", "Zero or LegGravity", static_cast<int>(s.damping_torque));
  if (!nonnegAll(s.max_lin_cmd, bad)) return fail("safety.max_lin_cmd", "finite and >= 0", bad);
  if (!nonnegAll(s.max_ang_cmd, bad)) return fail("safety.max_ang_cmd", "finite and >= 0", bad);
  if (!(c.contact_source == ContactSource::Planned || c.contact_source == ContactSource::PlannedAndMeasured ||
        c.contact_source == ContactSource::Estimated))
    return fail("contact_source", "a ContactSource", static_cast<int>(c.contact_source));
  return ConfigIssue();
}

/// Every field: the inputs, the derived values, the planner, then the live fields.
template <class ModelT>
ConfigIssue validateConfig(const ControllerConfig<ModelT>& c) {
  using namespace config_detail;
  double bad = 0.0;
  if (!(pos(c.dt) && c.dt <= 0.1)) return fail("dt", "in (0, 0.1] s", c.dt);
  if (!std::isfinite(c.ground_height)) return fail("ground_height", "finite", c.ground_height);
  if (!pos(c.friction_mu)) return fail("friction_mu", "finite and > 0", c.friction_mu);
  if (!(c.srb_inertia == SrbInertiaSource::CompositeNominal || c.srb_inertia == SrbInertiaSource::Table1))
    return fail("srb_inertia", "CompositeNominal or Table1", static_cast<int>(c.srb_inertia));
  if (!(c.stance_height_fraction > 0.0 && c.stance_height_fraction < 1.0))
    return fail("stance_height_fraction", "in (0, 1)", c.stance_height_fraction);
  if (!(c.swing_height_fraction > 0.0 && c.swing_height_fraction < 1.0))
    return fail("swing_height_fraction", "in (0, 1)", c.swing_height_fraction);
  if (!(c.step_reach_fraction > 0.0 && c.step_reach_fraction < 1.0))
    return fail("step_reach_fraction", "in (0, 1)", c.step_reach_fraction);
  if (!pos(c.planner_force_max_per_weight))
    return fail("planner_force_max_per_weight", "finite and > 0", c.planner_force_max_per_weight);
  if (!(std::isfinite(c.wbc_force_max_per_weight) && c.wbc_force_max_per_weight >= c.planner_force_max_per_weight))
    return fail("wbc_force_max_per_weight", "finite and >= planner_force_max_per_weight", c.wbc_force_max_per_weight);
  if (!nonneg(c.force_regularisation)) return fail("force_regularisation", "finite and >= 0", c.force_regularisation);
  if (!c.q_nominal.allFinite()) return fail("q_nominal", "finite", std::numeric_limits<double>::quiet_NaN());
  if (!pos(c.base_height)) return fail("base_height", "finite and > 0", c.base_height);

  const auto& P = c.planner;
  if (P.dt != c.dt) return fail("planner.dt", "equal to dt (derived)", P.dt);
  if (!pos(P.swing_height)) return fail("planner.swing_height", "finite and > 0", P.swing_height);
  if (!nonneg(P.turn_radius)) return fail("planner.turn_radius", "finite and >= 0", P.turn_radius);
  if (!std::isfinite(P.recovery.speed)) return fail("planner.recovery.speed", "finite", P.recovery.speed);
  if (!nonneg(P.recovery.calm_speed)) return fail("planner.recovery.calm_speed", "finite and >= 0", P.recovery.calm_speed);
  if (!nonneg(P.recovery.hold)) return fail("planner.recovery.hold", "finite and >= 0", P.recovery.hold);
  if (!planner::isGaitType(P.recovery.gait))
    return fail("planner.recovery.gait", "a GaitType", static_cast<int>(P.recovery.gait));
  if (!(std::isfinite(P.body.reanchor_position) && P.body.reanchor_position > 0.0))
    return fail("planner.body.reanchor_position", "finite and > 0", P.body.reanchor_position);
  if (!pos(P.body.nominal_height)) return fail("planner.body.nominal_height", "finite and > 0", P.body.nominal_height);
  if (!std::isfinite(P.body.ground_height)) return fail("planner.body.ground_height", "finite", P.body.ground_height);
  if (P.body.ground_height != P.foothold.ground_height)
    return fail("planner.foothold.ground_height", "equal to planner.body.ground_height", P.foothold.ground_height);
  if (!nonnegAll(P.body.max_lin_vel, bad)) return fail("planner.body.max_lin_vel", "finite and >= 0", bad);
  if (!nonnegAll(P.body.max_ang_vel, bad)) return fail("planner.body.max_ang_vel", "finite and >= 0", bad);
  if (!nonnegAll(P.body.max_lin_acc, bad)) return fail("planner.body.max_lin_acc", "finite and >= 0", bad);
  if (!nonnegAll(P.body.max_ang_acc, bad)) return fail("planner.body.max_ang_acc", "finite and >= 0", bad);
  if (!pos(P.body.max_tilt)) return fail("planner.body.max_tilt", "finite and > 0", P.body.max_tilt);
  if (!nonneg(P.foothold.K)) return fail("planner.foothold.K", "finite and >= 0", P.foothold.K);
  if (!pos(P.foothold.max_reach)) return fail("planner.foothold.max_reach", "finite and > 0", P.foothold.max_reach);
  for (const auto& o : P.foothold.hip_offset)
    if (!o.allFinite()) return fail("planner.foothold.hip_offset", "finite", std::numeric_limits<double>::quiet_NaN());
  const auto& F = P.force;
  if (!pos(F.body.mass)) return fail("planner.force.body.mass", "finite and > 0", F.body.mass);
  if (!F.body.inertia.allFinite() || F.body.inertia.llt().info() != Eigen::Success)
    return fail("planner.force.body.inertia", "symmetric positive definite", F.body.inertia(0, 0));
  if (!nonnegAll(F.gains.kp, bad) || !nonnegAll(F.gains.kd, bad))
    return fail("planner.force.gains", "finite and >= 0", bad);
  if (!nonnegAll(F.Q, bad)) return fail("planner.force.Q", "finite and >= 0", bad);
  if (!nonneg(F.R)) return fail("planner.force.R", "finite and >= 0", F.R);
  if (!pos(F.mu)) return fail("planner.force.mu", "finite and > 0", F.mu);
  if (!nonneg(F.f_min)) return fail("planner.force.f_min", "finite and >= 0", F.f_min);
  if (!(std::isfinite(F.f_max) && F.f_max > F.f_min)) return fail("planner.force.f_max", "finite and > f_min", F.f_max);
  if (!F.gravity.allFinite()) return fail("planner.force.gravity", "finite", F.gravity.z());
  if (!nonneg(F.fallback_max_age)) return fail("planner.force.fallback_max_age", "finite and >= 0", F.fallback_max_age);
  if (c.wbc.mu < F.mu) return fail("wbc.mu", ">= planner.force.mu (the WBC must accept the planner's forces)", c.wbc.mu);
  if (c.wbc.f_max < F.f_max) return fail("wbc.f_max", ">= planner.force.f_max", c.wbc.f_max);
  return validateLiveConfig(c);
}

/// The construction-time fields a Controller copied into its planner: tick
/// compares them with config() to detect a change that would otherwise be
/// ignored (apply it with reconfigure()). Fixed-size, no heap.
template <class ModelT>
struct FrozenConfig {
  ControllerConfig<ModelT> c;  ///< the configuration at construction (its inputs, derived values and planner are compared)
  /// The first construction-time field of `now` that differs, or nullptr.
  const char* changedField(const ControllerConfig<ModelT>& now) const {
    if (now.dt != c.dt) return "dt";
    if (now.ground_height != c.ground_height) return "ground_height";
    if (now.friction_mu != c.friction_mu) return "friction_mu";
    if (now.inscribe_pyramid != c.inscribe_pyramid) return "inscribe_pyramid";
    if (now.srb_inertia != c.srb_inertia) return "srb_inertia";
    if (now.stance_height_fraction != c.stance_height_fraction) return "stance_height_fraction";
    if (now.swing_height_fraction != c.swing_height_fraction) return "swing_height_fraction";
    if (now.step_reach_fraction != c.step_reach_fraction) return "step_reach_fraction";
    if (now.planner_force_max_per_weight != c.planner_force_max_per_weight) return "planner_force_max_per_weight";
    if (now.wbc_force_max_per_weight != c.wbc_force_max_per_weight) return "wbc_force_max_per_weight";
    if (now.force_regularisation != c.force_regularisation) return "force_regularisation";
    if (now.base_height != c.base_height) return "base_height";
    if (!(now.q_nominal == c.q_nominal)) return "q_nominal";
    const auto &a = now.planner, &b = c.planner;
    if (a.dt != b.dt) return "planner.dt";
    if (a.swing_height != b.swing_height) return "planner.swing_height";
    if (a.turn_radius != b.turn_radius) return "planner.turn_radius";
    if (a.body.nominal_height != b.body.nominal_height) return "planner.body.nominal_height";
    if (a.foothold.max_reach != b.foothold.max_reach) return "planner.foothold.max_reach";
    if (a.foothold.K != b.foothold.K) return "planner.foothold.K";
    if (!(a.force.gains.kp == b.force.gains.kp) || !(a.force.gains.kd == b.force.gains.kd))
      return "planner.force.gains";
    if (!(a.force.Q == b.force.Q) || a.force.R != b.force.R) return "planner.force.Q/R";
    if (a.force.mu != b.force.mu) return "planner.force.mu";
    if (a.force.f_min != b.force.f_min || a.force.f_max != b.force.f_max) return "planner.force.f_min/f_max";
    if (a.force.body.mass != b.force.body.mass || !(a.force.body.inertia == b.force.body.inertia))
      return "planner.force.body";
    return nullptr;
  }
};

/// Throws ConfigError with the message of the first invalid field.
template <class ModelT>
void requireValidConfig(const ControllerConfig<ModelT>& c) {
  const ConfigIssue e = validateConfig(c);
  if (!e.ok()) throw ConfigError(e.message());
}

// ---- derivation -------------------------------------------------------------------------------

namespace config_detail {
/// field <- value unless the user has overridden it (changed it from what was last derived).
template <class T>
void derive(T& field, Derived<T>& rec, const T& value) {
  if (!rec.overridden && !(field == rec.value)) rec.overridden = true;
  if (!rec.overridden) field = value;
  rec.value = field;
}
}  // namespace config_detail

/// Fills the derived fields of cfg from its inputs and the model (see the
/// header), keeping overrides; throws ConfigError if the result is invalid.
template <class ModelT>
void configureFromModel(const ModelT& model, ControllerConfig<ModelT>& cfg) {
  using config_detail::derive;
  constexpr int L = ModelT::kLegs;
  auto& D = cfg.derived_;
  // Inputs first: a bad fraction or dt is reported as such, not as a geometry failure.
  {
    ControllerConfig<ModelT> probe;  // inputs only, derived fields valid defaults
    probe.dt = cfg.dt;
    probe.planner.dt = cfg.dt;
    probe.ground_height = cfg.ground_height;
    probe.friction_mu = cfg.friction_mu;
    probe.srb_inertia = cfg.srb_inertia;
    probe.stance_height_fraction = cfg.stance_height_fraction;
    probe.swing_height_fraction = cfg.swing_height_fraction;
    probe.step_reach_fraction = cfg.step_reach_fraction;
    probe.planner_force_max_per_weight = cfg.planner_force_max_per_weight;
    probe.wbc_force_max_per_weight = cfg.wbc_force_max_per_weight;
    probe.force_regularisation = cfg.force_regularisation;
    const ConfigIssue e = validateConfig(probe);
    if (!e.ok()) throw ConfigError(e.message());
  }
  if (D.q_nominal.overridden || !(cfg.q_nominal == D.q_nominal.value))
    derive(cfg.q_nominal, D.q_nominal, cfg.q_nominal);
  else
    derive(cfg.q_nominal, D.q_nominal, nominalPosture(model, cfg.stance_height_fraction));
  if (!cfg.q_nominal.allFinite())
    throw ConfigError(ConfigIssue{"q_nominal", "finite", std::numeric_limits<double>::quiet_NaN()}.message());
  derive(cfg.base_height, D.base_height, standingBaseHeight(model, cfg.q_nominal));

  double reach = 0.0;
  if constexpr (ModelT::kJointsPerLeg == 3) {
    for (int l = 0; l < L; ++l) reach += legReach(model, l) / L;
  } else {
    reach = cfg.base_height;  // no leg shape known: the standing height is the scale
  }
  const double m = model.totalMass();
  const double weight = m * model.gravity.norm();
  const auto q0 = nominalConfiguration(model, cfg.base_height, cfg.q_nominal, cfg.ground_height);
  Data<ModelT> d;
  forwardKinematics(model, d, q0);
  centerOfMass(model, d);

  auto& P = cfg.planner;
  derive(P.dt, D.dt, cfg.dt);
  derive(P.swing_height, D.swing_height, cfg.swing_height_fraction * reach);
  derive(P.foothold.max_reach, D.max_reach, cfg.step_reach_fraction * reach);
  derive(P.force.body.mass, D.mass, m);
  derive(P.force.body.inertia, D.inertia,
         cfg.srb_inertia == SrbInertiaSource::CompositeNominal ? compositeInertiaAboutCom(model, q0)
                                                                : planner::SrbInertia::table1().inertia);
  derive(P.force.gravity, D.gravity, model.gravity);
  const double foot_plane = cfg.ground_height + model.foot_radius;
  derive(P.body.ground_height, D.body_ground, foot_plane);
  derive(P.foothold.ground_height, D.foothold_ground, foot_plane);
  derive(P.body.nominal_height, D.nominal_height, d.com.z() - P.body.ground_height);
  std::array<Vec3, L> hips;
  for (int l = 0; l < L; ++l) {
    hips[l] = d.foot_pos[l] - d.com;  // base frame = world at the level nominal pose
    hips[l].z() = 0.0;
  }
  derive(P.foothold.hip_offset, D.hip_offset, hips);
  derive(P.force.mu, D.planner_mu, cfg.inscribe_pyramid ? cfg.friction_mu / std::sqrt(2.0) : cfg.friction_mu);
  derive(P.force.f_max, D.planner_f_max, cfg.planner_force_max_per_weight * weight);
  derive(P.force.R, D.planner_R, cfg.force_regularisation / (m * m));
  derive(cfg.wbc.q_nominal, D.wbc_q_nominal, cfg.q_nominal);
  derive(cfg.wbc.mu, D.wbc_mu, P.force.mu);
  derive(cfg.wbc.f_max, D.wbc_f_max, std::max(cfg.wbc_force_max_per_weight * weight, P.force.f_max));
  derive(cfg.safety.max_lin_cmd, D.max_lin_cmd, P.body.max_lin_vel);
  derive(cfg.safety.max_ang_cmd, D.max_ang_cmd, P.body.max_ang_vel);
  requireValidConfig(cfg);
}

/// Defaults for a model: the inputs' defaults, then configureFromModel.
template <class ModelT>
ControllerConfig<ModelT> makeControllerConfig(const ModelT& model) {
  ControllerConfig<ModelT> cfg;
  configureFromModel(model, cfg);
  return cfg;
}

}  // namespace quadctl::control
