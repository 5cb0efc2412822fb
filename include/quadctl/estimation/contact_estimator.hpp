#pragma once
// ContactEstimator<Legs>: probabilistic contact detection per foot in the
// style of Bledt et al., "Contact Model Fusion for Event-Based Locomotion in
// Unstructured Terrains" (MIT Cheetah 3, ICRA 2018). Each source gives a
// probability of contact, fused as a Kalman filter's steady state would
// fuse independent estimates of the same scalar (information-weighted mean):
//
//   gait phase   stance: p = 1/2 [erf(phi / (s sqrt2)) + erf((1 - phi) / (s sqrt2))]
//                swing:  1 - that      (0.5 at the planned switch, ~certain mid-phase)
//                standing (no scheduled switch): p_stand
//   foot force   p = Phi((f - f_mu) / f_sigma)     (Phi: standard normal CDF)
//   foot height  p = Phi((z_mu - z) / z_sigma)     z: sphere bottom above the ground
//   foot speed   p = Phi((s_mu - |v|) / s_sigma)   a loaded foot is at rest
//   p = sum w_i p_i / sum w_i,   w_i = information weights (ContactParams)
//
// Decision (per foot, hysteresis `hysteresis` around 0.5):
//   * planned swing, phase < early_min_phase: swing. The foot is still
//     unloading at lift-off; a force there is not a touch-down.
//   * planned swing, phase >= early_min_phase, p above threshold: EARLY
//     TOUCH-DOWN, stance, latched until the planned swing ends.
//   * planned stance, p above threshold: stance (touched).
//   * planned stance, not (yet) touched: LATE TOUCH-DOWN. The swing is
//     extended downward by the stated rule
//       extension = min(extension_speed * t_late, extension_max)
//     (m below the planned foothold, applied by the Controller to the foot
//     reference when its contact source is Estimated), until the foot touches.
//   * a planned stance that has not touched after missed_time (or half its
//     phase) is flagged MISSED (the extension stays at extension_max).
// Foot force: the sensor's normal force, or (robots without foot sensors)
// footForcesFromTorque() below: the quasi-static force that explains the
// measured joint torques.
#include <algorithm>
#include <array>
#include <cmath>

#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/rnea.hpp"

namespace quadctl::estimation {

/// Sources' models, weights and the decision rule of ContactEstimator (file comment).
struct ContactParams {
  double phase_sigma = 0.05;      ///< phase units: width of the uncertain band at a planned switch
  double p_stand = 0.9;           ///< phase prior of a stance with no scheduled lift-off (standing)
  double force_mu = 15.0;         ///< N, force at p = 0.5
  double force_sigma = 7.0;       ///< N
  double height_mu = 0.02;        ///< m, foot (sphere bottom) height at p = 0.5
  double height_sigma = 0.01;     ///< m
  double speed_mu = 0.3;          ///< m/s, foot speed at p = 0.5
  double speed_sigma = 0.15;      ///< m/s
  double w_phase = 1.0;  ///< information weight of the gait phase (the other weights: per source)
  double w_force = 2.0;           ///< foot force sensor
  double w_force_torque = 1.0;    ///< force estimated from joint torques (noisier)
  double w_height = 1.0;  ///< foot height (from the base state estimate)
  double w_speed = 0.5;  ///< foot speed (from the base state estimate)
  double threshold = 0.5;         ///< p above it: contact
  double hysteresis = 0.1;        ///< leaving contact needs p < threshold - hysteresis, entering > threshold + hysteresis
  double early_min_phase = 0.4;   ///< swing phase before which a force is lift-off, not touch-down
  double extension_speed = 0.25;  ///< m/s, late touch-down: how fast the foot reference keeps descending
  double extension_max = 0.04;    ///< m, deepest extension below the planned foothold
  double missed_time = 0.08;      ///< s of planned stance without a touch-down -> missed
};

/// What the estimator needs per foot this tick.
struct ContactLegInput {
  bool planned_stance = true;  ///< the gait schedule's stance flag
  double phase = 0.0;          ///< [0, 1) within the planned stance or swing
  bool scheduled = false;      ///< the planned stance / swing has a finite duration (false: standing)
  double force = 0.0;          ///< N, normal force on the foot (sensor or footForcesFromTorque)
  double height = 0.0;         ///< m, foot sphere bottom above the ground plane
  double speed = 0.0;          ///< m/s, foot point speed in world
};

/// What happened at a foot relative to the gait schedule this tick.
enum class ContactEvent : int {
  None = 0,  ///< as planned
  EarlyTouchDown,  ///< touched during the planned swing (switched to stance)
  LateTouchDown,   ///< planned stance, not touched yet (swing extended downward)
  Missed,          ///< planned stance never touched within missed_time
};

/// Name of an event for logs.
inline const char* toString(ContactEvent e) {
  switch (e) {
    case ContactEvent::None: return "none";
    case ContactEvent::EarlyTouchDown: return "early touch-down";
    case ContactEvent::LateTouchDown: return "late touch-down";
    case ContactEvent::Missed: return "missed touch-down";
  }
  return "unknown";
}

/// ContactEstimator's result for one foot.
struct ContactLegEstimate {
  double probability = 1.0;  ///< fused
  ///@{
  double p_phase = 1.0, p_force = 1.0, p_height = 1.0, p_speed = 1.0;  ///< per-source contact probabilities (file comment), each in [0, 1]
  ///@}
  bool contact = true;       ///< the decision (what the state estimator and the WBC use)
  ContactEvent event = ContactEvent::None;  ///< this tick's event
  double late_time = 0.0;    ///< s since the planned touch-down without contact
  double extension = 0.0;    ///< m, downward swing extension (late touch-down rule)
};

/// Per-foot contact probability and decision from the gait phase, the foot
/// force, height and speed (file comment). Heap-free.
template <int Legs>
class ContactEstimator {
 public:
  using Inputs = std::array<ContactLegInput, Legs>;  ///< one input per foot
  using Estimates = std::array<ContactLegEstimate, Legs>;  ///< one estimate per foot

  ContactParams params;  ///< may be changed between updates
  bool force_from_torque = false;  ///< the force input is footForcesFromTorque's (weight w_force_torque)

  /// All feet in contact until the first update.
  explicit ContactEstimator(const ContactParams& p = ContactParams()) : params(p) { reset(); }

  /// All feet in contact (a robot standing or lying), no events.
  void reset() {
    for (int l = 0; l < Legs; ++l) {
      est_[l] = ContactLegEstimate();
      prev_planned_[l] = true;
      touched_[l] = true;
    }
  }

  /// One tick (dt in s): fuse the sources, decide, detect events.
  const Estimates& update(const Inputs& in, double dt) {
    const ContactParams& P = params;
    for (int l = 0; l < Legs; ++l) {
      const ContactLegInput& x = in[l];
      ContactLegEstimate& e = est_[l];
      const bool was_contact = e.contact;
      if (x.planned_stance != prev_planned_[l]) {  // a planned switch starts a new episode
        touched_[l] = false;
        e.late_time = 0.0;
        if (x.planned_stance && was_contact) touched_[l] = true;  // landed early: already down
      }
      prev_planned_[l] = x.planned_stance;

      e.p_phase = phaseProbability(x);
      e.p_force = cdf((x.force - P.force_mu) / P.force_sigma);
      e.p_height = cdf((P.height_mu - x.height) / P.height_sigma);
      e.p_speed = cdf((P.speed_mu - x.speed) / P.speed_sigma);
      const double wf = force_from_torque ? P.w_force_torque : P.w_force;
      const double wsum = P.w_phase + wf + P.w_height + P.w_speed;
      double p = (P.w_phase * e.p_phase + wf * e.p_force + P.w_height * e.p_height + P.w_speed * e.p_speed) / wsum;
      if (!std::isfinite(p)) p = x.planned_stance ? 1.0 : 0.0;  // bad inputs: trust the schedule
      e.probability = p;
      const bool above = was_contact ? p > P.threshold - P.hysteresis : p > P.threshold + P.hysteresis;

      e.event = ContactEvent::None;
      if (!x.planned_stance) {
        if (x.phase < P.early_min_phase) {
          e.contact = false;
        } else {
          if (above) touched_[l] = true;  // latched for the rest of this swing
          e.contact = touched_[l];
          if (e.contact) e.event = ContactEvent::EarlyTouchDown;
        }
        e.extension = 0.0;
        e.late_time = 0.0;
      } else {
        if (above) touched_[l] = true;
        e.contact = touched_[l] ? above : false;
        if (touched_[l]) {
          e.extension = 0.0;
          if (!e.contact) touched_[l] = false;  // lost contact (slip, lift): extend again
        } else {
          e.late_time += dt;
          e.extension = std::min(P.extension_speed * e.late_time, P.extension_max);
          const bool missed = e.late_time >= P.missed_time || (x.scheduled && x.phase >= 0.5);
          e.event = missed ? ContactEvent::Missed : ContactEvent::LateTouchDown;
        }
      }
    }
    return est_;
  }

  const Estimates& estimates() const { return est_; }  ///< the last update's estimates
  /// The decisions (true: stance), per foot.
  std::array<bool, Legs> contacts() const {
    std::array<bool, Legs> c{};
    for (int l = 0; l < Legs; ++l) c[l] = est_[l].contact;
    return c;
  }
  /// Feet decided in stance.
  int numContacts() const {
    int n = 0;
    for (const auto& e : est_) n += e.contact;
    return n;
  }

  static double cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }  ///< standard normal CDF Phi(z)

 private:
  double phaseProbability(const ContactLegInput& x) const {
    if (!x.scheduled) return x.planned_stance ? params.p_stand : 1.0 - params.p_stand;
    const double s = params.phase_sigma * std::sqrt(2.0);
    const double phi = std::clamp(x.phase, 0.0, 1.0);
    const double in_stance = 0.5 * (std::erf(phi / s) + std::erf((1.0 - phi) / s));
    return x.planned_stance ? in_stance : 1.0 - in_stance;
  }

  Estimates est_{};
  std::array<bool, Legs> prev_planned_{};
  std::array<bool, Legs> touched_{};
};

/// Normal (world z) ground force on each foot that explains the measured
/// joint torques quasi-statically: h_l(q, v) = tau_l + J_l' F_l  =>
/// F_l = (J_l J_l' + eps I)^-1 J_l (h_l - tau_l), J_l the foot's world-aligned
/// Jacobian columns of leg l. Ignores the leg's own acceleration (a swinging
/// leg reads a few N). q, v: the full configuration / velocity (base pose in
/// q only matters through its orientation).
template <class ModelT>
void footForcesFromTorque(const ModelT& model, Data<ModelT>& data, const typename ModelT::ConfigVector& q,
                          const typename ModelT::TangentVector& v, const typename ModelT::JointVector& tau,
                          std::array<double, ModelT::kLegs>& normal_force) {
  constexpr int J = ModelT::kJointsPerLeg;
  nonLinearEffects(model, data, q, v);  // runs forwardKinematics(q, v)
  computeFootJacobians(model, data);
  for (int l = 0; l < ModelT::kLegs; ++l) {
    const Eigen::Matrix<double, 3, J> Jl = data.J_foot[l].template block<3, J>(0, 6 + l * J);
    const Eigen::Matrix<double, J, 1> b =
        data.h.template segment<J>(6 + l * J) - tau.template segment<J>(l * J);
    const Mat3 A = Jl * Jl.transpose() + 1e-6 * Mat3::Identity();
    const Vec3 F = A.ldlt().solve(Jl * b);
    normal_force[l] = std::isfinite(F.z()) ? F.z() : 0.0;
  }
}

}  // namespace quadctl::estimation
