#pragma once
// Single-rigid-body simulator for closed-loop planner tests without the full
// robot (paper eq. 5, orientation on SO(3)):
//   p' = v,  v' = sum f_i / m + g,  R' = R [w_B]x,
//   w_B' = I_B^-1 (R^T sum r_i x f_i - w_B x I_B w_B),  r_i = p_i - p.
// Semi-implicit Euler per substep, R <- R Exp(w_B h) (stays on SO(3)).
// Feet are ideal points: a foot that enters stance is pinned where the
// planner put it (its foot_pos that tick) and stays there; a swing foot
// follows the planner's reference exactly and carries no force. Stance
// forces are applied as given (zero-order hold over the tick) except that a
// foot cannot pull (f_z < 0 -> no force), so the test sees what the planner
// asked for, not a friction model. Optional imperfections stand in for the
// whole-body controller's force tracking: a first-order lag (a foot lands
// carrying no force) and a per-leg gain error; the body's true mass and
// inertia may also differ from the planner's.
#include <array>
#include <cmath>

#include "quadctl/planner/contact_force.hpp"
#include "quadctl/planner/state.hpp"

namespace quadctl::planner {

/// How the simulated body departs from the planner's commands (file comment).
template <int Legs>
struct SrbImperfections {
  double force_time_constant = 0.0;  ///< s, lag of applied behind commanded force (0: none)
  std::array<double, Legs> force_gain;  ///< applied = gain * commanded (per leg)
  SrbImperfections() { force_gain.fill(1.0); }
};

/// Single-rigid-body plant (eq. 5) for closed-loop planner tests; world frame
/// unless noted. Not part of the control tick.
template <int Legs>
class SrbSimulator {
 public:
  /// Body mass and inertia (body frame), gravity (m/s^2, world) and the number of
  /// integration substeps per step() (at least 1).
  explicit SrbSimulator(const SrbInertia& body = SrbInertia::table1(), const Vec3& gravity = Vec3(0.0, 0.0, -9.81),
                        int substeps = 4)
      : body_(body), g_(gravity), substeps_(substeps < 1 ? 1 : substeps) {}

  void setImperfections(const SrbImperfections<Legs>& imp) { imp_ = imp; }  ///< force lag and gain errors from the next step() on

  /// Body at rest at (p, R), all feet in stance at `feet`.
  void reset(const Vec3& p, const Mat3& R, const std::array<Vec3, Legs>& feet) {
    p_ = p;
    v_.setZero();
    R_ = R;
    wB_.setZero();
    feet_ = feet;
    stance_.fill(true);
    for (auto& f : applied_) f.setZero();
    t_ = 0.0;
  }

  /// Advance by dt with the planner's stance flags, foot references and forces (world).
  void step(double dt, const std::array<bool, Legs>& stance, const std::array<Vec3, Legs>& foot_ref,
            const std::array<Vec3, Legs>& force) {
    for (int i = 0; i < Legs; ++i) {
      if (!stance[i] || !stance_[i]) feet_[i] = foot_ref[i];  // swing follows; touch-down pins here
      stance_[i] = stance[i];
    }
    const Mat3 Iinv = body_.inertia.inverse();
    const double h = dt / substeps_;
    const double a = imp_.force_time_constant > 0.0 ? 1.0 - std::exp(-h / imp_.force_time_constant) : 1.0;
    for (int k = 0; k < substeps_; ++k) {
      Vec3 F = ext_force_, tau = Vec3::Zero();
      for (int i = 0; i < Legs; ++i) {
        const Vec3 target = stance_[i] ? Vec3(imp_.force_gain[i] * force[i]) : Vec3::Zero();
        applied_[i] += a * (target - applied_[i]);
        if (!stance_[i] || !(applied_[i].z() >= 0.0)) continue;
        F += applied_[i];
        tau += (feet_[i] - p_).cross(applied_[i]);
      }
      v_ += (F / body_.mass + g_) * h;
      p_ += v_ * h;
      const Vec3 tauB = R_.transpose() * tau;
      wB_ += Iinv * (tauB - wB_.cross(body_.inertia * wB_)) * h;
      R_ = R_ * expSO3(wB_ * h);
    }
    t_ += dt;
    R_ = 0.5 * R_ * (3.0 * Mat3::Identity() - R_.transpose() * R_);
  }

  /// Instantaneous velocity change (a kick): world linear and angular.
  void kick(const Vec3& dv, const Vec3& dw_world = Vec3::Zero()) {
    v_ += dv;
    wB_ += R_.transpose() * dw_world;
  }
  /// Constant external force on the CoM (world), e.g. a push.
  void setExternalForce(const Vec3& f) { ext_force_ = f; }

  /// The state as the planner measures it (CoM = the body's origin, omega world).
  MeasuredState<Legs> measured() const {
    MeasuredState<Legs> m;
    m.com_pos = p_;
    m.com_vel = v_;
    m.R = R_;
    m.omega = R_ * wB_;
    m.foot_pos = feet_;
    return m;
  }

  const Vec3& position() const { return p_; }  ///< m, CoM position, world
  const Vec3& velocity() const { return v_; }  ///< m/s, CoM velocity, world
  const Mat3& rotation() const { return R_; }  ///< body -> world
  Vec3 omegaWorld() const { return R_ * wB_; }  ///< rad/s, angular velocity, world
  const std::array<Vec3, Legs>& feet() const { return feet_; }  ///< m, foot points, world
  double time() const { return t_; }  ///< s, simulated time since reset()

 private:
  SrbInertia body_;
  Vec3 g_;
  int substeps_;
  Vec3 p_ = Vec3::Zero(), v_ = Vec3::Zero(), wB_ = Vec3::Zero(), ext_force_ = Vec3::Zero();
  Mat3 R_ = Mat3::Identity();
  std::array<Vec3, Legs> feet_{};
  std::array<bool, Legs> stance_{};
  std::array<Vec3, Legs> applied_{};
  SrbImperfections<Legs> imp_;
  double t_ = 0.0;
};

}  // namespace quadctl::planner
