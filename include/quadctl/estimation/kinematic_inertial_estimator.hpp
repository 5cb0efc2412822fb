#pragma once
// Kinematic-inertial base state estimator (linear Kalman filter in the style
// of Bledt et al., "MIT Cheetah 3", IROS 2018).  The paper uses an estimator
// it does not describe; this is the standard one for point-footed robots.
//
// Orientation and angular velocity are taken from the IMU (an attitude
// filter is assumed upstream); the filter estimates base position, base
// velocity and the foot positions, all in world:
//   x = [p; v; f_1 .. f_L]                                   (6 + 3L)
// Process: p' = p + v dt + a dt^2 / 2, v' = v + a dt, f' = f, with a the
// world acceleration of the base from the accelerometer (gravity removed).
// Measurements per leg (from leg kinematics, world-aligned, base-relative):
//   f_l - p = r_l            relative foot position
//   -v      = rdot_l         foot at rest:  0 = v + rdot_l
//   f_l.z   = ground height  (stance only)
// A swinging leg is given huge process and measurement noise, so its foot
// state follows the kinematics and carries no weight on p and v; when it
// lands its foot state is already where the kinematics put it.
#include <array>
#include <Eigen/Cholesky>
#include "quadctl/dynamics/kinematics.hpp"

namespace quadctl {

/// Linear Kalman filter on x = [p; v; f_1 .. f_L] (world; see the file comment).
/// Heap-free; the attitude comes from upstream (AttitudeFilter or the IMU).
template <int Legs>
class KinematicInertialEstimator {
 public:
  static constexpr int nx = 6 + 3 * Legs;  ///< state dimension: base position, base velocity, one foot point per leg
  static constexpr int ny = 7 * Legs;  ///< measurements: relative foot position 3, foot velocity 3, height 1 per leg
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
  };

  /// One tick's inputs: world acceleration and leg kinematics (world-aligned).
  struct Measurement {
    Vec3 accel = Vec3::Zero();                 ///< base acceleration, world, gravity removed
    std::array<Vec3, Legs> foot_rel_pos{};     ///< f_l - p, world-aligned
    std::array<Vec3, Legs> foot_rel_vel{};     ///< d/dt (f_l - p) with the foot at rest
    std::array<bool, Legs> contact{};  ///< stance per leg: only stance feet correct p and v
    Measurement() {
      for (int l = 0; l < Legs; ++l) foot_rel_pos[l].setZero(), foot_rel_vel[l].setZero();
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
    ok_ = true;
  }

  /// One predict + correct step.  Returns false (and keeps the previous
  /// estimate) when the measurement or the result is not finite.
  bool update(const Measurement& m, double dt) {
    if (!(dt > 0.0) || !m.accel.allFinite()) return ok_ = false;
    for (int l = 0; l < Legs; ++l)
      if (!m.foot_rel_pos[l].allFinite() || !m.foot_rel_vel[l].allFinite()) return ok_ = false;
    const StateVector x_prev = x_;
    const StateMatrix P_prev = P_;

    // Predict.  A has identity blocks and dt on p <- v.
    x_.template head<3>() += dt * x_.template segment<3>(3) + 0.5 * dt * dt * m.accel;
    x_.template segment<3>(3) += dt * m.accel;
    // P <- A P A' + Q without forming A: only the p rows/cols mix with v.
    P_.template topRows<3>() += dt * P_.template middleRows<3>(3);
    P_.template leftCols<3>() += dt * P_.template middleCols<3>(3);
    const double qa = settings.accel_noise * settings.accel_noise;
    P_.template block<3, 3>(0, 0).diagonal().array() += 0.25 * dt * dt * dt * dt * qa;
    P_.template block<3, 3>(3, 3).diagonal().array() += dt * dt * qa;
    P_.template block<3, 3>(0, 3).diagonal().array() += 0.5 * dt * dt * dt * qa;
    P_.template block<3, 3>(3, 0).diagonal().array() += 0.5 * dt * dt * dt * qa;
    for (int l = 0; l < Legs; ++l) {
      const double s = m.contact[l] ? settings.foot_noise_stance : settings.foot_noise_swing;
      P_.template block<3, 3>(6 + 3 * l, 6 + 3 * l).diagonal().array() += dt * s * s;
    }

    // Measurement model y = H x; H is built once (constructor), only the
    // noise depends on the contact state.
    Eigen::Matrix<double, ny, 1> y, r;
    for (int l = 0; l < Legs; ++l) {
      y.template segment<3>(3 * l) = m.foot_rel_pos[l];
      y.template segment<3>(3 * Legs + 3 * l) = -m.foot_rel_vel[l];
      y[6 * Legs + l] = settings.ground_height;
      const double sw = settings.swing_noise * settings.swing_noise;
      r.template segment<3>(3 * l).setConstant(m.contact[l] ? std::pow(settings.kin_pos_noise, 2) : sw);
      r.template segment<3>(3 * Legs + 3 * l).setConstant(m.contact[l] ? std::pow(settings.kin_vel_noise, 2) : sw);
      r[6 * Legs + l] = m.contact[l] ? std::pow(settings.height_noise, 2) : sw;
    }
    PHt_.noalias() = P_ * H_.transpose();
    S_.noalias() = H_ * PHt_;
    S_.diagonal() += r;
    llt_.compute(S_);
    if (llt_.info() != Eigen::Success) {
      x_ = x_prev;
      P_ = P_prev;
      return ok_ = false;
    }
    innov_ = y - H_ * x_;
    x_.noalias() += PHt_ * llt_.solve(innov_);
    // Joseph-free form, symmetrised: P <- P - P H' S^-1 H P.
    KtT_ = llt_.solve(PHt_.transpose());
    P_.noalias() -= PHt_ * KtT_;
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    if (!x_.allFinite() || !P_.allFinite()) {
      x_ = x_prev;
      P_ = P_prev;
      return ok_ = false;
    }
    return ok_ = true;
  }

  KinematicInertialEstimator() {
    H_.setZero();
    for (int l = 0; l < Legs; ++l) {
      H_.template block<3, 3>(3 * l, 0) = -Mat3::Identity();
      H_.template block<3, 3>(3 * l, 6 + 3 * l) = Mat3::Identity();
      H_.template block<3, 3>(3 * Legs + 3 * l, 3) = Mat3::Identity();
      H_(6 * Legs + l, 6 + 3 * l + 2) = 1.0;
    }
    std::array<Vec3, Legs> zero;
    for (auto& f : zero) f.setZero();
    reset(Vec3::Zero(), Vec3::Zero(), zero);
  }

  Vec3 position() const { return x_.template head<3>(); }  ///< m, base position, world
  Vec3 velocity() const { return x_.template segment<3>(3); }  ///< m/s, base linear velocity (of the base origin), world
  Vec3 foot(int l) const { return x_.template segment<3>(6 + 3 * l); }  ///< m, estimated foot point of leg l, world
  const StateMatrix& covariance() const { return P_; }  ///< P of the last step (units of x squared)
  /// y - H x of the last correction: [foot positions; -foot velocities; heights].
  const Eigen::Matrix<double, ny, 1>& innovation() const { return innov_; }
  bool ok() const { return ok_; }  ///< false: the last update() was rejected (non-finite input or a failed factorisation), state kept

 private:
  StateVector x_;
  StateMatrix P_;
  Eigen::Matrix<double, ny, nx> H_;
  Eigen::Matrix<double, nx, ny> PHt_;
  Eigen::Matrix<double, ny, nx> KtT_;
  Eigen::Matrix<double, ny, ny> S_;
  Eigen::Matrix<double, ny, 1> innov_ = Eigen::Matrix<double, ny, 1>::Zero();
  Eigen::LLT<Eigen::Matrix<double, ny, ny>> llt_;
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

}  // namespace quadctl
