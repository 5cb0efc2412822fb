#pragma once
// Motor driver model: the hybrid joint command of the controller
// (q_des, v_des, tau_ff, Kp, Kd per joint, the paper's Sect. 3.4) applied as
// a joint-level driver would, inside the physics.
//
//   tau_i(t) = sat_i( tau_ff_i + Kp_i (q_des_i(t) - q_i(t)) + Kd_i (v_des_i - qd_i(t)) )
//   q_des_i(t) = q_des_i + v_des_i (t - t_k)   (advance_q_des, the default)
//             = q_des_i                        (advance_q_des = false: held)
//   sat_i(x)  = clamp(x, -tau_max_i, tau_max_i)  (the URDF effort limits)
//
// The command (q_des, v_des, tau_ff, Kp, Kd) is latched at the controller
// tick t_k and held until the next one; the PD part is evaluated
// continuously, at every integrator evaluation, from the simulator's q and
// qd (not frozen for the 2 ms of the control period).  Saturation is applied
// to the sum, after the PD, whatever the controller asked, at the plant's
// torque limit (effort limit and torque-speed line, plant.hpp).  The joint
// friction of the plant (viscous + smooth Coulomb, plant.hpp) is added after
// saturation: it is a passive property of the gearbox, not of the driver.
//
// Compile with -UNDEBUG (see simbody_robot.hpp).
#include <Simbody.h>
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "quadctl/control/joint_command.hpp"
#include "quadctl_sim/plant.hpp"

namespace quadctl_sim {

/// What the controller sends to the drivers: quadctl's JointCommand
/// {q_des, v_des, tau_ff, Kp, Kd} per joint (control/joint_command.hpp).
using quadctl::control::JointCommand;

/// Force::Custom implementation of NJ joint drivers on one-dof mobilizers.
template <int NJ>
class MotorForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  using JV = Eigen::Matrix<double, NJ, 1>;

  MotorForceImpl(const SimTK::SimbodyMatterSubsystem& matter, std::vector<SimTK::MobilizedBodyIndex> joints,
                 const JV& tau_max, const PlantConfig& plant, bool advance_q_des)
      : matter_(matter), joints_(std::move(joints)), tau_max_(tau_max), plant_(plant),
        advance_(advance_q_des) {}

  /// Latch a new command at time t0 (held until the next call).
  void setCommand(const JointCommand<NJ>& c, double t0) {
    cmd_ = c;
    t0_ = t0;
  }
  const JointCommand<NJ>& command() const { return cmd_; }
  double commandTime() const { return t0_; }
  void setEnabled(bool on) { enabled_ = on; }

  /// Driver output of joint i at (q, qd, t): demanded (before saturation) and applied.
  void torque(int i, double q, double qd, double t, double& demanded, double& applied) const {
    if (!enabled_) {
      demanded = applied = plant_.frictionTorque(qd, i);
      return;
    }
    const double qdes = cmd_.q_des[i] + (advance_ ? cmd_.v_des[i] * (t - t0_) : 0.0);
    demanded = cmd_.tau_ff[i] + cmd_.kp[i] * (qdes - q) + cmd_.kd[i] * (cmd_.v_des[i] - qd);
    const double lim = plant_.torqueLimit(tau_max_[i], demanded, qd, i);
    applied = std::clamp(demanded, -lim, lim) + plant_.frictionTorque(qd, i);
  }

  /// Both torque vectors at a state realised to Velocity.
  void torques(const SimTK::State& s, JV& demanded, JV& applied) const {
    for (int i = 0; i < NJ; ++i) {
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(joints_[i]);
      torque(i, mb.getOneQ(s, 0), mb.getOneU(s, 0), s.getTime(), demanded[i], applied[i]);
    }
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const double t = s.getTime();
    for (int i = 0; i < NJ; ++i) {
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(joints_[i]);
      double dem, app;
      torque(i, mb.getOneQ(s, 0), mb.getOneU(s, 0), t, dem, app);
      mb.applyOneMobilityForce(s, 0, app, mobilityForces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<SimTK::MobilizedBodyIndex> joints_;
  JV tau_max_;
  PlantConfig plant_;
  bool advance_ = true;
  bool enabled_ = true;
  JointCommand<NJ> cmd_;
  double t0_ = 0.0;
};

}  // namespace quadctl_sim
