#pragma once
// What the controller is given: the simulator's ground truth (default) or,
// with `noise`, an IMU/encoder-like corruption of it delayed by one control
// tick.  Noise is white and Gaussian, standard deviations in SensorNoise:
// base position (an estimator's), base orientation (a small random rotation,
// attitude estimate), base linear velocity (estimator), gyro, joint encoders
// and joint velocities.  Contact flags come from the measured normal force
// (threshold in SimConfig) and are delayed with the rest.
#include <random>

#include "quadctl/model/configuration.hpp"
#include "quadctl_sim/controller_interface.hpp"
#include "quadctl_sim/simulation.hpp"

namespace quadctl_sim {

struct SensorNoise {
  double pos = 0.002;        ///< m
  double rot = 0.005;        ///< rad (per axis)
  double lin_vel = 0.02;     ///< m/s
  double ang_vel = 0.02;     ///< rad/s
  double joint_pos = 2e-4;   ///< rad
  double joint_vel = 0.02;   ///< rad/s
};

template <class ModelT>
class Sensor {
 public:
  Sensor(bool noise = false, const SensorNoise& n = SensorNoise(), unsigned seed = 1)
      : noise_(noise), n_(n), rng_(seed) {}

  bool noisy() const { return noise_; }

  /// The controller's view of the measurement taken now.
  const ControllerInput<ModelT>& read(const SimMeasurement<ModelT>& m) {
    ControllerInput<ModelT> cur;
    cur.t = m.t;
    cur.q = m.q;
    cur.v = m.v;
    cur.contact = m.contact;
    if (noise_) {
      corrupt(cur);
      if (!has_prev_) {
        prev_ = cur;
        has_prev_ = true;
      }
      out_ = prev_;     // one tick of latency (the first tick sees itself)
      out_.t = m.t;     // the controller runs now on the old data
      prev_ = cur;
    } else {
      out_ = cur;
    }
    // The raw measurement of now, for controllers that simulate their own
    // sensors from it (pipeline_controller.hpp: SimRobotIo).
    out_.measurement = &m;
    return out_;
  }

 private:
  double g(double s) { return s > 0 ? s * nd_(rng_) : 0.0; }

  void corrupt(ControllerInput<ModelT>& c) {
    for (int i = 0; i < 3; ++i) c.q[i] += g(n_.pos);
    const quadctl::Vec3 dr(g(n_.rot), g(n_.rot), g(n_.rot));
    const quadctl::Mat3 R = quadctl::expSO3(dr) * quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(c.q));
    quadctl::setBaseQuaternion<ModelT>(c.q, quadctl::quatFromRotation(R));
    for (int i = 0; i < 3; ++i) c.v[i] += g(n_.lin_vel);
    for (int i = 3; i < 6; ++i) c.v[i] += g(n_.ang_vel);
    for (int i = 0; i < ModelT::nj; ++i) {
      c.q[7 + i] += g(n_.joint_pos);
      c.v[6 + i] += g(n_.joint_vel);
    }
  }

  bool noise_;
  SensorNoise n_;
  std::mt19937 rng_;
  std::normal_distribution<double> nd_{0.0, 1.0};
  bool has_prev_ = false;
  ControllerInput<ModelT> prev_, out_;
};

}  // namespace quadctl_sim
