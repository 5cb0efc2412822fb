#pragma once
// RobotProfile: what quadctl_sim needs about a robot besides its URDF, for
// `--robot {a1,go2}`. Data only: everything the controller uses comes from
// the Model (makeControllerConfig); these are the simulator's collision
// shapes for the fall check (the loader reads only the feet) and the motor
// figures a URDF has no tag for (rotor inertia, gearbox).
//
// The actuator figures relative to the model (torque and speed rating of
// the weakest leg joint, each joint's further reduction) are derived from
// the Model's effort and velocity limits by actuatorsFor(); the profile adds
// only the reflected rotor inertia and the gear ratio:
//   * A1: 0.01 kg m^2 (rotor ~1.2e-4 kg m^2 x 9.1^2), 9.1:1 (as before).
//   * Go2: hip and thigh motors are Unitree's GO-M8010-6 (23.7 N m, 30.1 rad/s
//     in the URDF), 6.33:1 planetary gearbox; rotor inertia about its axis
//     1.11842e-4 kg m^2, Unitree's `*_rotor` links in go2_description.urdf,
//     so 1.11842e-4 x 6.33^2 = 4.48e-3 kg m^2 at the hip and thigh. The calf
//     is the same motor through a further 45.43 / 23.7 = 1.917 reduction
//     (the URDF's efforts; its velocities 30.1 / 15.70 agree), so 1.65e-2
//     kg m^2 there. (The rotor links' mass and non-spinning inertia are
//     already merged into the model's bodies; counting I_rotor once more is
//     2.5 % of the hip's reflected figure.)
#include <algorithm>
#include <array>
#include <string>

#include "quadctl_sim/plant.hpp"
#include "quadctl_sim/simulation.hpp"

namespace quadctl_sim {

struct RobotProfile {
  std::string name;
  std::string urdf;                    ///< relative to QUADCTL_MODEL_DIR
  FallGeometry fall;                   ///< collision shapes of the fall check
  double rotor_inertia = 0.01;         ///< kg m^2 reflected at a reduction-1 joint
  double gear_ratio = 9.1;             ///< motor gearbox
};

/// Returns false for an unknown name.
inline bool robotProfile(const std::string& name, RobotProfile& r) {
  r = RobotProfile();
  r.name = name;
  if (name == "a1") {
    r.urdf = "a1/a1.urdf";
    return true;  // FallGeometry's defaults are the A1's URDF collision shapes
  }
  if (name == "go2") {
    r.urdf = "go2/go2.urdf";
    // go2_description.urdf: trunk box 0.3762 x 0.0935 x 0.114; hip cylinder
    // radius 0.046, thigh box 0.0245 x 0.034 (half 0.017), calf cylinder
    // radius 0.012 (the upper calf's).
    r.fall.trunk_half_extents = quadctl::Vec3(0.1881, 0.04675, 0.057);
    r.fall.link_radius = {0.046, 0.017, 0.012};
    r.rotor_inertia = 1.11842e-4 * 6.33 * 6.33;
    r.gear_ratio = 6.33;
    return true;
  }
  return false;
}

/// The robot's ActuatorFigures: rotor and gearbox from the profile, the
/// rest from the model's limits (leg 0; the legs are alike).
template <class ModelT>
ActuatorFigures actuatorsFor(const RobotProfile& r, const ModelT& model) {
  static_assert(ModelT::kJointsPerLeg == 3, "PlantConfig::reduction has three leg joints");
  ActuatorFigures a;
  a.rotor_inertia = r.rotor_inertia;
  a.gear_ratio = r.gear_ratio;
  int weakest = 0;
  for (int k = 1; k < 3; ++k)
    if (model.tau_max[k] < model.tau_max[weakest]) weakest = k;
  a.torque_rating = model.tau_max[weakest];
  a.speed_rating = model.v_max[weakest];
  for (int k = 0; k < 3; ++k) a.reduction[static_cast<size_t>(k)] = model.tau_max[k] / a.torque_rating;
  return a;
}

}  // namespace quadctl_sim
