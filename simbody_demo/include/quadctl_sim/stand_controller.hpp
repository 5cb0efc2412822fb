#pragma once
// StandController: the fallback / test controller of the harness.
// Joint PD to a nominal standing posture plus gravity compensation: the
// weight (the base rows of g(q)) is distributed over the feet in contact
// by the minimum-norm contact forces f with sum_l J_l,base^T f_l = g_base,
// and the joints get tau_ff = g_joints - sum_l J_l,joints^T f_l, i.e. the
// torques of static equilibrium on those feet.  It only stands; it ignores
// the velocity command.  Uses quadctl's own dynamics (gravityTerm,
// computeFootJacobians), so it also exercises them against Simbody.
#include <Eigen/Dense>
#include <chrono>
#include <string>

#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/dynamics/rnea.hpp"
#include "quadctl/model/data.hpp"
#include "quadctl_sim/controller_interface.hpp"

namespace quadctl_sim {

template <class ModelT>
class StandController : public ControllerBase<ModelT> {
 public:
  static constexpr int L = ModelT::kLegs;
  static constexpr int nj = ModelT::nj;
  using JV = typename ModelT::JointVector;

  struct Params {
    double kp = 40.0;      ///< N m/rad
    double kd = 1.5;       ///< N m s/rad
    double hip = 0.0, thigh = 0.8, calf = -1.6;  ///< rad, nominal posture (3-joint legs)
    bool gravity_compensation = true;
    double stand_up_time = 0.0;  ///< s to interpolate from the initial joints to the posture
    std::string label = "stand (joint PD + gravity compensation)";
  };
  /// Zero torque: the robot collapses (used to test the fall detection).
  static Params limp() {
    Params p;
    p.kp = p.kd = 0.0;
    p.gravity_compensation = false;
    p.label = "limp (zero torque)";
    return p;
  }

  explicit StandController(const ModelT& model, const Params& p = Params()) : model_(model), p_(p), data_(model) {
    q_nom_.setZero();
    for (int l = 0; l < L; ++l) {
      const double sgn = 1.0;
      if (ModelT::kJointsPerLeg == 3) {
        q_nom_[ModelT::jointIndex(l, 0)] = sgn * p_.hip;
        q_nom_[ModelT::jointIndex(l, 1)] = p_.thigh;
        q_nom_[ModelT::jointIndex(l, 2)] = p_.calf;
      }
    }
  }

  std::string name() const override { return p_.label; }
  JV nominalJoints() const override { return q_nom_; }
  double nominalHeight() const override { return 0.30; }
  std::vector<std::string> stageNames() const override { return {"gravity_comp"}; }

  void reset(const ControllerInput<ModelT>& in) override {
    q_start_ = in.q.template tail<nj>();
    t0_ = in.t;
  }

  const ControllerOutput<ModelT>& tick(const ControllerInput<ModelT>& in, const MotionCommand&) override {
    const auto t_start = std::chrono::steady_clock::now();
    auto& o = out_;
    double a = p_.stand_up_time > 0 ? std::clamp((in.t - t0_) / p_.stand_up_time, 0.0, 1.0) : 1.0;
    a = a * a * (3 - 2 * a);
    o.cmd.q_des = (1 - a) * q_start_ + a * q_nom_;
    o.cmd.v_des.setZero();
    o.cmd.kp.setConstant(p_.kp);
    o.cmd.kd.setConstant(p_.kd);
    o.cmd.tau_ff.setZero();
    o.has_reference = false;
    o.gait = 0;
    for (int l = 0; l < L; ++l) {
      o.stance_ref[l] = true;
      o.force_ref[l].setZero();
    }
    if (p_.gravity_compensation) {
      const auto& g = quadctl::gravityTerm(model_, data_, in.q);
      quadctl::forwardKinematics(model_, data_, in.q);
      quadctl::computeFootJacobians(model_, data_);
      int nc = 0;
      for (int l = 0; l < L; ++l) nc += in.contact[l] ? 1 : 0;
      const bool use_all = nc == 0;  // e.g. at the very first tick: assume all feet down
      Eigen::Matrix<double, 6, 3 * L> A = Eigen::Matrix<double, 6, 3 * L>::Zero();
      for (int l = 0; l < L; ++l)
        if (use_all || in.contact[l]) A.template block<6, 3>(0, 3 * l) = data_.J_foot[l].template leftCols<6>().transpose();
      const Eigen::Matrix<double, 6, 6> AAt = A * A.transpose() + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::Matrix<double, 3 * L, 1> f = A.transpose() * AAt.ldlt().solve(g.template head<6>());
      JV tau = g.template tail<nj>();
      for (int l = 0; l < L; ++l) {
        const quadctl::Vec3 fl = f.template segment<3>(3 * l);
        tau -= data_.J_foot[l].template rightCols<nj>().transpose() * fl;
        o.force_ref[l] = fl;
      }
      o.cmd.tau_ff = tau;
    }
    o.stage_time[0] = o.total_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return o;
  }

 private:
  ModelT model_;
  Params p_;
  quadctl::Data<ModelT> data_;
  JV q_nom_, q_start_ = JV::Zero();
  double t0_ = 0.0;
  ControllerOutput<ModelT> out_;
};

}  // namespace quadctl_sim
