#pragma once
// Centroidal momentum h_G = [P; L_G]: the whole robot's linear momentum and
// its angular momentum about the centre of mass, world frame, as the sum of
// every body's spatial momentum I_i v_i. Its rate is the net external wrench
// (Newton-Euler for the multibody: internal joint torques cancel),
//   dP/dt = sum_i f_i + m g,   dL_G/dt = sum_i (p_i - c) x f_i,
// which makes it the state of the base-wrench disturbance observer
// (control/disturbance_observer.hpp). The rotors' own spin (Model::armature)
// is not included: it is a reflected inertia on the joint, not a body.
#include "quadctl/dynamics/center_of_mass.hpp"

namespace quadctl {

/// [P; L_G], world. Needs forwardKinematics(q, v) and centerOfMass (data.com).
template <class ModelT>
Eigen::Matrix<double, 6, 1> centroidalMomentum(const ModelT& model, const Data<ModelT>& data) {
  Force h = actForce(data.oMb, model.base_inertia * data.v_base);  // about the world origin
  for (int i = 0; i < ModelT::nj; ++i) h += actForce(data.oMi[i], model.body_inertia[i] * data.v[i]);
  Eigen::Matrix<double, 6, 1> out;
  out << h.f, h.n - data.com.cross(h.f);
  return out;
}

}  // namespace quadctl
