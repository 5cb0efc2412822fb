#pragma once
// PlantConfig: the simulated robot is NOT the controller's model.
//
// The controller is built from a quadctl Model (the URDF). The plant that
// Simbody integrates starts from the same Model and then carries what that
// model leaves out:
//   * per-joint viscous damping D (N m s/rad) and Coulomb friction Fc (N m),
//     smooth:  tau_f = -D qd - Fc tanh(qd / v_c).
//     Why smooth and not stick-slip: a stiction model needs switching events,
//     and CPodes restarts its history at every event (3.5x slower, see
//     shared/notes/simbody.md). tanh with v_c = 0.02 rad/s reaches 96 % of
//     Fc at 0.04 rad/s; below that it acts as a stiff viscous damper
//     (Fc / v_c = 12.5 N m s/rad), so a joint held below Fc creeps instead
//     of sticking: at 0.1 N m it creeps at 0.008 rad/s.
//   * reflected rotor inertia Ia (kg m^2 at the joint): a rotor body on a
//     pin in the parent body, coaxial with the joint, inertia Ia / N^2 about
//     its axis, geared to the joint by a speed constraint u_rotor = N u_joint
//     (Constraint::SpeedCoupler). Exact: the rotor's kinetic energy is
//     1/2 (Ia/N^2) |w_parent + N qd a|^2, i.e. the armature Ia on the joint
//     diagonal plus the 1/N gyroscopic coupling of a real gearmotor.
//     Simbody 3.7 has no armature option; tests/sim checks this against the
//     analytic one-joint case qdd = tau / (I_link + Ia).
//   * mass errors: trunk and leg masses scaled (inertia tensors with them,
//     CoM kept), plus seeded random per-link mass, CoM and inertia errors,
//     and a payload point mass on the trunk at an offset from its CoM;
//   * motor limits: |tau| <= tau_scale * tau_max (URDF effort) and, while
//     motoring (tau qd > 0), a torque-speed line: full torque up to
//     speed_knee, falling linearly to zero at speed_max;
//   * command latency: the driver applies the command latched latency_ticks
//     control periods earlier;
//   * joint-limit stops: a real leg hits a mechanical stop near its URDF
//     limit; without one a kicked leg can swing far past it (a 20 N s kick
//     drove the A1's rear abduction 0.097 rad past -0.80, 0.12 with the
//     estimator's slip gate, now its default: the state guard's margin is 0.1). Compliant stops
//     at the model's q_min / q_max (Force::MobilityLinearStop: zero inside
//     the range, -k x (1 + d qd) beyond it): k = 1000 N m/rad, d = 1 s/rad
//     in realistic and the envelope (a guess at a rubber bump stop: 0.05 rad
//     in for 50 N m; not scaled to other robots), none in ideal. No joint of
//     the turn / gaits / push runs of the sweeps comes within 0.37 rad of a
//     limit, so they do not engage there (their metrics are bit-identical
//     with and without); a kick's recovery can reach them.
// Presets (plantPreset): ideal (today's plant: the controller's model,
// damping 0.01 from the URDF), realistic (the default for the demo and the
// scenario tests), and the envelope corners used by scripts/sweep.py.
// The presets' figures are the A1's; adaptToRobot() scales them to another
// robot's actuators (ActuatorFigures, robots.hpp): the same kinds of error,
// at the same fraction of that robot's torque rating and motor speed.
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "quadctl/spatial/inertia.hpp"

namespace quadctl_sim {

struct PlantConfig {
  std::string name = "ideal";
  // Joints (same value on every joint).
  double damping = 0.01;            ///< N m s/rad, viscous (URDF <dynamics damping>)
  double coulomb = 0.0;             ///< N m, Coulomb friction level
  double coulomb_velocity = 0.02;   ///< rad/s, tanh width of the smooth Coulomb model
  double rotor_inertia = 0.0;       ///< kg m^2, reflected at the joint (N^2 I_rotor)
  double gear_ratio = 9.1;          ///< N, Unitree A1/Go1 joint gearbox
  /// Further reduction of each leg joint (hip, thigh, calf) behind the same
  /// motor and gearbox (the Go2's calf: 1.917, its linkage). At that joint
  /// damping and Coulomb are multiplied by it (the same fraction of the
  /// joint's torque rating), rotor inertia by its square, the rotor's speed
  /// ratio by it, and the torque-speed line's speeds divided by it.
  std::array<double, 3> reduction{1.0, 1.0, 1.0};
  // Masses.
  double trunk_mass_scale = 1.0;    ///< trunk mass (and inertia) factor
  double leg_mass_scale = 1.0;      ///< every leg link's mass (and inertia) factor
  unsigned seed = 1;                ///< seed of the per-link perturbations
  double link_mass_sigma = 0.0;     ///< relative standard deviation of each body's mass
  double link_com_sigma = 0.0;      ///< m, standard deviation of each CoM coordinate
  double link_inertia_sigma = 0.0;  ///< relative standard deviation of each inertia tensor
  double payload_mass = 0.0;        ///< kg, point mass on the trunk
  quadctl::Vec3 payload_offset = quadctl::Vec3::Zero();  ///< m, from the trunk CoM, trunk frame
  // Motors.
  double tau_scale = 1.0;           ///< fraction of the URDF effort limit available
  double speed_knee = 0.0;          ///< rad/s, full torque up to here (0: no torque-speed limit)
  double speed_max = 0.0;           ///< rad/s, zero torque (no-load speed)
  int latency_ticks = 0;            ///< control periods between a command and its application
  // Joint-limit stops at the model's q_min / q_max (0: none).
  double stop_stiffness = 0.0;      ///< N m/rad beyond the limit
  double stop_dissipation = 0.0;    ///< s/rad, Hunt-Crossley-like factor (1 + d qd)

  /// reduction[] of joint i (joints numbered leg by leg, three per leg).
  double reductionOf(int joint) const { return reduction[static_cast<size_t>(joint) % reduction.size()]; }
  /// Viscous + smooth Coulomb friction torque on joint `joint` moving at qd.
  double frictionTorque(double qd, int joint = 0) const {
    const double r = reductionOf(joint);
    const double c = coulomb > 0.0 ? r * coulomb * std::tanh(qd / coulomb_velocity) : 0.0;
    return -r * damping * qd - c;
  }
  /// Torque the motor of joint `joint` can deliver in the direction of tau at speed qd.
  double torqueLimit(double tau_max, double tau, double qd, int joint = 0) const {
    double lim = tau_scale * tau_max;
    if (speed_max > 0.0 && tau * qd > 0.0) {
      const double r = reductionOf(joint);
      const double s = std::abs(qd) * r;  // at the motor, in the units of a reduction-1 joint
      if (s > speed_knee) lim *= std::max(0.0, (speed_max - s) / std::max(1e-9, speed_max - speed_knee));
    }
    return lim;
  }
  /// Reflected rotor inertia and rotor speed ratio of joint i.
  double rotorInertiaOf(int joint) const { return rotor_inertia * reductionOf(joint) * reductionOf(joint); }
  double gearRatioOf(int joint) const { return gear_ratio * reductionOf(joint); }
  bool hasRotors() const { return rotor_inertia > 0.0; }
};

/// Named presets: "ideal", "realistic", "envelope-low", "envelope-high".
/// Returns false for an unknown name.
inline bool plantPreset(const std::string& name, PlantConfig& p) {
  p = PlantConfig();
  p.name = name;
  if (name == "ideal") return true;
  // Issue-9 figures: damping 1.5, Coulomb 0.25, rotor 0.01, trunk -15 %,
  // legs +5 %; plus small seeded link errors (3 mm CoM, 5 % mass, 10 %
  // inertia), the A1's 21 rad/s no-load speed with full torque to 10 rad/s,
  // and joint-limit stops.
  if (name == "realistic" || name == "envelope-low" || name == "envelope-high") {
    p.stop_stiffness = 1000.0;
    p.stop_dissipation = 1.0;
    p.damping = 1.5;
    p.coulomb = 0.25;
    p.rotor_inertia = 0.01;
    p.trunk_mass_scale = 0.85;
    p.leg_mass_scale = 1.05;
    p.link_mass_sigma = 0.05;
    p.link_com_sigma = 0.003;
    p.link_inertia_sigma = 0.10;
    p.speed_knee = 10.0;
    p.speed_max = 21.0;
  }
  if (name == "realistic") return true;
  // The envelope's corners: everything at its low / high end at once.
  if (name == "envelope-low") {
    p.damping = 0.0;
    p.coulomb = 0.0;
    p.rotor_inertia = 0.0;
    p.trunk_mass_scale = 0.75;
    return true;
  }
  if (name == "envelope-high") {
    p.damping = 2.5;
    p.coulomb = 0.35;
    p.rotor_inertia = 0.015;
    p.trunk_mass_scale = 1.2;
    p.payload_mass = 3.0;
    p.payload_offset = quadctl::Vec3(0.03, 0.0, 0.0);
    p.latency_ticks = 2;
    return true;
  }
  return false;
}

/// A robot's actuators, relative to the joint with the lowest torque rating
/// ("reduction 1"; every joint of the A1, the Go2's hip and thigh): what the
/// plant needs that a URDF has no tag for. robots.hpp gives the figures.
struct ActuatorFigures {
  double rotor_inertia = 0.01;       ///< kg m^2 reflected at a reduction-1 joint (N^2 I_rotor)
  double gear_ratio = 9.1;           ///< motor gearbox
  std::array<double, 3> reduction{1.0, 1.0, 1.0};  ///< per leg joint, plant.hpp PlantConfig::reduction
  double torque_rating = 33.5;       ///< N m, URDF effort of a reduction-1 joint
  double speed_rating = 21.0;        ///< rad/s, URDF velocity of a reduction-1 joint
};

/// The A1's figures, which the presets are written for.
inline ActuatorFigures a1Actuators() { return ActuatorFigures(); }

/// Scales a preset (A1 figures) to robot `a`: damping and Coulomb with the
/// torque rating, rotor inertia to the robot's reflected rotor inertia
/// (the preset's factor on the A1's 0.01 kept: envelope-high is 1.5x), the
/// torque-speed line with the speed rating. For the A1 itself every factor
/// is exactly 1.
inline void adaptToRobot(PlantConfig& p, const ActuatorFigures& a) {
  const ActuatorFigures ref = a1Actuators();
  const double ft = a.torque_rating / ref.torque_rating;
  const double fs = a.speed_rating / ref.speed_rating;
  p.damping *= ft;
  p.coulomb *= ft;
  p.rotor_inertia *= a.rotor_inertia / ref.rotor_inertia;
  p.gear_ratio = a.gear_ratio;
  p.reduction = a.reduction;
  p.speed_knee *= fs;
  p.speed_max *= fs;
}

/// The plant's rigid bodies: the controller's model with the mass errors of p
/// applied (trunk and leg scales, seeded per-link errors, payload).
template <class ModelT>
ModelT perturbedModel(const ModelT& model, const PlantConfig& p) {
  ModelT m = model;
  std::mt19937 rng(p.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto perturb = [&](quadctl::Inertia& I, double scale) {
    const double ms = scale * std::max(0.5, 1.0 + p.link_mass_sigma * n01(rng));
    const double is = std::max(0.5, 1.0 + p.link_inertia_sigma * n01(rng));
    quadctl::Vec3 dc;
    for (int a = 0; a < 3; ++a) dc[a] = p.link_com_sigma * n01(rng);
    I.m *= ms;
    I.Ic *= ms * is;  // density scaled with the mass, shape error on top
    I.c += dc;
  };
  perturb(m.base_inertia, p.trunk_mass_scale);
  for (int i = 0; i < ModelT::nj; ++i) perturb(m.body_inertia[i], p.leg_mass_scale);
  if (p.payload_mass > 0.0) {
    const quadctl::Inertia payload(p.payload_mass, m.base_inertia.c + p.payload_offset, quadctl::Mat3::Zero());
    m.base_inertia = m.base_inertia + payload;
  }
  return m;
}

}  // namespace quadctl_sim
