#pragma once
// MotionPlanner<Legs>: one planner tick (paper Sect. 2, Fig. 2):
//   body reference (eqs. 6-9) -> gait scheduler -> footholds (eq. 10) and
//   swing references (eqs. 11-16) -> contact-force QP (eqs. 17-28).
// Input: MeasuredState<Legs> + MotionCommand (state.hpp). Output:
// PlannerOutput<Legs>, what the whole-body controller consumes.
//
// Usage:
//   PlannerParams<4> p;                 // A1 defaults
//   p.force.body.mass = model_total_mass;  // the controller passes the model's
//   MotionPlanner<4> planner(p);        // (Table 1 is SrbInertia::table1())
//   planner.reset(measured);            // optional: first update() does it
//   const PlannerOutput<4>& out = planner.update(measured, command);  // every dt
//
// The body reference runs first so the gait is chosen from the speed the
// body is actually commanded to move at (after the limits), not the raw
// joystick value. All sizes are compile-time; update() never allocates.
#include <array>
#include <cmath>

#include "quadctl/planner/body_reference.hpp"
#include "quadctl/planner/contact_force.hpp"
#include "quadctl/planner/foothold.hpp"
#include "quadctl/planner/gait.hpp"
#include "quadctl/planner/state.hpp"
#include "quadctl/planner/swing.hpp"

namespace quadctl::planner {

/// What happened in a tick besides the nominal path.
struct PlannerStatus {
  bool command_clamped = false;       ///< a speed or tilt limit cut the command
  bool command_rejected = false;      ///< the command was not finite; zero used
  bool accel_limited = false;         ///< the acceleration limit is ramping the command (normal)
  bool reference_reanchored = false;  ///< the reference jumped to the measured state
  bool measurement_invalid = false;   ///< the measured state had NaN/Inf; planned from the reference
  bool force_fallback = false;        ///< the contact-force QP failed; see force_source
  bool force_limits_active = false;   ///< the QP hit the friction pyramid or a normal-force bound
  bool gait_switched = false;         ///< the gait changed this tick
  bool gait_rejected = false;         ///< the forced gait was no GaitType value; stand used
  bool recovery_step = false;         ///< stepping out of the stand gait after a push (StepRecoveryParams)
  ForceSource force_source = ForceSource::NoContact;  ///< where the planned forces came from
  qp::Status qp_status = qp::Status::Optimal;  ///< the force QP's status (meaningless for NoContact)
  int qp_iterations = 0;  ///< the force QP's active-set changes
};

/// One tick of the plan. World frame everywhere; legs FL, FR, RL, RR for a quadruped.
template <int Legs>
struct PlannerOutput {
  double time = 0.0;  ///< s since reset, after this tick

  // Desired body motion (the body reference).
  Vec3 com_pos = Vec3::Zero();  ///< m, desired CoM position
  Vec3 com_vel = Vec3::Zero();  ///< m/s, desired CoM velocity
  Vec3 com_acc = Vec3::Zero();  ///< m/s^2, desired CoM acceleration (feed-forward, without PD)
  Mat3 R = Mat3::Identity();      ///< desired base orientation, base -> world
  Vec3 omega = Vec3::Zero();  ///< rad/s, desired base angular velocity, world
  Vec3 omega_dot = Vec3::Zero();  ///< rad/s^2, desired base angular acceleration (feed-forward)

  // Per leg.
  std::array<bool, Legs> stance{};      ///< in contact (stance) this tick
  std::array<double, Legs> phase{};     ///< [0, 1) within the current stance or swing
  std::array<double, Legs> time_left{}; ///< s left in the current stance or swing (+inf: stance in stand)
  std::array<double, Legs> swing_duration{};  ///< s, T_sw of the current swing (stance: of the next one)
  std::array<Vec3, Legs> foot_pos{};  ///< m, reference; stance: the held foothold (foot at touch-down)
  std::array<Vec3, Legs> foot_vel{};  ///< m/s, reference; zero in stance
  std::array<Vec3, Legs> foot_acc{};  ///< m/s^2, reference; zero in stance
  std::array<Vec3, Legs> foothold{};  ///< m, planned landing point (swing), the held point (stance)
  std::array<Vec3, Legs> force{};  ///< N, desired ground force ON the body at the foot; zero in swing

  GaitType gait = GaitType::Stand;      ///< gait in use
  PlannerStatus status;  ///< what else happened this tick
};

/// Stepping out of the stand gait when pushed (issue 9). Standing, the
/// support polygon is all the robot has; a push that moves the CoM faster
/// than `speed` (horizontal, measured minus reference) switches to `gait`
/// so that the footholds (eq. 10) catch the robot, and back to the
/// requested gait once the error has stayed below `calm_speed` for `hold`.
/// It overrides a forced stand too (a pushed robot that keeps its feet
/// planted falls: A1, realistic plant, from 14 N s without stepping), never
/// a forced moving gait.
struct StepRecoveryParams {
  double speed = 0.3;              ///< m/s; <= 0: never step out of stand
  double calm_speed = 0.1;         ///< m/s
  double hold = 0.6;               ///< s
  GaitType gait = GaitType::Trot;  ///< the gait stepped in
};

/// Settings of every planner stage (A1 defaults; the Controller derives the
/// model-dependent ones, ControllerConfig).
template <int Legs>
struct PlannerParams {
  double dt = 0.002;           ///< s, tick period (the paper runs at 500 Hz)
  double swing_height = 0.08;  ///< h_f, m, foot clearance (eqs. 15-16)
  /// m: the gait speed is |v_xy| + turn_radius |w_z| (of the limited
  /// command), so turning on the spot steps. Force GaitType::Stand in the
  /// command for body twisting in place.
  double turn_radius = 0.2;
  GaitSchedulerParams<Legs> gait;  ///< gait table and selection
  BodyReferenceParams body;     ///< keep body.ground_height == foothold.ground_height
  FootholdParams<Legs> foothold;  ///< eq. 10 gains and limits
  ContactForceParams force;     ///< force.body: set mass/inertia from the robot model
  StepRecoveryParams recovery;  ///< stepping out of stand when pushed
};

/// One planner tick (paper Sect. 2, Fig. 2): body reference, gait, footholds,
/// swing references, contact forces (file comment). Heap-free.
template <int Legs>
class MotionPlanner {
 public:
  using Params = PlannerParams<Legs>;  ///< settings
  using Output = PlannerOutput<Legs>;  ///< what update() returns (world frame)

  /// With the given settings; the first update() resets at the measured state.
  explicit MotionPlanner(const Params& p = Params())
      : p_(p), gait_(p.gait), body_(p.body), foothold_(p.foothold), force_(p.force) {}

  /// Reference at the measured pose (level, nominal height, at rest), all
  /// feet held where measured, gait stand.
  void reset(const MeasuredState<Legs>& m) {
    body_.reset(m.com_pos, m.R);
    gait_.reset(GaitType::Stand);
    force_.reset();
    recovering_ = false;
    calm_time_ = 0.0;
    const auto& ref = body_.state();
    for (int i = 0; i < Legs; ++i) {
      hold_[i] = m.foot_pos[i].allFinite() ? m.foot_pos[i] : nominalFoot(i, ref.pos, yawOf(ref.R));
      start_[i] = hold_[i];
      target_[i] = hold_[i];
    }
    out_ = Output();
    fillFromReference();
    for (int i = 0; i < Legs; ++i) {
      out_.stance[i] = true;
      out_.foot_pos[i] = out_.foothold[i] = hold_[i];
    }
    initialized_ = true;
  }

  /// One tick of p.dt.
  const Output& update(const MeasuredState<Legs>& m, const MotionCommand& c) noexcept;

  const Output& output() const { return out_; }  ///< the last update()'s plan
  const Params& params() const { return p_; }  ///< settings
  GaitScheduler<Legs>& gaitScheduler() { return gait_; }  ///< the gait scheduler
  const GaitScheduler<Legs>& gaitScheduler() const { return gait_; }  ///< the gait scheduler
  BodyReference& bodyReference() { return body_; }  ///< the body reference
  const BodyReference& bodyReference() const { return body_; }  ///< the body reference
  FootholdPlanner<Legs>& footholdPlanner() { return foothold_; }  ///< the foothold planner
  ContactForcePlanner<Legs>& contactForcePlanner() { return force_; }  ///< the contact-force QP
  const ContactForcePlanner<Legs>& contactForcePlanner() const { return force_; }  ///< the contact-force QP

 private:
  Vec3 nominalFoot(int i, const Vec3& p, double yaw) const {
    Vec3 f = p + rotZ(yaw) * p_.foothold.hip_offset[i];
    f.z() = p_.foothold.ground_height;
    return f;
  }
  void fillFromReference() {
    const BodyReferenceState& r = body_.state();
    out_.com_pos = r.pos;
    out_.com_vel = r.vel;
    out_.com_acc = r.acc;
    out_.R = r.R;
    out_.omega = r.omega;
    out_.omega_dot = r.omega_dot;
  }

  Params p_;
  GaitScheduler<Legs> gait_;
  BodyReference body_;
  FootholdPlanner<Legs> foothold_;
  ContactForcePlanner<Legs> force_;
  // Step recovery: is the stand gait overridden, and for how long has the
  // velocity error been calm.
  bool recoveryStep(const MeasuredState<Legs>& m, const BodyReferenceState& ref, bool valid,
                    const std::optional<GaitType>& requested) {
    const StepRecoveryParams& r = p_.recovery;
    if (requested && *requested != GaitType::Stand) {  // a moving gait asked for: that one steps
      recovering_ = false;
      return false;
    }
    const double e = valid ? std::hypot(m.com_vel.x() - ref.vel.x(), m.com_vel.y() - ref.vel.y()) : 0.0;
    if (!recovering_ && r.speed > 0.0 && gait_.gait() == GaitType::Stand && e > r.speed) {
      recovering_ = true;
      calm_time_ = 0.0;
    }
    if (recovering_) {
      calm_time_ = e < r.calm_speed ? calm_time_ + p_.dt : 0.0;
      if (calm_time_ >= r.hold) recovering_ = false;
    }
    return recovering_;
  }

  std::array<Vec3, Legs> hold_{}, start_{}, target_{};
  Output out_;
  bool initialized_ = false;
  bool recovering_ = false;
  double calm_time_ = 0.0;
};

template <int Legs>
auto MotionPlanner<Legs>::update(const MeasuredState<Legs>& m, const MotionCommand& c) noexcept -> const Output& {
  if (!initialized_) reset(m);
  const double dt = p_.dt;
  const bool valid = m.valid();

  body_.update(dt, c.lin_vel, c.ang_vel, m.com_pos, m.R);
  const BodyReferenceState& ref = body_.state();
  const double speed = std::hypot(ref.v_body.x(), ref.v_body.y()) + p_.turn_radius * std::abs(ref.w_body.z());
  const bool recovery = recoveryStep(m, ref, valid, c.gait);
  gait_.update(dt, speed, recovery ? std::optional<GaitType>(p_.recovery.gait) : c.gait);

  // Planning inputs: measured, or the reference when the estimate is broken.
  const Vec3 pc = valid ? m.com_pos : ref.pos;
  const Vec3 vc = valid ? m.com_vel : ref.vel;
  const double yaw = valid ? yawOf(m.R) : yawOf(ref.R);
  const double yaw_rate = valid ? m.omega.z() : ref.omega.z();
  const double T_st = gait_.nominalStanceDuration();

  for (int i = 0; i < Legs; ++i) {
    const LegSchedule& L = gait_.leg(i);
    const Vec3 foot_meas = m.foot_pos[i].allFinite() ? m.foot_pos[i] : out_.foot_pos[i];
    if (L.lifted_off) start_[i] = foot_meas;  // eq. 13: p_s recorded at lift-off
    if (L.touched_down) hold_[i] = foot_meas;
    out_.stance[i] = L.stance;
    out_.phase[i] = L.phase;
    out_.time_left[i] = L.time_left;
    out_.swing_duration[i] = L.swing_duration;
    if (L.stance) {
      target_[i] = hold_[i];
      out_.foot_pos[i] = hold_[i];
      out_.foot_vel[i].setZero();
      out_.foot_acc[i].setZero();
    } else {
      target_[i] = foothold_.plan(i, pc, vc, yaw, yaw_rate, ref.vel, ref.omega.z(), T_st, L.time_left);
      const SwingSample s = swingReference(start_[i], target_[i], p_.swing_height, L.phase, L.swing_duration);
      out_.foot_pos[i] = s.pos;
      out_.foot_vel[i] = s.vel;
      out_.foot_acc[i] = s.acc;
    }
    out_.foothold[i] = target_[i];
  }

  const ContactForceResult<Legs>& fr = force_.compute(m, ref, out_.stance, dt);
  out_.force = fr.force;

  fillFromReference();
  out_.time += dt;
  out_.gait = gait_.gait();
  PlannerStatus& st = out_.status;
  const BodyReferenceFlags& bf = body_.flags();
  st.command_clamped = bf.command_clamped;
  st.command_rejected = bf.command_rejected;
  st.accel_limited = bf.accel_limited;
  st.reference_reanchored = bf.reanchored;
  st.measurement_invalid = !valid;
  st.force_fallback = fr.fallback();
  st.force_limits_active = fr.limits_active;
  st.gait_switched = gait_.switched();
  st.gait_rejected = gait_.forcedRejected();
  st.recovery_step = recovery;
  st.force_source = fr.source;
  st.qp_status = fr.qp_status;
  st.qp_iterations = fr.qp_iterations;
  return out_;
}

}  // namespace quadctl::planner
