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

    // Measurement model y = H x, H made of identity blocks (file comment):
    // rows 3l..3l+2 = f_l - p, 3L+3l.. = v, 6L+l = f_l.z.  H x, H P and
    // H P H' are gathered from blocks instead of dense products with H.
    Eigen::Matrix<double, ny, 1> r, e;
    const double sw = settings.swing_noise * settings.swing_noise;
    for (int l = 0; l < Legs; ++l) {
      const auto f = x_.template segment<3>(6 + 3 * l);
      e.template segment<3>(3 * l) = m.foot_rel_pos[l] - (f - x_.template head<3>());
      e.template segment<3>(3 * Legs + 3 * l) = -m.foot_rel_vel[l] - x_.template segment<3>(3);
      e[6 * Legs + l] = settings.ground_height - f.z();
      r.template segment<3>(3 * l).setConstant(m.contact[l] ? std::pow(settings.kin_pos_noise, 2) : sw);
      r.template segment<3>(3 * Legs + 3 * l).setConstant(m.contact[l] ? std::pow(settings.kin_vel_noise, 2) : sw);
      r[6 * Legs + l] = m.contact[l] ? std::pow(settings.height_noise, 2) : sw;
    }
    // HPt_ = H P (= (P H')', P symmetric), then S = H P H' from its columns.
    for (int l = 0; l < Legs; ++l) {
      HPt_.template middleRows<3>(3 * l) = P_.template middleRows<3>(6 + 3 * l) - P_.template topRows<3>();
      HPt_.template middleRows<3>(3 * Legs + 3 * l) = P_.template middleRows<3>(3);
      HPt_.row(6 * Legs + l) = P_.row(6 + 3 * l + 2);
    }
    for (int l = 0; l < Legs; ++l) {
      S_.template middleCols<3>(3 * l) = HPt_.template middleCols<3>(6 + 3 * l) - HPt_.template leftCols<3>();
      S_.template middleCols<3>(3 * Legs + 3 * l) = HPt_.template middleCols<3>(3);
      S_.col(6 * Legs + l) = HPt_.col(6 + 3 * l + 2);
    }
    S_.diagonal() += r;
    llt_.compute(S_);
    if (llt_.info() != Eigen::Success) {
      x_ = x_prev;
      P_ = P_prev;
      return ok_ = false;
    }
    // With S = L L' and W = L^-1 H P: x += W' L^-1 innov, P -= W' W (one
    // triangular solve instead of forming S^-1 H P; W' W is symmetric).
    llt_.matrixL().solveInPlace(HPt_);
    innov_ = e;
    z_ = e;
    llt_.matrixL().solveInPlace(z_);
    // As axpys over the rows of W: the gemv W' z trips GCC 12's
    // -Wmaybe-uninitialized in Eigen's AVX-512 reduction (-march=native).
    for (int i = 0; i < ny; ++i) x_ += z_[i] * HPt_.row(i).transpose();
    P_.noalias() -= HPt_.transpose() * HPt_;
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    if (!x_.allFinite() || !P_.allFinite()) {
      x_ = x_prev;
      P_ = P_prev;
      return ok_ = false;
    }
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
  /// y - H x of the last correction: [foot positions; -foot velocities; heights].
  const Eigen::Matrix<double, ny, 1>& innovation() const { return innov_; }
  bool ok() const { return ok_; }  ///< false: the last update() was rejected (non-finite input or a failed factorisation), state kept

 private:
  StateVector x_;
  StateMatrix P_;
  Eigen::Matrix<double, ny, nx> HPt_;  // H P, then L^-1 H P
  Eigen::Matrix<double, ny, 1> z_;     // L^-1 innovation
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
