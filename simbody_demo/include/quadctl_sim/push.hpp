#pragma once
// External pushes on the trunk: a force of given direction and magnitude,
// applied at the trunk's centre of mass for a given duration from a given
// start time.  The harness evaluates the schedule at each control tick and
// holds the force over the tick (like the motor command), so a push whose
// start and duration are multiples of the control period delivers exactly
// magnitude * duration of impulse; other times are rounded to the tick grid.
// Compile with -UNDEBUG (see simbody_robot.hpp).
#include <Simbody.h>
#include <cmath>
#include <vector>
#include "quadctl/spatial/so3.hpp"

namespace quadctl_sim {

struct Push {
  double start = 0.0;     ///< s (simulation time)
  double duration = 0.05; ///< s
  quadctl::Vec3 direction = quadctl::Vec3(0.0, -1.0, 0.0);  ///< world frame (normalised on use)
  double magnitude = 160.0;  ///< N

  double impulse() const { return magnitude * duration; }
  bool active(double t) const { return t >= start - 1e-9 && t < start + duration - 1e-9; }
  quadctl::Vec3 force() const {
    const double n = direction.norm();
    return n > 0.0 ? quadctl::Vec3(magnitude * direction / n) : quadctl::Vec3::Zero();
  }
};

/// Sum of the pushes active at t (world frame).
inline quadctl::Vec3 pushForceAt(const std::vector<Push>& pushes, double t) {
  quadctl::Vec3 f = quadctl::Vec3::Zero();
  for (const auto& p : pushes)
    if (p.active(t)) f += p.force();
  return f;
}

/// Force::Custom: a world-frame force held on a station of one body, and a
/// world-frame torque on that body (the stiffness scenario's disturbance).
class PushForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  PushForceImpl(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex body, SimTK::Vec3 station)
      : matter_(matter), body_(body), station_(station) {}

  void setForce(const quadctl::Vec3& f) { f_ = SimTK::Vec3(f.x(), f.y(), f.z()); }
  quadctl::Vec3 force() const { return quadctl::Vec3(f_[0], f_[1], f_[2]); }
  void setTorque(const quadctl::Vec3& m) { m_ = SimTK::Vec3(m.x(), m.y(), m.z()); }
  quadctl::Vec3 torque() const { return quadctl::Vec3(m_[0], m_[1], m_[2]); }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {
    const SimTK::MobilizedBody& b = matter_.getMobilizedBody(body_);
    if (m_[0] != 0.0 || m_[1] != 0.0 || m_[2] != 0.0) b.applyBodyTorque(s, m_, bodyForces);
    if (f_[0] == 0.0 && f_[1] == 0.0 && f_[2] == 0.0) return;
    b.applyForceToBodyPoint(s, station_, f_, bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::MobilizedBodyIndex body_;
  SimTK::Vec3 station_;
  SimTK::Vec3 f_ = SimTK::Vec3(0.0);
  SimTK::Vec3 m_ = SimTK::Vec3(0.0);
};

}  // namespace quadctl_sim
