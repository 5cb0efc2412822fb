#pragma once
// Simulation<ModelT>: the quadctl robot in Simbody with motor drivers,
// pushes, contact sensing, fall detection and a fixed-rate control loop.
//
//   Simulation<Model> sim(model, cfg);
//   sim.initialize(q0, v0, first_command);        // t = 0
//   while (...) {
//     const auto& m = sim.measure();               // ground truth at t_k
//     sim.setCommand(controller(m));               // latched at t_k
//     sim.setPushForce(pushForceAt(pushes, t_k));  // held over the tick
//     sim.step();                                  // t_k -> t_k + control_dt
//   }
//
// Physics (see docs/simulation.md):
//   * SimbodyRobot: free base + pin joints from the quadctl Model, uniform
//     gravity, sphere feet (model.foot_radius, centred on the foot point) on
//     a z-up half-space, Hunt-Crossley compliant contact with Stribeck
//     friction (ContactParams; mu configurable).
//   * MotorForceImpl: continuous PD + feed-forward, saturated at
//     model.tau_max (motor.hpp).
//   * PushForceImpl: a world-frame force at the trunk's CoM (push.hpp).
//   * Integrator: CPodes BDF/Newton with accuracy 1e-3 by default (the
//     fastest accurate choice on this machine, see shared/notes/simbody.md);
//     RK-Merson or fixed-step semi-explicit Euler on request.  Interpolation
//     is off: every stepTo lands exactly on the control tick.
// Measured contact: per foot, the compliant-contact force on the foot
// sphere (ground frame) and the contact point; a foot is "in contact" when
// its normal force exceeds contact_threshold.
// Falls (checked kinematically, no extra contact geometry): trunk origin
// below fall_height, |roll| or |pitch| above fall_tilt, or any non-foot
// body touching the ground, approximated by the URDF collision shapes:
// the trunk box corners below z = 0, and points along every leg link
// (origin, middle, end; the last link's end is the foot and is skipped,
// the calf checked only at its origin and middle) closer to the ground
// than that link's collision radius.
// Compile with -UNDEBUG (see simbody_robot.hpp).
#include <Simbody.h>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "quadctl/model/configuration.hpp"
#include "quadctl_sim/motor.hpp"
#include "quadctl_sim/plant.hpp"
#include "quadctl_sim/push.hpp"
#include "quadctl_sim/simbody_robot.hpp"

namespace quadctl_sim {

enum class IntegratorType { CPodes, CPodesFunctional, CPodesAdams, RungeKuttaMerson, RungeKutta3, Verlet, SemiExplicitEuler2,
                            SemiExplicitEuler2ErrorControlled };

inline const char* toString(IntegratorType t) {
  switch (t) {
    case IntegratorType::CPodes: return "cpodes";
    case IntegratorType::CPodesFunctional: return "cpodes-functional";
    case IntegratorType::CPodesAdams: return "cpodes-adams";
    case IntegratorType::RungeKuttaMerson: return "rk-merson";
    case IntegratorType::RungeKutta3: return "rk3";
    case IntegratorType::Verlet: return "verlet";
    case IntegratorType::SemiExplicitEuler2: return "semi-explicit-euler2";
    case IntegratorType::SemiExplicitEuler2ErrorControlled: return "semi-explicit-euler2-ec";
  }
  return "?";
}

/// Collision shapes used only for the fall check (defaults: A1 URDF values;
/// other robots: robots.hpp).
struct FallGeometry {
  quadctl::Vec3 trunk_half_extents = quadctl::Vec3(0.1335, 0.097, 0.057);  ///< trunk box 0.267 x 0.194 x 0.114
  std::array<double, 3> link_radius{0.041, 0.017, 0.008};  ///< hip / thigh / calf collision half-thickness, m
};

struct SimConfig {
  ContactParams contact;
  IntegratorType integrator = IntegratorType::CPodes;
  double accuracy = 1e-3;
  int cpodes_order_limit = 0;    ///< CPodes BDF order limit (0: its default, 5)
  double fixed_step = 5e-4;      ///< s, SemiExplicitEuler2 only
  double control_dt = 0.002;     ///< s, controller period (500 Hz)
  bool advance_q_des = true;     ///< q_des advanced by v_des over the hold
  PlantConfig plant;             ///< what the controller's model leaves out (plant.hpp); default ideal
  double contact_threshold = 5.0;  ///< N, normal force for a measured contact
  double fall_height = 0.15;     ///< m, trunk origin height
  double fall_tilt = 1.0;        ///< rad, |roll| or |pitch|
  FallGeometry fall_geometry;

  /// Contact defaults: ContactParams' (the notes' stiffness 2e7 Pa, mu 0.9 /
  /// 0.8, vt 0.01 m/s) except the Hunt-Crossley dissipation, 2 s/m instead of
  /// 0.5: a coefficient of restitution of about 0.3 at a 0.5 m/s touch-down
  /// (rubber foot) instead of 0.8, and about 30 % fewer integrator
  /// evaluations while trotting (docs/simulation.md).
  SimConfig() { contact.dissipation = 2.0; }

  /// mu_static = mu, mu_dynamic = 0.9 mu (the notes' 0.9 / 0.8 ratio).
  void setFriction(double mu) {
    contact.mu_static = mu;
    contact.mu_dynamic = 0.9 * mu;
  }
};

template <class ModelT>
struct SimMeasurement {
  static constexpr int L = ModelT::kLegs;
  double t = 0.0;
  typename ModelT::ConfigVector q;
  typename ModelT::TangentVector v;
  std::array<quadctl::Vec3, L> foot_pos{};    ///< foot point (sphere centre), world
  std::array<quadctl::Vec3, L> foot_vel{};    ///< world
  std::array<quadctl::Vec3, L> foot_force{};  ///< contact force on the foot, world
  std::array<quadctl::Vec3, L> contact_point{};
  std::array<bool, L> contact{};
  typename ModelT::JointVector tau_demanded;  ///< driver output before saturation
  typename ModelT::JointVector tau_applied;   ///< after saturation (and damping)
  quadctl::Vec3 push_force = quadctl::Vec3::Zero();
};

struct FallStatus {
  bool fell = false;
  std::string reason;
};

template <class ModelT>
class Simulation {
 public:
  static constexpr int nj = ModelT::nj;
  static constexpr int L = ModelT::kLegs;
  using Cfg = typename ModelT::ConfigVector;
  using Tan = typename ModelT::TangentVector;
  using JV = typename ModelT::JointVector;
  using Command = JointCommand<nj>;

  /// `model` is the controller's model; the plant is built from it with the
  /// errors of cfg.plant (plant.hpp).
  Simulation(const ModelT& model, const SimConfig& cfg = SimConfig())
      : model_(model), plant_model_(perturbedModel(model, cfg.plant)), cfg_(cfg) {
    SimbodyRobotOptions ro;
    ro.contact_params = cfg.contact;
    ro.rotor_inertia = cfg.plant.rotor_inertia;
    ro.gear_ratio = cfg.plant.gear_ratio;
    ro.reduction = cfg.plant.reduction;
    ro.stop_stiffness = cfg.plant.stop_stiffness;
    ro.stop_dissipation = cfg.plant.stop_dissipation;
    robot_ = std::make_unique<SimbodyRobot<ModelT>>(plant_model_, ro);
    std::vector<SimTK::MobilizedBodyIndex> jidx;
    for (int i = 0; i < nj; ++i) jidx.push_back(robot_->joints[i].getMobilizedBodyIndex());
    motor_ = new MotorForceImpl<nj>(robot_->matter, jidx, model.tau_max, cfg.plant, cfg.advance_q_des);
    SimTK::Force::Custom(robot_->forces, motor_);  // the subsystem owns the implementation
    push_ = new PushForceImpl(robot_->matter, robot_->base.getMobilizedBodyIndex(),
                              SimbodyRobot<ModelT>::toVec3(model.base_inertia.c));
    SimTK::Force::Custom(robot_->forces, push_);
    robot_->system.realizeTopology();  // again: two forces were added after SimbodyRobot's
    for (int l = 0; l < L; ++l) foot_mobod_[l] = robot_->joints[ModelT::footBody(l)].getMobilizedBodyIndex();
  }
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const ModelT& model() const { return model_; }
  /// The rigid bodies Simbody integrates (model() with the plant's mass errors).
  const ModelT& plantModel() const { return plant_model_; }
  double plantMass() const { return plant_model_.totalMass(); }
  const SimConfig& config() const { return cfg_; }
  SimbodyRobot<ModelT>& robot() { return *robot_; }
  const SimTK::Integrator& integrator() const { return *integ_; }

  /// Base height that puts the lowest foot sphere `penetration` into the ground.
  double standingBaseHeight(const Cfg& q, double penetration = 1e-3) const {
    SimTK::State s = robot_->system.getDefaultState();
    Cfg q0 = q;
    q0[2] = 0.0;
    robot_->setState(s, q0, Tan::Zero());
    robot_->system.realize(s, SimTK::Stage::Position);
    double zmin = 1e10;
    for (int l = 0; l < L; ++l) zmin = std::min(zmin, footPosition(s, l).z());
    return -zmin + footRadius() - penetration;
  }
  double footRadius() const { return model_.foot_radius > 0 ? model_.foot_radius : 0.02; }

  /// Start at t = 0 from (q, v) with a first motor command.
  void initialize(const Cfg& q, const Tan& v, const Command& cmd0) {
    SimTK::State s = robot_->system.getDefaultState();
    robot_->setState(s, q, v);
    s.setTime(0.0);
    motor_->setCommand(cmd0, 0.0);
    pending_.assign(static_cast<size_t>(std::max(0, cfg_.plant.latency_ticks)), cmd0);
    push_->setForce(quadctl::Vec3::Zero());
    switch (cfg_.integrator) {
      case IntegratorType::CPodes:
        {
          auto cp = std::make_unique<SimTK::CPodesIntegrator>(robot_->system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
          if (cfg_.cpodes_order_limit > 0) cp->setOrderLimit(cfg_.cpodes_order_limit);
          integ_ = std::move(cp);
        }
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::CPodesFunctional:
        integ_ = std::make_unique<SimTK::CPodesIntegrator>(robot_->system, SimTK::CPodes::BDF, SimTK::CPodes::Functional);
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::CPodesAdams:
        integ_ = std::make_unique<SimTK::CPodesIntegrator>(robot_->system, SimTK::CPodes::Adams, SimTK::CPodes::Functional);
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::RungeKuttaMerson:
        integ_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(robot_->system);
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::RungeKutta3:
        integ_ = std::make_unique<SimTK::RungeKutta3Integrator>(robot_->system);
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::Verlet:
        integ_ = std::make_unique<SimTK::VerletIntegrator>(robot_->system);
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::SemiExplicitEuler2ErrorControlled:
        integ_ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(robot_->system);
        integ_->setAccuracy(cfg_.accuracy);
        break;
      case IntegratorType::SemiExplicitEuler2:
        integ_ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(robot_->system);
        integ_->setFixedStepSize(cfg_.fixed_step);
        break;
    }
    integ_->setAllowInterpolation(false);
    integ_->initialize(s);
    tick_ = 0;
    measured_ = false;
  }

  double time() const { return integ_->getState().getTime(); }
  long ticks() const { return tick_; }

  /// Latch a new motor command at the current time; with latency_ticks = n
  /// the driver applies the command given n ticks earlier.
  void setCommand(const Command& c) {
    if (pending_.empty()) {
      motor_->setCommand(c, time());
    } else {
      motor_->setCommand(pending_.front(), time());
      pending_.erase(pending_.begin());
      pending_.push_back(c);
    }
    integ_->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    measured_ = false;
  }
  const Command& command() const { return motor_->command(); }

  /// Hold a world-frame force on the trunk CoM from now until changed.
  void setPushForce(const quadctl::Vec3& f) {
    if ((f - push_->force()).norm() == 0.0) return;
    push_->setForce(f);
    integ_->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    measured_ = false;
  }

  /// Hold a world-frame torque on the trunk from now until changed.
  void setTrunkTorque(const quadctl::Vec3& m) {
    if ((m - push_->torque()).norm() == 0.0) return;
    push_->setTorque(m);
    integ_->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    measured_ = false;
  }

  /// Advance one control period (exactly onto the next tick).
  void step() {
    const double t_next = (tick_ + 1) * cfg_.control_dt;
    while (integ_->getTime() < t_next - 1e-12) integ_->stepTo(t_next);
    ++tick_;
    measured_ = false;
  }

  /// Ground truth at the current time.
  const SimMeasurement<ModelT>& measure() {
    if (measured_) return meas_;
    const SimTK::State& s = integ_->getState();
    robot_->system.realize(s, SimTK::Stage::Velocity);
    auto& m = meas_;
    m.t = s.getTime();
    robot_->getState(s, m.q, m.v);
    for (int l = 0; l < L; ++l) {
      m.foot_pos[l] = footPosition(s, l);
      const SimTK::Vec3 fv = robot_->joints[ModelT::footBody(l)].findStationVelocityInGround(
          s, SimbodyRobot<ModelT>::toVec3(model_.foot_offset[l]));
      m.foot_vel[l] = SimbodyRobot<ModelT>::toEigen(fv);
      m.foot_force[l].setZero();
      m.contact_point[l] = m.foot_pos[l] - quadctl::Vec3(0, 0, footRadius());
    }
    const SimTK::ContactSnapshot& snap = robot_->tracker.getActiveContacts(s);
    const int n = robot_->contact.getNumContactForces(s);
    for (int k = 0; k < n; ++k) {
      const SimTK::ContactForce& cf = robot_->contact.getContactForce(s, k);
      if (!snap.hasContact(cf.getContactId())) continue;
      const SimTK::Contact& c = snap.getContactById(cf.getContactId());
      const SimTK::MobilizedBodyIndex b1 = robot_->tracker.getMobilizedBody(c.getSurface1()).getMobilizedBodyIndex();
      const SimTK::MobilizedBodyIndex b2 = robot_->tracker.getMobilizedBody(c.getSurface2()).getMobilizedBodyIndex();
      for (int l = 0; l < L; ++l) {
        // Ground is surface 1 (added first): getForceOnSurface2 acts on the foot.
        double sign = 0.0;
        if (b2 == foot_mobod_[l]) sign = 1.0;
        else if (b1 == foot_mobod_[l]) sign = -1.0;
        if (sign == 0.0) continue;
        m.foot_force[l] += sign * SimbodyRobot<ModelT>::toEigen(cf.getForceOnSurface2()[1]);
        m.contact_point[l] = SimbodyRobot<ModelT>::toEigen(cf.getContactPoint());
      }
    }
    for (int l = 0; l < L; ++l) m.contact[l] = m.foot_force[l].z() > cfg_.contact_threshold;
    motor_->torques(s, m.tau_demanded, m.tau_applied);
    m.push_force = push_->force();
    measured_ = true;
    return m;
  }

  /// Roll and pitch (Z-Y-X Euler) of the trunk.
  static void rollPitch(const quadctl::Mat3& R, double& roll, double& pitch) {
    roll = std::atan2(R(2, 1), R(2, 2));
    pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  }

  /// Fall check on the current state (see the header comment).
  FallStatus checkFall() {
    const auto& m = measure();
    const SimTK::State& s = integ_->getState();
    FallStatus f;
    auto fall = [&](const std::string& r) {
      if (!f.fell) {
        f.fell = true;
        f.reason = r;
      }
    };
    if (!m.q.allFinite() || !m.v.allFinite()) fall("non-finite state");
    if (m.q[2] < cfg_.fall_height) fall("trunk height " + std::to_string(m.q[2]) + " m");
    const quadctl::Mat3 R = quadctl::rotationFromQuat(quadctl::baseQuaternion<ModelT>(m.q));
    double roll, pitch;
    rollPitch(R, roll, pitch);
    if (std::abs(roll) > cfg_.fall_tilt) fall("roll " + std::to_string(roll) + " rad");
    if (std::abs(pitch) > cfg_.fall_tilt) fall("pitch " + std::to_string(pitch) + " rad");
    const auto& g = cfg_.fall_geometry;
    for (int c = 0; c < 8; ++c) {
      const quadctl::Vec3 corner((c & 1 ? 1 : -1) * g.trunk_half_extents.x(), (c & 2 ? 1 : -1) * g.trunk_half_extents.y(),
                                 (c & 4 ? 1 : -1) * g.trunk_half_extents.z());
      if ((m.q.template head<3>() + R * corner).z() < 0.0) fall("trunk touches the ground");
    }
    for (int l = 0; l < L; ++l) {
      for (int k = 0; k < ModelT::kJointsPerLeg; ++k) {
        const int i = ModelT::jointIndex(l, k);
        const bool last = k == ModelT::kJointsPerLeg - 1;
        const quadctl::Vec3 end = last ? model_.foot_offset[l] : model_.joint_placement[i + 1].p;
        const double r = g.link_radius[std::min<int>(k, static_cast<int>(g.link_radius.size()) - 1)];
        const int npts = last ? 2 : 3;  // origin, middle (, end)
        for (int p = 0; p < npts; ++p) {
          const quadctl::Vec3 local = 0.5 * p * end;
          const SimTK::Vec3 w = robot_->joints[i].findStationLocationInGround(s, SimbodyRobot<ModelT>::toVec3(local));
          if (w[2] < r) fall("leg " + std::to_string(l) + " link " + std::to_string(k) + " touches the ground");
        }
      }
    }
    return f;
  }

 private:
  quadctl::Vec3 footPosition(const SimTK::State& s, int l) const {
    return SimbodyRobot<ModelT>::toEigen(robot_->joints[ModelT::footBody(l)].findStationLocationInGround(
        s, SimbodyRobot<ModelT>::toVec3(model_.foot_offset[l])));
  }

  ModelT model_;
  ModelT plant_model_;
  SimConfig cfg_;
  std::vector<Command> pending_;  // commands not applied yet (latency)
  std::unique_ptr<SimbodyRobot<ModelT>> robot_;
  MotorForceImpl<nj>* motor_ = nullptr;  // owned by the force subsystem
  PushForceImpl* push_ = nullptr;        // owned by the force subsystem
  std::unique_ptr<SimTK::Integrator> integ_;
  std::array<SimTK::MobilizedBodyIndex, L> foot_mobod_{};
  long tick_ = 0;
  bool measured_ = false;
  SimMeasurement<ModelT> meas_;
};

}  // namespace quadctl_sim
