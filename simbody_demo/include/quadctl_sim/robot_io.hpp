#pragma once
// SimRobotIo<ModelT>: the simulated robot's low-level interface. Turns the
// simulator's ground truth (SimMeasurement) into what a real robot reports,
// quadctl::robot::LowState, with the usual sensor errors; ground truth stays
// in SimMeasurement for metrics only.
//
//   IMU at the tick rate, frame = base frame, at the base origin:
//     gyro  = R' w + b_g + n_g,            b_g random walk (gyro_bias_walk)
//     accel = R' (a - g) + b_a + n_a,      b_a random walk (accel_bias_walk)
//       a: the base origin's linear acceleration, by a backward finite
//       difference of the simulator's base velocity over one tick,
//       (v_k - v_{k-1}) / dt (SimMeasurement has no acceleration field; a
//       one-tick difference lags the true acceleration by dt / 2).
//     quaternion = the true attitude rotated by a yaw drift growing at
//       yaw_drift_rate, plus small white tilt noise (an IMU's own AHRS).
//   Encoders: q quantised to encoder_resolution; dq = true + white noise.
//   tau_est: the driver's applied torque + white noise (motor current).
//   Foot force sensors: normal force (world z of the contact force) +
//     a fixed per-foot offset + white noise, clipped at zero.
//   Latency: the LowState returned at tick k is the sample of tick k - 1
//     (latency_ticks = 1), stamped with its own sequence and time.
//   Outage: setDelivering(false) makes read() return the previous sample
//     unchanged (same sequence and time), as a dead transport would.
// Deterministic for a seed.
#include <array>
#include <cmath>
#include <random>

#include "quadctl/model/configuration.hpp"
#include "quadctl/robot/low_state.hpp"
#include "quadctl_sim/simulation.hpp"

namespace quadctl_sim {

struct RobotIoNoise {
  double gyro_noise = 0.003;          ///< rad/s per sample
  double gyro_bias_walk = 2e-4;       ///< rad/s / sqrt(s)
  quadctl::Vec3 gyro_bias0 = quadctl::Vec3(0.002, -0.003, 0.002);  ///< rad/s at t = 0
  double accel_noise = 0.05;          ///< m/s^2 per sample
  double accel_bias_walk = 2e-3;      ///< m/s^2 / sqrt(s)
  quadctl::Vec3 accel_bias0 = quadctl::Vec3(0.05, -0.04, 0.08);    ///< m/s^2 at t = 0
  double yaw_drift_rate = 0.003;      ///< rad/s, the IMU quaternion's yaw drift
  double quat_noise = 0.001;          ///< rad, white tilt noise of the IMU quaternion
  double encoder_resolution = 2.0 * M_PI / (32768.0 * 9.1);  ///< rad (15-bit motor encoder, 9.1:1 gear)
  double dq_noise = 0.02;             ///< rad/s
  double tau_noise = 0.2;             ///< N m
  double foot_force_noise = 2.0;      ///< N
  std::array<double, 4> foot_force_offset{3.0, -2.0, 4.0, 1.0};  ///< N, per foot (legs beyond 4: 0)
  int latency_ticks = 1;              ///< 0 or 1
  bool has_quaternion = true;         ///< false: the pipeline runs its own attitude filter
  bool has_foot_force = true;         ///< false: forces come from tau_est
};

template <class ModelT>
class SimRobotIo {
 public:
  static constexpr int L = ModelT::kLegs;
  static constexpr int J = ModelT::kJointsPerLeg;
  static constexpr int nj = ModelT::nj;
  using LowState = quadctl::robot::LowState<L, J>;

  SimRobotIo(double dt, const RobotIoNoise& n = RobotIoNoise(), unsigned seed = 7) : dt_(dt), n_(n), rng_(seed) {
    reset();
  }
  void reset() {
    bg_ = n_.gyro_bias0;
    ba_ = n_.accel_bias0;
    have_prev_v_ = false;
    have_sample_ = false;
    seq_ = 0;
    delivering_ = true;
  }
  void setDelivering(bool on) { delivering_ = on; }
  const RobotIoNoise& noise() const { return n_; }
  const quadctl::Vec3& gyroBias() const { return bg_; }
  const quadctl::Vec3& accelBias() const { return ba_; }

  /// The LowState the robot delivers at this tick (see the header).
  const LowState& read(const SimMeasurement<ModelT>& m) {
    sample(m, cur_);
    if (!delivering_) return out_;  // repeated: the last delivered sample
    if (n_.latency_ticks <= 0 || !have_sample_) out_ = cur_;
    else out_ = prev_;
    prev_ = cur_;
    have_sample_ = true;
    return out_;
  }

 private:
  double g() { return nd_(rng_); }
  quadctl::Vec3 g3() { return quadctl::Vec3(g(), g(), g()); }

  void sample(const SimMeasurement<ModelT>& m, LowState& s) {
    using quadctl::Mat3;
    using quadctl::Vec3;
    // Bias random walks (per tick: sigma sqrt(dt)).
    bg_ += n_.gyro_bias_walk * std::sqrt(dt_) * g3();
    ba_ += n_.accel_bias_walk * std::sqrt(dt_) * g3();
    const Mat3 R = quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(m.q));
    const Vec3 v = m.v.template head<3>();
    const Vec3 a = have_prev_v_ ? Vec3((v - prev_v_) / dt_) : Vec3(Vec3::Zero());
    prev_v_ = v;
    have_prev_v_ = true;
    s.sequence = ++seq_;
    s.time = m.t;
    s.gyro = R.transpose() * m.v.template segment<3>(3) + bg_ + n_.gyro_noise * g3();
    s.accel = R.transpose() * (a - Vec3(0, 0, -9.81)) + ba_ + n_.accel_noise * g3();
    const Mat3 R_imu = quadctl::rotZ(n_.yaw_drift_rate * m.t) * quadctl::expSO3(n_.quat_noise * g3()) * R;
    s.has_quaternion = n_.has_quaternion;
    s.quat = quadctl::Quat(R_imu).coeffs();
    for (int i = 0; i < nj; ++i) {
      const double res = n_.encoder_resolution;
      s.q[i] = res > 0 ? res * std::round(m.q[7 + i] / res) : m.q[7 + i];
      s.dq[i] = m.v[6 + i] + n_.dq_noise * g();
      s.tau_est[i] = m.tau_applied[i] + n_.tau_noise * g();
    }
    s.has_foot_force = n_.has_foot_force;
    for (int l = 0; l < L; ++l) {
      const double off = l < 4 ? n_.foot_force_offset[l] : 0.0;
      s.foot_force[l] = std::max(0.0, m.foot_force[l].z() + off + n_.foot_force_noise * g());
    }
  }

  double dt_;
  RobotIoNoise n_;
  std::mt19937 rng_;
  std::normal_distribution<double> nd_{0.0, 1.0};
  quadctl::Vec3 bg_, ba_, prev_v_ = quadctl::Vec3::Zero();
  bool have_prev_v_ = false, have_sample_ = false, delivering_ = true;
  std::uint64_t seq_ = 0;
  LowState cur_, prev_, out_;
};

}  // namespace quadctl_sim
