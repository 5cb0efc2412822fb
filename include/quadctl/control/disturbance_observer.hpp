#pragma once
// Base-wrench disturbance observer (not in the paper; issue 9).
//
// The planner's single-rigid-body force QP (eq. 24-28) assumes the feet push
// the body with the forces it plans. On a real robot they do not: joint
// damping and friction the model does not know, rotor inertia, a payload or
// a trunk lighter than the URDF all change the wrench that reaches the body.
// The centroidal momentum h = [P; L_G] (dynamics/centroidal_momentum.hpp)
// obeys, exactly,
//   dh/dt = u + d,   u = [sum f_i + m g; sum (p_i - c) x f_i],
// with f_i the forces the WBC commanded and d everything else. A first-order
// momentum observer (the generalised-momentum residual of De Luca, on the
// centroidal dynamics: no acceleration, no differentiation of noisy rates)
//   s_k = s_{k-1} + (u_{k-1} + r_{k-1}) dt,   r_k = K (h_k - s_k)
// makes r a low-pass of d with time constant 1/K. The planner subtracts
// `gain` r from the wrench it asks of the feet (MeasuredState::disturbance),
// so a steady or slow disturbance is rejected with integral-like action and
// without the trunk's tiny effective inertia entering the gain. r is
// limited per axis (anti-windup: the observer state follows the limit).
#include <algorithm>

#include "quadctl/spatial/se3.hpp"

namespace quadctl::control {

/// Bandwidth, compensation and limits of the DisturbanceObserver (units per field).
struct DisturbanceObserverConfig {
  /// K, rad/s; 0 switches the observer off. 25 (a 40 ms time constant):
  /// fast against the 0.5-1 Hz body motions of walking and twisting, slow
  /// against the 2 ms tick. Measured in docs/robustness.md.
  double bandwidth = 25.0;
  double gain = 1.0;                          ///< fraction of the estimate the planner compensates
  Vec3 max_force = Vec3(40.0, 40.0, 60.0);    ///< N, |r| limit per world axis
  Vec3 max_torque = Vec3(30.0, 30.0, 30.0);   ///< N m, |r| limit per world axis
  bool enabled() const { return bandwidth > 0.0; }  ///< bandwidth > 0
};

/// First-order momentum observer of the base-wrench disturbance d (file comment):
/// r = [force N; moment N m about the CoM], world frame. Heap-free.
class DisturbanceObserver {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;  ///< linear over angular: momentum (kg m/s; kg m^2/s about the CoM) or wrench (N; N m), world

  /// Restart at momentum h with a zero estimate (start-up, after a fault).
  void reset(const Vec6& h) {
    s_ = h;
    r_.setZero();
    started_ = true;
  }
  void stop() { started_ = false; r_.setZero(); }  ///< Off: zero estimate; the next update() restarts it.
  bool started() const { return started_; }  ///< reset() (or a first update()) since the last stop()

  /// One tick: h the measured centroidal momentum now, u the model wrench of
  /// the forces commanded during the last tick. Returns the estimate r.
  const Vec6& update(const DisturbanceObserverConfig& c, const Vec6& h, const Vec6& u, double dt) {
    if (!c.enabled() || !h.allFinite() || !u.allFinite()) {
      stop();
      return r_;
    }
    if (!started_) {
      reset(h);
      return r_;
    }
    s_.noalias() += (u + r_) * dt;
    r_ = c.bandwidth * (h - s_);
    bool limited = false;
    for (int i = 0; i < 6; ++i) {
      const double lim = i < 3 ? c.max_force[i] : c.max_torque[i - 3];
      const double ri = std::clamp(r_[i], -lim, lim);
      limited = limited || ri != r_[i];
      r_[i] = ri;
    }
    if (limited) s_ = h - r_ / c.bandwidth;  // anti-windup: r = K (h - s) holds at the limit
    return r_;
  }
  const Vec6& estimate() const { return r_; }  ///< r, [force N; moment N m about the CoM], world

 private:
  Vec6 s_ = Vec6::Zero();
  Vec6 r_ = Vec6::Zero();
  bool started_ = false;
};

}  // namespace quadctl::control
