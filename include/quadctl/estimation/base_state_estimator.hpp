#pragma once
// BaseStateEstimator<ModelT>: the floating-base state a robot does not
// measure -- position, orientation, world velocities -- from the IMU, the
// joint encoders and a per-foot contact estimate:
//
//   1. attitude():    orientation from the IMU's quaternion, or from gyro +
//                     accelerometer through AttitudeFilter (Mahony); angular
//                     velocity = R (gyro - gyro bias), world.
//   2. kinematics():  leg odometry at the new attitude (foot positions and
//                     rates relative to the base, world-aligned), and the
//                     foot heights / speeds predicted from the last estimate
//                     (inputs of the ContactEstimator), and the rolling
//                     velocity of each spherical foot (foot_rolling).
//   3. correct():     KinematicInertialEstimator (linear KF, Cheetah 3 style)
//                     with the world acceleration R (a - accel bias) + g and the
//                     contact decision; swing feet carry no weight.
//
// Biases. Gyro: the mean over a stationary calibration (calibrate*()), then
// the attitude filter's integral term (roll / pitch axes only; yaw bias is
// unobservable and shows as yaw drift). Accelerometer: the stationary mean
// minus the expected specific force R' (0, 0, g). With the IMU's quaternion
// all three axes are estimated (its tilt error included); with the attitude
// filter the tilt is itself taken from the accelerometer, so only the
// component along gravity is observable and the rest is absorbed as tilt.
// A residual accelerometer bias is what leg odometry corrects in stance; in
// flight it integrates into velocity error.
// Reported (diagnostics()): position and velocity standard deviations of the
// KF (the position drift bound: horizontal position is unobservable, its
// sigma grows with time walked), the RMS of the stance feet's velocity
// innovations (leg odometry vs the filter, m/s), biases, accelerometer trust.
#include <array>
#include <cmath>

#include "quadctl/estimation/attitude_filter.hpp"
#include "quadctl/estimation/kinematic_inertial_estimator.hpp"
#include "quadctl/model/configuration.hpp"

namespace quadctl::estimation {

/// Settings of BaseStateEstimator: the Kalman filter, the attitude filter, calibration.
template <int Legs>
struct BaseStateParams {
  typename KinematicInertialEstimator<Legs>::Settings kf;  ///< kf.ground_height: foot-point plane (ground + foot radius)
  AttitudeFilterParams attitude;  ///< used when the IMU's quaternion is not (use_imu_quaternion, LowState::has_quaternion)
  bool use_imu_quaternion = true;  ///< take LowState's quaternion when it has one
  int calibration_ticks = 250;     ///< stationary samples averaged for the biases (0.5 s at 500 Hz)
  bool foot_rolling = true;  ///< stance feet roll on their sphere (model.foot_radius) instead of resting at a point
};

/// What the last BaseStateEstimator steps reported (frames and units per field).
struct BaseStateDiagnostics {
  bool ok = true;                   ///< the KF's last step was finite
  bool attitude_ok = true;          ///< the IMU input was usable
  bool calibrated = false;  ///< calibrate*() completed: gyro and accelerometer biases set
  bool from_imu_quaternion = false;  ///< the attitude is the IMU's own quaternion (else the Mahony filter)
  Vec3 gyro_bias = Vec3::Zero();    ///< rad/s, body
  Vec3 accel_bias = Vec3::Zero();   ///< m/s^2, body
  Vec3 accel_world = Vec3::Zero();  ///< m/s^2, gravity removed (the KF's input)
  Vec3 position_sigma = Vec3::Zero();  ///< m, sqrt(diag P_pp)
  Vec3 velocity_sigma = Vec3::Zero();  ///< m/s, sqrt(diag P_vv)
  double velocity_innovation_rms = 0.0;  ///< m/s, stance feet
  double accel_trust = 0.0;         ///< attitude filter's accelerometer weight
  int contacts = 0;                 ///< feet the KF used as stance
  int slipping = 0;  ///< of those, feet whose leg odometry the slip gate down-weighted
};

/// Floating-base state from the IMU (base frame), encoders and contacts: q and v
/// in the convention of model.hpp (world-frame base velocity). Steps per tick:
/// attitude(), kinematics(), correct() (file comment).
template <class ModelT>
class BaseStateEstimator {
 public:
  static constexpr int L = ModelT::kLegs;  ///< legs
  static constexpr int nj = ModelT::nj;  ///< joints
  using JointVector = typename ModelT::JointVector;  ///< per joint (rad or rad/s)
  using ConfigVector = typename ModelT::ConfigVector;  ///< q = [p world, quat xyzw base -> world, joints]
  using TangentVector = typename ModelT::TangentVector;  ///< v = [v world, omega world, qd]
  using Params = BaseStateParams<L>;  ///< settings
  using Kf = KinematicInertialEstimator<L>;  ///< the position / velocity filter

  /// Copies the model; not calibrated, at the origin until reset() and correct().
  BaseStateEstimator(const ModelT& model, const Params& p) : model_(model), params_(p), attitude_(p.attitude) {
    kf_.settings = p.kf;
    q_ = neutralConfiguration(model);
    v_.setZero();
    for (int l = 0; l < L; ++l) rel_pos_[l].setZero(), rel_vel_[l].setZero(), roll_vel_[l].setZero();
  }

  Params& params() { return params_; }  ///< settings; kf changes apply at the next correct()

  /// Re-anchor: horizontal position xy (m, world), height from the kinematics
  /// of the contact feet at the next correct(), zero velocity, biases kept.
  void reset(double x = 0.0, double y = 0.0) noexcept {
    anchor_x_ = x;
    anchor_y_ = y;
    pending_reset_ = true;
  }

  // ---- calibration (robot at rest) ---------------------------------------------------
  /// Start (or restart) averaging stationary IMU samples for the biases.
  void calibrateBegin() noexcept {
    cal_n_ = 0;
    cal_gyro_.setZero();
    cal_accel_.setZero();
  }
  /// One stationary sample; returns true when calibration_ticks were averaged
  /// (the biases are then set and the attitude re-aligned).
  bool calibrateSample(const Vec3& gyro, const Vec3& accel, const Quat* imu_quat) noexcept {
    if (!gyro.allFinite() || !accel.allFinite()) return false;
    cal_gyro_ += gyro;
    cal_accel_ += accel;
    if (++cal_n_ < params_.calibration_ticks) return false;
    const Vec3 g_mean = cal_gyro_ / cal_n_, a_mean = cal_accel_ / cal_n_;
    attitude_.setGyroBias(g_mean);
    const double g = params_.attitude.gravity;
    if (imu_quat) {
      accel_bias_ = a_mean - imu_quat->normalized().conjugate() * Vec3(0, 0, g);
    } else {
      attitude_.alignToGravity(a_mean);  // tilt from gravity: only |a| - g is observable
      accel_bias_ = a_mean - g * a_mean.normalized();
    }
    diag_.calibrated = true;
    return true;
  }
  bool calibrated() const noexcept { return diag_.calibrated; }  ///< calibrateSample() has completed once
  void setAccelBias(const Vec3& b) noexcept { accel_bias_ = b; }  ///< m/s^2, accelerometer bias in the base frame (instead of calibrating)

  // ---- 1. attitude ------------------------------------------------------------------------
  /// Step 1: orientation from the IMU's quaternion quat_xyzw (base -> world) when
  /// has_quat and params().use_imu_quaternion, else from gyro (rad/s) and accel
  /// (m/s^2), both base frame, over dt (s). False (state kept) on unusable input.
  bool attitude(const Eigen::Matrix<double, 4, 1>& quat_xyzw, bool has_quat, const Vec3& gyro, const Vec3& accel,
                double dt) noexcept {
    bool ok;
    if (params_.use_imu_quaternion && has_quat) {
      ok = attitude_.setFromImu(Quat(quat_xyzw[3], quat_xyzw[0], quat_xyzw[1], quat_xyzw[2]), gyro);
      diag_.from_imu_quaternion = true;
    } else {
      ok = attitude_.update(gyro, accel - accel_bias_, dt);
      diag_.from_imu_quaternion = false;
    }
    if (ok) accel_ = accel;
    diag_.attitude_ok = ok;
    diag_.gyro_bias = attitude_.gyroBias();
    diag_.accel_trust = attitude_.accelTrust();
    return ok;
  }

  // ---- 2. leg kinematics --------------------------------------------------------------------
  /// Step 2: leg odometry from joint angles qj (rad) and rates dqj (rad/s) at the
  /// attitude of step 1; dt (s) predicts the foot heights and speeds.
  void kinematics(const JointVector& qj, const JointVector& dqj, double dt) {
    setBaseQuaternion<ModelT>(q_, attitude_.quaternion());
    q_.template tail<nj>() = qj;
    v_.template segment<3>(3) = attitude_.angularVelocityWorld();
    v_.template tail<nj>() = dqj;
    ConfigVector qk = q_;
    TangentVector vk = v_;
    qk.template head<3>().setZero();
    vk.template head<3>().setZero();
    forwardKinematics(model_, data_, qk, vk);
    const Vec3 p_pred = kf_.position() + dt * kf_.velocity();
    const Vec3 v_pred = kf_.velocity();
    for (int l = 0; l < L; ++l) {
      rel_pos_[l] = data_.foot_pos[l];
      rel_vel_[l] = data_.foot_vel[l];
      roll_vel_[l] = params_.foot_rolling ? footRollingVelocity(model_, data_, l) : Vec3::Zero();
      foot_height_[l] = p_pred.z() + rel_pos_[l].z() - params_.kf.ground_height;
      foot_speed_[l] = (v_pred + rel_vel_[l]).norm();
    }
  }
  double footHeight(int l) const noexcept { return foot_height_[l]; }  ///< m, predicted height of foot l above the foot-point plane (ContactEstimator input)
  double footSpeed(int l) const noexcept { return foot_speed_[l]; }  ///< m/s, predicted world speed of foot l (ContactEstimator input)
  const std::array<Vec3, L>& footRelativePositions() const noexcept { return rel_pos_; }  ///< m, foot minus base position, world-aligned

  // ---- 3. Kalman filter -------------------------------------------------------------------------
  /// Step 3: the Kalman filter with the contact decision (true: stance) over dt (s);
  /// false when the filter rejected the step (diagnostics().ok).
  bool correct(const std::array<bool, L>& contact, double dt) {
    kf_.settings = params_.kf;
    const Mat3 R = attitude_.rotation();
    if (pending_reset_) {
      double z = 0.0;
      int n = 0;
      for (int l = 0; l < L; ++l)
        if (contact[l]) z += params_.kf.ground_height - rel_pos_[l].z(), ++n;
      if (n == 0)  // no foot down: keep the previous height
        z = kf_.position().z();
      else
        z /= n;
      kf_.reset(Vec3(anchor_x_, anchor_y_, z), Vec3::Zero(), rel_pos_);
      pending_reset_ = false;
    }
    m_.accel = R * (accel_ - accel_bias_) + model_.gravity;
    m_.foot_rel_pos = rel_pos_;
    m_.foot_rel_vel = rel_vel_;
    m_.foot_roll_vel = roll_vel_;
    m_.contact = contact;
    diag_.ok = kf_.update(m_, dt);
    q_.template head<3>() = kf_.position();
    v_.template head<3>() = kf_.velocity();
    const auto& P = kf_.covariance();
    for (int i = 0; i < 3; ++i) {
      diag_.position_sigma[i] = std::sqrt(std::max(P(i, i), 0.0));
      diag_.velocity_sigma[i] = std::sqrt(std::max(P(3 + i, 3 + i), 0.0));
    }
    double s = 0.0;
    int n = 0;
    for (int l = 0; l < L; ++l)
      if (contact[l]) s += kf_.innovation().template segment<3>(3 * L + 3 * l).squaredNorm(), ++n;
    diag_.velocity_innovation_rms = n ? std::sqrt(s / (3 * n)) : 0.0;
    diag_.contacts = n;
    diag_.slipping = kf_.slipping();
    diag_.accel_bias = accel_bias_;
    diag_.accel_world = m_.accel;
    return diag_.ok;
  }

  /// The estimated state in the Controller's convention: q = [p, quat, joints], v = [v, w world, dq].
  const ConfigVector& q() const noexcept { return q_; }
  const TangentVector& v() const noexcept { return v_; }  ///< see q()
  const AttitudeFilter& attitudeFilter() const noexcept { return attitude_; }  ///< the Mahony filter
  AttitudeFilter& attitudeFilter() noexcept { return attitude_; }  ///< the Mahony filter (e.g. to change its gains)
  const Kf& filter() const noexcept { return kf_; }  ///< the Kalman filter (position, velocity, covariance)
  const BaseStateDiagnostics& diagnostics() const noexcept { return diag_; }  ///< last steps' report
  const Data<ModelT>& data() const noexcept { return data_; }  ///< kinematics of step 2, with the base at the world origin and zero base linear velocity

 private:
  ModelT model_;
  Params params_;
  AttitudeFilter attitude_;
  Kf kf_;
  typename Kf::Measurement m_;
  Data<ModelT> data_;
  ConfigVector q_;
  TangentVector v_;
  Vec3 accel_ = Vec3(0, 0, 9.81);
  Vec3 accel_bias_ = Vec3::Zero();
  std::array<Vec3, L> rel_pos_{}, rel_vel_{}, roll_vel_{};
  std::array<double, L> foot_height_{}, foot_speed_{};
  BaseStateDiagnostics diag_;
  bool pending_reset_ = true;
  double anchor_x_ = 0.0, anchor_y_ = 0.0;
  int cal_n_ = 0;
  Vec3 cal_gyro_ = Vec3::Zero(), cal_accel_ = Vec3::Zero();
};

}  // namespace quadctl::estimation
