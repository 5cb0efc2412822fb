#pragma once
// Build a Simbody multibody system from a quadctl Model, so the simulator and
// the controller always describe the same robot.  Compile every translation
// unit that includes this with -UNDEBUG (Debian's SimTK is built without
// NDEBUG and a class changes layout with it).
//
// Coordinate maps (quadctl <-> Simbody), see quadctl/model/model.hpp:
//   Simbody free mobilizer: q = (qw, qx, qy, qz, px, py, pz),
//                           u = (w_world, v_origin_world)
//   quadctl:                q = (p, qx, qy, qz, qw, joints), v = (v, w, qd)
// Pin mobilizers rotate about their frames' z axis: the URDF axis is mapped
// onto z with the same rotation on both the inboard and outboard frames.
#include <Simbody.h>
#include <array>
#include <cmath>
#include <vector>
#include "quadctl/model/configuration.hpp"

namespace quadctl_sim {

struct ContactParams {
  double stiffness = 2e7;           ///< Pa (Hunt-Crossley via CompliantContactSubsystem)
  double dissipation = 0.5;         ///< s/m
  double mu_static = 0.9;
  double mu_dynamic = 0.8;
  double mu_viscous = 0.0;
  double transition_velocity = 0.01;  ///< m/s, Stribeck transition
};

struct SimbodyRobotOptions {
  bool gravity = true;
  bool contact = true;
  ContactParams contact_params;
  /// Reflected rotor inertia per joint (kg m^2 at the joint; 0: no rotors),
  /// modelled by geared rotor bodies (see plant.hpp).
  double rotor_inertia = 0.0;
  double gear_ratio = 9.1;
  /// Per leg joint: inertia times r^2, gear ratio times r (plant.hpp PlantConfig::reduction).
  std::array<double, 3> reduction{1.0, 1.0, 1.0};
  /// Joint-limit stops at the model's finite q_min / q_max (plant.hpp; 0: none).
  double stop_stiffness = 0.0;    ///< N m/rad
  double stop_dissipation = 0.0;  ///< s/rad
};

/// A rotor geared to the pin `joint`: a pin in the joint's parent body at
/// the joint's inboard frame X_PF (the same z axis), axis inertia
/// reflected_inertia / N^2, its speed N times the joint's
/// (Constraint::SpeedCoupler u_rotor = N u_joint). Its kinetic energy is
/// then 1/2 reflected_inertia qd^2: an armature on the joint (plant.hpp;
/// tests/sim/test_sim_harness.cpp checks it on one joint). The rotor's mass
/// (1 g) and transverse inertia are negligible; they only keep the body
/// non-degenerate.
inline SimTK::MobilizedBody::Pin addGearedRotor(SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBody& parent,
                                                const SimTK::Transform& X_PF, const SimTK::MobilizedBody& joint,
                                                double reflected_inertia, double N) {
  using namespace SimTK;
  const Body::Rigid rotor_body(MassProperties(1e-3, Vec3(0), Inertia(reflected_inertia / (N * N))));
  MobilizedBody::Pin rotor(parent, X_PF, rotor_body, Transform());
  Vector coef(3);
  coef[0] = N;     // u_joint
  coef[1] = -1.0;  // u_rotor
  coef[2] = 0.0;
  std::vector<MobilizedBodyIndex> bodies{joint.getMobilizedBodyIndex(), rotor.getMobilizedBodyIndex()};
  std::vector<MobilizerUIndex> us{MobilizerUIndex(0), MobilizerUIndex(0)};
  Constraint::SpeedCoupler(matter, new Function::Linear(coef), bodies, us);
  return rotor;
}

template <class ModelT>
class SimbodyRobot {
 public:
  static constexpr int nj = ModelT::nj;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::ContactTrackerSubsystem tracker;
  SimTK::CompliantContactSubsystem contact;
  SimTK::MobilizedBody::Free base;
  std::vector<SimTK::MobilizedBody::Pin> joints;  ///< joint i moves body i
  std::vector<SimTK::MobilizedBody::Pin> rotors;  ///< rotor of joint i (empty without rotor inertia)

  explicit SimbodyRobot(const ModelT& model, const SimbodyRobotOptions& opt = {})
      : matter(system), forces(system), tracker(system), contact(system, tracker), model_(model) {
    using namespace SimTK;
    base = MobilizedBody::Free(matter.Ground(), Transform(), bodyOf(model.base_inertia), Transform());
    joints.reserve(nj);
    for (int i = 0; i < nj; ++i) {
      const int p = ModelT::parent(i);
      MobilizedBody& parent = p < 0 ? static_cast<MobilizedBody&>(base) : static_cast<MobilizedBody&>(joints[p]);
      const Rotation axisToZ(UnitVec3(toVec3(model.joint_axis[i])), ZAxis);
      const auto& P = model.joint_placement[i];
      const Transform X_PF(toRotation(P.R) * axisToZ, toVec3(P.p));
      const Transform X_BM(axisToZ, Vec3(0));
      joints.emplace_back(parent, X_PF, bodyOf(model.body_inertia[i]), X_BM);
    }
    for (int i = 0; i < nj; ++i) {
      const double r = opt.reduction[static_cast<size_t>(i) % opt.reduction.size()];
      gear_ratio_[i] = opt.gear_ratio * r;
      rotor_inertia_[i] = opt.rotor_inertia * r * r;
    }
    if (opt.rotor_inertia > 0.0) addRotors(model);
    if (opt.stop_stiffness > 0.0)
      for (int i = 0; i < nj; ++i)
        if (std::abs(model.q_min[i]) < 1e9 && std::abs(model.q_max[i]) < 1e9)
          Force::MobilityLinearStop(forces, joints[i], MobilizerQIndex(0), opt.stop_stiffness, opt.stop_dissipation,
                                    model.q_min[i], model.q_max[i]);
    if (opt.gravity) Force::UniformGravity(forces, matter, toVec3(model.gravity));
    if (opt.contact) {
      const auto& c = opt.contact_params;
      contact.setTransitionVelocity(c.transition_velocity);
      const ContactMaterial mat(c.stiffness, c.dissipation, c.mu_static, c.mu_dynamic, c.mu_viscous);
      // Ground first, so it is surface 1 of every contact.  The half-space
      // normal is its -x axis: rotate by pi/2 about y for a z-up ground.
      matter.Ground().updBody().addContactSurface(Transform(Rotation(Pi / 2, YAxis), Vec3(0)),
                                                  ContactSurface(ContactGeometry::HalfSpace(), mat));
      const double r = model.foot_radius > 0 ? model.foot_radius : 0.02;
      for (int l = 0; l < ModelT::kLegs; ++l) {
        // Sphere centred on the foot point (as in Unitree's URDF): standing,
        // the foot point is r above the ground.
        feet_surface_.push_back(joints[ModelT::footBody(l)].updBody().addContactSurface(
            Transform(Vec3(toVec3(model.foot_offset[l]))), ContactSurface(ContactGeometry::Sphere(r), mat)));
      }
    }
    system.realizeTopology();
  }

  const ModelT& model() const { return model_; }
  const SimTK::MobilizedBody& body(int i) const {
    return i < 0 ? static_cast<const SimTK::MobilizedBody&>(base) : joints[i];
  }

  /// Write quadctl (q, v) into a Simbody state (stage drops to Model+).
  void setState(SimTK::State& s, const typename ModelT::ConfigVector& q,
                const typename ModelT::TangentVector& v) const {
    const quadctl::Quat quat = quadctl::baseQuaternion<ModelT>(q).normalized();
    base.setQToFitTransform(s, SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(quat.w(), quat.x(), quat.y(), quat.z())),
                                                toVec3(q.template head<3>())));
    base.setUToFitVelocity(s, SimTK::SpatialVec(toVec3(v.template segment<3>(3)), toVec3(v.template head<3>())));
    for (int i = 0; i < nj; ++i) {
      joints[i].setOneQ(s, 0, q[7 + i]);
      joints[i].setOneU(s, 0, v[6 + i]);
    }
    for (size_t i = 0; i < rotors.size(); ++i) rotors[i].setOneU(s, 0, gear_ratio_[i] * v[6 + i]);
  }

  /// Read quadctl (q, v) from a Simbody state realised to Velocity.
  void getState(const SimTK::State& s, typename ModelT::ConfigVector& q,
                typename ModelT::TangentVector& v) const {
    const SimTK::Transform& X = base.getBodyTransform(s);
    const SimTK::Quaternion sq = X.R().convertRotationToQuaternion();
    q.template head<3>() = toEigen(X.p());
    quadctl::setBaseQuaternion<ModelT>(q, quadctl::Quat(sq[0], sq[1], sq[2], sq[3]));
    const SimTK::SpatialVec& V = base.getBodyVelocity(s);
    v.template head<3>() = toEigen(V[1]);
    v.template segment<3>(3) = toEigen(V[0]);
    for (int i = 0; i < nj; ++i) {
      q[7 + i] = joints[i].getOneQ(s, 0);
      v[6 + i] = joints[i].getOneU(s, 0);
    }
  }

  /// Index maps between quadctl v-order and Simbody u-order.
  static int simbodyU(int quadctl_v) {
    if (quadctl_v < 3) return quadctl_v + 3;  // linear velocity comes second in Simbody
    if (quadctl_v < 6) return quadctl_v - 3;
    return quadctl_v;
  }
  template <class Vec>
  static typename ModelT::TangentVector fromSimbodyU(const Vec& u) {
    typename ModelT::TangentVector v;
    for (int i = 0; i < ModelT::nv; ++i) v[i] = u[simbodyU(i)];
    return v;
  }
  static SimTK::Vector toSimbodyU(const typename ModelT::TangentVector& v) {
    SimTK::Vector u(ModelT::nv);
    for (int i = 0; i < ModelT::nv; ++i) u[simbodyU(i)] = v[i];
    return u;
  }

  static SimTK::Vec3 toVec3(const quadctl::Vec3& x) { return SimTK::Vec3(x.x(), x.y(), x.z()); }
  static quadctl::Vec3 toEigen(const SimTK::Vec3& x) { return quadctl::Vec3(x[0], x[1], x[2]); }
  static SimTK::Rotation toRotation(const quadctl::Mat3& R) {
    SimTK::Mat33 M;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M(r, c) = R(r, c);
    return SimTK::Rotation(M, true);
  }

  /// MassProperties takes the inertia about the body origin; quadctl keeps it
  /// about the centre of mass.
  static SimTK::Body::Rigid bodyOf(const quadctl::Inertia& I) {
    const quadctl::Mat3 Io = I.inertiaAboutOrigin();
    const SimTK::Inertia In(SimTK::Vec3(Io(0, 0), Io(1, 1), Io(2, 2)), SimTK::Vec3(Io(0, 1), Io(0, 2), Io(1, 2)));
    return SimTK::Body::Rigid(SimTK::MassProperties(I.m, toVec3(I.c), In));
  }

 private:
  // Rotor i: addGearedRotor on joint i (its parent body, its inboard frame).
  // Created after every joint so that the joints' q and u keep their indices.
  void addRotors(const ModelT& model) {
    using namespace SimTK;
    rotors.reserve(nj);
    for (int i = 0; i < nj; ++i) {
      const int p = ModelT::parent(i);
      MobilizedBody& parent = p < 0 ? static_cast<MobilizedBody&>(base) : static_cast<MobilizedBody&>(joints[p]);
      const Rotation axisToZ(UnitVec3(toVec3(model.joint_axis[i])), ZAxis);
      const auto& P = model.joint_placement[i];
      rotors.push_back(addGearedRotor(matter, parent, Transform(toRotation(P.R) * axisToZ, toVec3(P.p)), joints[i],
                                      rotor_inertia_[i], gear_ratio_[i]));
    }
  }

  ModelT model_;
  std::array<double, nj> gear_ratio_{};     ///< rotor speed / joint speed, per joint
  std::array<double, nj> rotor_inertia_{};  ///< reflected at the joint, per joint
  std::vector<int> feet_surface_;
};

}  // namespace quadctl_sim
