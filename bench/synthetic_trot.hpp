#pragma once
// A deterministic synthetic trotting state sequence (for bench/tick_replay.cpp,
// bench_wbc.cpp and the control tests): the A1's kinematics moved along a
// trot -- base pose and joint angles varying smoothly (analytic velocities),
// contact flags from the trot pairs (FL+RR, FR+RL, half a period each).
// Not a dynamic simulation: states the controller can be timed on.
#include <array>
#include <cmath>

#include "quadctl/model/configuration.hpp"

namespace quadctl_bench {

template <class ModelT>
struct SyntheticTrot {
  static constexpr int L = ModelT::kLegs;
  static constexpr int J = ModelT::kJointsPerLeg;
  using Q = typename ModelT::ConfigVector;
  using V = typename ModelT::TangentVector;

  double period = 0.4;   ///< s, trot period
  double speed = 0.3;    ///< m/s forward
  double height = 0.30;  ///< m, mean base height
  Eigen::Matrix<double, J, 1> nominal = Eigen::Matrix<double, J, 1>::Zero();

  SyntheticTrot() {
    if constexpr (J == 3) nominal << 0.0, 0.8, -1.6;
  }

  /// Leg phase offsets: diagonal pairs.
  static double offset(int l) { return (l == 0 || l == L - 1) ? 0.0 : 0.5; }

  void stateAt(const ModelT& model, double t, Q& q, V& v, std::array<bool, L>& contact) const {
    using quadctl::Vec3;
    const double w = 2.0 * M_PI / period;
    q = quadctl::neutralConfiguration(model);
    v.setZero();
    // Base: forward motion, small sway / bounce, roll / pitch / yaw oscillations.
    q[0] = speed * t;
    v[0] = speed;
    q[1] = 0.01 * std::sin(2 * w * t);
    v[1] = 0.02 * w * std::cos(2 * w * t);
    q[2] = height + 0.005 * std::cos(2 * w * t);
    v[2] = -0.01 * w * std::sin(2 * w * t);
    const double r = 0.02 * std::sin(w * t), rd = 0.02 * w * std::cos(w * t);
    const double p = 0.01 * std::sin(2 * w * t), pd = 0.02 * w * std::cos(2 * w * t);
    const double y = 0.05 * std::sin(0.25 * w * t), yd = 0.0125 * w * std::cos(0.25 * w * t);
    const quadctl::Mat3 Rz = quadctl::rotZ(y), Ry = quadctl::rotY(p), Rx = quadctl::rotX(r);
    quadctl::setBaseQuaternion<ModelT>(q, quadctl::Quat(Rz * Ry * Rx));
    const Vec3 omega = yd * Vec3::UnitZ() + pd * (Rz * Vec3::UnitY()) + rd * (Rz * Ry * Vec3::UnitX());
    v.template segment<3>(3) = omega;
    // Legs: swing for the first half of each leg's cycle.
    for (int l = 0; l < L; ++l) {
      double th = t / period + offset(l);
      th -= std::floor(th);
      contact[l] = th >= 0.5;
      const double a = 2.0 * M_PI * th;
      for (int k = 0; k < J; ++k) {
        double x = nominal[k], xd = 0.0;
        if (k == 0) {
          x += 0.05 * std::sin(a);
          xd = 0.05 * w * std::cos(a);
        } else if (k == 1) {
          x += 0.2 * std::sin(a);
          xd = 0.2 * w * std::cos(a);
        } else {
          x -= 0.25 * (1.0 - std::cos(a));
          xd = -0.25 * w * std::sin(a);
        }
        q[7 + l * J + k] = x;
        v[6 + l * J + k] = xd;
      }
    }
  }
};

}  // namespace quadctl_bench
