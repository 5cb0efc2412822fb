#pragma once
// Kinematic-inertial base state estimator (linear Kalman filter in the style
// of Bledt et al., "MIT Cheetah 3", IROS 2018).  The paper uses an estimator
// it does not describe; this is the standard one for point-footed robots.
//
// Orientation and angular velocity are taken from the IMU (an attitude
// filter is assumed upstream); the filter estimates base position, base
// velocity and the foot positions, all in world:
//   x = [p; v; f_1 .. f_L]                                   (6 + 3L)
// Process: p' = p + v dt + a dt^2 / 2, v' = v + a dt, f' = f + u_l dt, with a
// the world acceleration of the base from the accelerometer (gravity
// removed) and u_l the rolling velocity of a stance foot (below).
// Measurements per leg (from leg kinematics, world-aligned, base-relative):
//   f_l - p = r_l            relative foot position
//   u_l - v = rdot_l         foot contact at rest:  f_l' = u_l = v + rdot_l
//   f_l.z   = ground height  (stance only)
// Rolling. f_l is the centre of a spherical foot of radius r. A foot that
// rolls without slipping has its contact point at rest and its centre
// moving at u_l = r w x n (w the world angular velocity of the foot's link,
// n the ground normal): a trotting A1 rolls at 2-3 rad/s, 0.04-0.06 m/s,
// which a point-foot filter reads as the base being that much slower
// (measured in simbody_demo, foot centre speed / link rate = 0.018 m,
// correlation 0.996). u_l = 0 is the point-foot filter.
// Slip. A foot that slides breaks u_l - v = rdot_l. Settings::slip_gate
// Huber-weights a stance foot's velocity row on how far it is from the
// stance foot that agrees best with the prediction: beyond slip_gate sigma
// its variance (and its drift noise) grow with the distance, so the filter
// leans on the other feet (on a 0.5-friction floor the A1's feet slide
// 0.1-0.3 m/s in a 1.8 rad/s turn). On by default (2 sigma); 0 turns it off.
// A swinging leg is given huge process and measurement noise, so its foot
// state follows the kinematics and carries no weight on p and v; when it
// lands its foot state is already where the kinematics put it.
//
// Computation. The legs' velocity rows all read v, so with independent
// noise they are one 3-D measurement, their information-weighted mean
// (exact). A, Q, H and R act on each world axis alike and P starts
// diagonal, so P never couples axes: the filter is three filters on
// [p_a, v_a, f_1a .. f_La] (2 + L states), x and y with the same
// covariance (the same model, noise and contacts; one update serves both,
// L + 1 rows) and z with the heights (2L + 1 rows) -- instead of one
// (6 + 3L)-state filter with 7L rows. Same results to round-off
// (tests/estimation/test_estimation.cpp compares with the dense textbook
// filter).
#include <array>
#include <cmath>
#include "quadctl/dynamics/kinematics.hpp"

namespace quadctl {

/// Linear Kalman filter on x = [p; v; f_1 .. f_L] (world; see the file comment).
/// Heap-free; the attitude comes from upstream (AttitudeFilter or the IMU).
template <int Legs>
class KinematicInertialEstimator {
 public:
  static constexpr int nx = 6 + 3 * Legs;  ///< state dimension: base position, base velocity, one foot point per leg
  static constexpr int ny = 7 * Legs;  ///< measurements (innovation()): relative foot position 3, foot velocity 3, height 1 per leg
  using StateVector = Eigen::Matrix<double, nx, 1>;  ///< x = [p (m); v (m/s); foot points (m)], world
  using StateMatrix = Eigen::Matrix<double, nx, nx>;  ///< covariance of x, units of x squared

  /// Noise standard deviations (SI units) and the ground plane.
  struct Settings {
    double accel_noise = 0.5;         ///< m/s^2, accelerometer (std dev)
    double foot_noise_stance = 0.002; ///< m/s^(1/2), foot drift in stance
    double foot_noise_swing = 1e3;  ///< m/s^(1/2), foot drift in swing: effectively unknown
    double kin_pos_noise = 0.005;     ///< m, leg kinematics position
    double kin_vel_noise = 0.05;      ///< m/s, leg kinematics velocity
    double height_noise = 0.005;      ///< m, foot height in stance
    double swing_noise = 1e3;  ///< m (m/s), measurement noise of a swinging leg: no weight
    double ground_height = 0.0;  ///< m, world z of the foot points in stance
    /// Slip gate, in standard deviations of a difference of two feet's
    /// velocities (0: off). A stance foot whose leg-odometry velocity is
    /// further than this from the foot closest to the prediction is taken to
    /// slide: its velocity variance and its drift are scaled by d / (slip_gate
    /// sigma) (a Huber weight), so it pulls less. 2 by default: it brings
    /// the slippery-turn corner of docs/robustness.md within its target
    /// (remedy 10 there) and costs no kick margin on a plant with joint stops.
    double slip_gate = 2.0;
  };

  /// One tick's inputs: world acceleration and leg kinematics (world-aligned).
  struct Measurement {
    Vec3 accel = Vec3::Zero();                 ///< base acceleration, world, gravity removed
    std::array<Vec3, Legs> foot_rel_pos{};     ///< f_l - p, world-aligned
    std::array<Vec3, Legs> foot_rel_vel{};     ///< d/dt (f_l - p) from the joint rates (base linear velocity 0)
    std::array<Vec3, Legs> foot_roll_vel{};    ///< u_l: world velocity of the foot centre rolling on a fixed contact (0 for point feet)
    std::array<bool, Legs> contact{};  ///< stance per leg: only stance feet correct p and v
    Measurement() {
      for (int l = 0; l < Legs; ++l) foot_rel_pos[l].setZero(), foot_rel_vel[l].setZero(), foot_roll_vel[l].setZero();
    }
  };

  Settings settings;  ///< may be changed between updates

  /// Start from a known base position/velocity and the current kinematics.
  void reset(const Vec3& p, const Vec3& v, const std::array<Vec3, Legs>& foot_rel_pos) {
    x_.setZero();
    x_.template head<3>() = p;
    x_.template segment<3>(3) = v;
    for (int l = 0; l < Legs; ++l) x_.template segment<3>(6 + 3 * l) = p + foot_rel_pos[l];
    P_ = StateMatrix::Identity() * 1e-4;
    Ph_ = Pz_ = AxisMatrix::Identity() * 1e-4;
    ok_ = true;
  }

  /// One predict + correct step.  Returns false (and keeps the previous
  /// estimate) when the measurement or the result is not finite.
  bool update(const Measurement& m, double dt) {
    if (!(dt > 0.0) || !m.accel.allFinite()) return ok_ = false;
    for (int l = 0; l < Legs; ++l)
      if (!m.foot_rel_pos[l].allFinite() || !m.foot_rel_vel[l].allFinite() || !m.foot_roll_vel[l].allFinite())
        return ok_ = false;
    const StateVector x_prev = x_;
    const AxisMatrix Ph_prev = Ph_, Pz_prev = Pz_;

    // Predict x.  A has identity blocks and dt on p <- v.
    x_.template head<3>() += dt * x_.template segment<3>(3) + 0.5 * dt * dt * m.accel;
    x_.template segment<3>(3) += dt * m.accel;
    for (int l = 0; l < Legs; ++l)  // a swing foot's state follows its kinematics anyway
      if (m.contact[l]) x_.template segment<3>(6 + 3 * l) += dt * m.foot_roll_vel[l];
    // Per-leg residuals y - H x at the predicted state (innovation()).
    const double sw = settings.swing_noise * settings.swing_noise;
    for (int l = 0; l < Legs; ++l) {
      const auto f = x_.template segment<3>(6 + 3 * l);
      innov_.template segment<3>(3 * l) = m.foot_rel_pos[l] - (f - x_.template head<3>());
      innov_.template segment<3>(3 * Legs + 3 * l) = m.foot_roll_vel[l] - m.foot_rel_vel[l] - x_.template segment<3>(3);
      innov_[6 * Legs + l] = settings.ground_height - f.z();
    }
    const double rp_st = settings.kin_pos_noise * settings.kin_pos_noise;
    const double rv_st = settings.kin_vel_noise * settings.kin_vel_noise;
    const double rh_st = settings.height_noise * settings.height_noise;
    // Slip gate, a consistency check between the stance feet: the foot whose
    // leg odometry is closest to the prediction is the reference; another
    // foot slides when it differs from it by more than slip_gate sigma, with
    // sigma = sqrt(2 r_v) the noise of a difference of two feet. Not against
    // the prediction alone: when the prediction is off (a kick, a bias)
    // every foot disagrees with it and gating them all would keep it off.
    slipping_ = 0;
    slip_.fill(1.0);
    if (settings.slip_gate > 0.0) {
      int best = -1;
      for (int l = 0; l < Legs; ++l)
        if (m.contact[l] && (best < 0 || innov_.template segment<3>(3 * Legs + 3 * l).squaredNorm() <
                                             innov_.template segment<3>(3 * Legs + 3 * best).squaredNorm()))
          best = l;
      const double gate = settings.slip_gate * std::sqrt(2.0 * rv_st);
      for (int l = 0; l < Legs; ++l) {
        if (!m.contact[l] || l == best) continue;
        const double d =
            (innov_.template segment<3>(3 * Legs + 3 * l) - innov_.template segment<3>(3 * Legs + 3 * best)).norm();
        if (d > gate) slip_[l] = d / gate, ++slipping_;
      }
    }
    // The legs' velocity rows all read v (H = [0 I 0 ..]): with independent
    // noise they are exactly one measurement, their information-weighted
    // mean: 1/r_v = sum 1/r_l, e_v = r_v sum e_l / r_l.
    double wv = 0.0;
    Vec3 ev = Vec3::Zero();
    for (int l = 0; l < Legs; ++l) {
      const double w = 1.0 / (m.contact[l] ? rv_st * slip_[l] : sw);
      wv += w;
      ev += w * innov_.template segment<3>(3 * Legs + 3 * l);
    }
    ev /= wv;

    // Axis-by-axis correction (file comment): horizontal (shared by x and
    // y) and vertical, each on [p_a, v_a, f_1a .. f_La].
    predictAxis(Ph_, m, dt);
    predictAxis(Pz_, m, dt);
    Eigen::Matrix<double, mh, 1> rh;
    Eigen::Matrix<double, mz, 1> rz;
    for (int l = 0; l < Legs; ++l) {
      rh[l] = rz[l] = m.contact[l] ? rp_st : sw;
      rz[Legs + 1 + l] = m.contact[l] ? rh_st : sw;
    }
    rh[Legs] = rz[Legs] = 1.0 / wv;
    Eigen::Matrix<double, mh, 2> eh;
    Eigen::Matrix<double, mz, 1> ez;
    for (int l = 0; l < Legs; ++l) {
      eh(l, 0) = innov_[3 * l];
      eh(l, 1) = innov_[3 * l + 1];
      ez[l] = innov_[3 * l + 2];
      ez[Legs + 1 + l] = innov_[6 * Legs + l];
    }
    eh(Legs, 0) = ev.x();
    eh(Legs, 1) = ev.y();
    ez[Legs] = ev.z();
    Eigen::Matrix<double, na, 2> dh;
    Eigen::Matrix<double, na, 1> dz;
    const bool ok = correctAxis<mh, 2>(Ph_, rh, eh, dh) && correctAxis<mz, 1>(Pz_, rz, ez, dz);
    if (ok) {
      for (int a = 0; a < 3; ++a) {
        const double d0 = a < 2 ? dh(0, a) : dz[0], d1 = a < 2 ? dh(1, a) : dz[1];
        x_[a] += d0;
        x_[3 + a] += d1;
        for (int l = 0; l < Legs; ++l) x_[6 + 3 * l + a] += a < 2 ? dh(2 + l, a) : dz[2 + l];
      }
    }
    if (!ok || !x_.allFinite() || !Ph_.allFinite() || !Pz_.allFinite()) {
      x_ = x_prev;
      Ph_ = Ph_prev;
      Pz_ = Pz_prev;
      return ok_ = false;
    }
    scatterCovariance();
    return ok_ = true;
  }

  KinematicInertialEstimator() {
    std::array<Vec3, Legs> zero;
    for (auto& f : zero) f.setZero();
    reset(Vec3::Zero(), Vec3::Zero(), zero);
  }

  Vec3 position() const { return x_.template head<3>(); }  ///< m, base position, world
  Vec3 velocity() const { return x_.template segment<3>(3); }  ///< m/s, base linear velocity (of the base origin), world
  Vec3 foot(int l) const { return x_.template segment<3>(6 + 3 * l); }  ///< m, estimated foot point of leg l, world
  const StateMatrix& covariance() const { return P_; }  ///< P of the last step (units of x squared)
  /// y - H x of the last correction per leg, before the velocities are merged:
  /// [foot positions (3 per leg); rolling - foot velocities - v (3 per leg); heights (1 per leg)].
  const Eigen::Matrix<double, ny, 1>& innovation() const { return innov_; }
  int slipping() const { return slipping_; }  ///< stance feet the last update() took to slide (slip_gate)
  bool ok() const { return ok_; }  ///< false: the last update() was rejected (non-finite input or a failed factorisation), state kept

 private:
  static constexpr int na = 2 + Legs;     // one axis: [p_a, v_a, f_1a .. f_La]
  static constexpr int mh = Legs + 1;     // x or y: foot positions, merged velocity
  static constexpr int mz = 2 * Legs + 1;  // z: foot positions, merged velocity, heights
  using AxisMatrix = Eigen::Matrix<double, na, na>;

  // P_a <- A P_a A' + Q_a (A: p <- p + dt v, the rest identity).
  void predictAxis(AxisMatrix& P, const Measurement& m, double dt) const {
    P.row(0) += dt * P.row(1);
    P.col(0) += dt * P.col(1);
    const double qa = settings.accel_noise * settings.accel_noise;
    P(0, 0) += 0.25 * dt * dt * dt * dt * qa;
    P(1, 1) += dt * dt * qa;
    P(0, 1) += 0.5 * dt * dt * dt * qa;
    P(1, 0) += 0.5 * dt * dt * dt * qa;
    for (int l = 0; l < Legs; ++l) {
      const double s = m.contact[l] ? settings.foot_noise_stance * slip_[l] : settings.foot_noise_swing;
      P(2 + l, 2 + l) += dt * s * s;
    }
  }

  // One axis' correction with M rows (foot positions f_la - p_a, the merged
  // v_a, for z the heights f_lz) and K innovation columns sharing P (x and
  // y). H is identity blocks: H P and H P H' are gathered from rows and
  // columns. With S = L L' and W = L^-1 H P: dx = W' L^-1 e, P -= W' W (a
  // triangular solve instead of S^-1 H P; W' W is symmetric). The sizes are
  // small (M <= 2L + 1): Cholesky and forward substitution are written out
  // in one pass (Eigen's LLT and solveInPlace take their dynamic-size
  // kernels here: 3x the instructions).
  template <int M, int K>
  static bool correctAxis(AxisMatrix& P, const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, K>& e,
                          Eigen::Matrix<double, na, K>& dx) {
    Eigen::Matrix<double, M, na + K, Eigen::RowMajor> B;  // [H P, e], then L^-1 [H P, e] = [W, z]
    Eigen::Matrix<double, M, M> S;                          // H P H' + R, then L in its lower triangle
    for (int l = 0; l < Legs; ++l) B.row(l).template head<na>() = P.row(2 + l) - P.row(0);
    B.row(Legs).template head<na>() = P.row(1);
    if constexpr (M > Legs + 1)
      for (int l = 0; l < Legs; ++l) B.row(Legs + 1 + l).template head<na>() = P.row(2 + l);
    B.template rightCols<K>() = e;
    for (int l = 0; l < Legs; ++l) S.col(l) = B.col(2 + l) - B.col(0);
    S.col(Legs) = B.col(1);
    if constexpr (M > Legs + 1)
      for (int l = 0; l < Legs; ++l) S.col(Legs + 1 + l) = B.col(2 + l);
    S.diagonal() += r;
    for (int j = 0; j < M; ++j) {
      double d = S(j, j);
      for (int k = 0; k < j; ++k) d -= S(j, k) * S(j, k);
      if (!(d > 0.0)) return false;  // not positive definite (or NaN): reject the step
      const double ljj = std::sqrt(d);
      S(j, j) = ljj;
      for (int i = j + 1; i < M; ++i) {
        double sij = S(i, j);
        for (int k = 0; k < j; ++k) sij -= S(i, k) * S(j, k);
        S(i, j) = sij / ljj;
      }
      // Row j of L^-1 B needs L(j, 0..j) and the rows above, all final now.
      for (int k = 0; k < j; ++k) B.row(j) -= S(j, k) * B.row(k);
      B.row(j) /= ljj;
    }
    dx.setZero();
    for (int i = 0; i < M; ++i) {
      const auto w = B.row(i).template head<na>();
      dx += w.transpose() * B.row(i).template tail<K>();
      P.noalias() -= w.transpose() * w;
    }
    P = 0.5 * (P + P.transpose()).eval();
    return true;
  }

  // P_ from the axis blocks; the cross-axis entries stay zero (reset()).
  void scatterCovariance() {
    for (int a = 0; a < 3; ++a) {
      const AxisMatrix& Pa = a < 2 ? Ph_ : Pz_;
      for (int j = 0; j < na; ++j)
        for (int i = 0; i < na; ++i) P_(axisIndex(a, i), axisIndex(a, j)) = Pa(i, j);
    }
  }
  // Index in x of entry i of axis a's state [p_a, v_a, f_1a .. f_La].
  static constexpr int axisIndex(int a, int i) { return i < 2 ? 3 * i + a : 6 + 3 * (i - 2) + a; }

  StateVector x_;
  StateMatrix P_;   // the full covariance, assembled from Ph_ and Pz_
  AxisMatrix Ph_;   // covariance of the x axis' states, equal to the y axis'
  AxisMatrix Pz_;   // covariance of the z axis' states
  Eigen::Matrix<double, ny, 1> innov_ = Eigen::Matrix<double, ny, 1>::Zero();
  std::array<double, Legs> slip_{};  // per leg: 1, or d / (slip_gate sigma) when sliding (set in update())
  int slipping_ = 0;
  bool ok_ = true;
};

/// Leg odometry for the estimator: foot positions relative to the base and
/// their rates with the feet at rest, world-aligned, from q, v (the base
/// position and linear velocity in q, v are ignored).
template <class ModelT>
void legOdometry(const ModelT& model, Data<ModelT>& data, typename ModelT::ConfigVector q,
                 typename ModelT::TangentVector v, std::array<Vec3, ModelT::kLegs>& rel_pos,
                 std::array<Vec3, ModelT::kLegs>& rel_vel) {
  q.template head<3>().setZero();
  v.template head<3>().setZero();
  forwardKinematics(model, data, q, v);
  for (int l = 0; l < ModelT::kLegs; ++l) {
    rel_pos[l] = data.foot_pos[l];
    rel_vel[l] = data.foot_vel[l];
  }
}

/// u_l of the file comment: the world velocity of foot l's centre when its
/// sphere (model.foot_radius) rolls without slipping on ground of normal +z,
/// r w x n, with w the foot link's world angular velocity from
/// forwardKinematics(q, v) in data.
template <class ModelT>
Vec3 footRollingVelocity(const ModelT& model, const Data<ModelT>& data, int l) {
  const int b = ModelT::footBody(l);
  const Vec3 w = data.oMi[b].R * data.v[b].w;
  return model.foot_radius * Vec3(w.y(), -w.x(), 0.0);  // r w x (0, 0, 1)
}

}  // namespace quadctl
