#pragma once
// Synthetic robots for algorithm tests that must not depend on the URDF
// loader: an A1-sized quadruped with general (non axis-aligned) joint axes,
// offset placements and full inertia tensors, and random states.
#include <random>
#include "quadctl/model/configuration.hpp"
#include "quadctl/model/model.hpp"

namespace quadctl_test {
using namespace quadctl;

inline Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

inline Vec3 randomVec(std::mt19937& rng, double s = 1.0) {
  std::uniform_real_distribution<double> u(-s, s);
  return Vec3(u(rng), u(rng), u(rng));
}

/// A positive-definite inertia that satisfies the triangle inequality.
inline Mat3 randomInertiaTensor(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(0.3, 1.0);
  const Vec3 d(u(rng), u(rng), u(rng));
  Vec3 p;  // principal moments from a mass distribution: always physical
  p << d.y() + d.z(), d.x() + d.z(), d.x() + d.y();
  const Mat3 R = randomRotation(rng);
  return scale * R * p.asDiagonal() * R.transpose();
}

template <int Legs, int J>
Model<Legs, J> makeRandomLeggedModel(unsigned seed) {
  std::mt19937 rng(seed);
  Model<Legs, J> m;
  m.base_inertia = Inertia(6.0, randomVec(rng, 0.02), randomInertiaTensor(rng, 0.05));
  for (int l = 0; l < Legs; ++l) {
    const double ang = 2.0 * M_PI * (l + 0.5) / Legs;
    for (int k = 0; k < J; ++k) {
      const int i = l * J + k;
      Vec3 p = k == 0 ? Vec3(0.2 * std::cos(ang), 0.1 * std::sin(ang), 0.0)
                      : Vec3(0.0, 0.05, -0.2) + randomVec(rng, 0.03);
      m.joint_placement[i] = SE3(k == 0 ? Mat3::Identity() : randomRotation(rng) , p);
      m.joint_axis[i] = randomVec(rng).normalized();
      m.body_inertia[i] = Inertia(0.3 + 0.7 * (J - k) / J, randomVec(rng, 0.05),
                                  randomInertiaTensor(rng, 0.002));
    }
    m.foot_offset[l] = Vec3(0.0, 0.0, -0.2) + randomVec(rng, 0.02);
  }
  m.tau_max.setConstant(33.5);
  return m;
}

template <class ModelT>
typename ModelT::ConfigVector randomConfiguration(std::mt19937& rng) {
  typename ModelT::ConfigVector q;
  q.template head<3>() = randomVec(rng, 1.0);
  setBaseQuaternion<ModelT>(q, Quat(randomRotation(rng)));
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < ModelT::nj; ++i) q[7 + i] = u(rng);
  return q;
}

template <class ModelT>
typename ModelT::TangentVector randomTangent(std::mt19937& rng, double s = 2.0) {
  std::uniform_real_distribution<double> u(-s, s);
  typename ModelT::TangentVector v;
  for (int i = 0; i < ModelT::nv; ++i) v[i] = u(rng);
  return v;
}

}  // namespace quadctl_test
