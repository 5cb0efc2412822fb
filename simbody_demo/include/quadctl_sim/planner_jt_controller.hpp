#pragma once
// PlannerJtController: quadctl's MotionPlanner with a Jacobian-transpose
// leg mapping instead of the whole-body controller (the MIT-Cheetah-style
// "balance controller").  A second fallback of the harness, and a baseline
// for the WBC:
//   stance leg i:  tau_i = g_i(q) - J_i^T f_i          (f_i: planned force on the body)
//   swing leg i:   tau_i = g_i(q) + J_i^T (Kp (p_ref - p) + Kd (v_ref - v) + m_f a_ref)
// with J_i the 3 x 3 block of foot i's world Jacobian on its own joints and
// g the gravity term of quadctl's RNEA.  Everything goes out as tau_ff with
// Kp = Kd = 0 joint gains, except a small joint damping (kd_joint) in swing.
// Ignores the leg inertia in stance and the coupling through the base.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/jacobians.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/dynamics/rnea.hpp"
#include "quadctl/model/data.hpp"
#include "quadctl/planner/planner.hpp"
#include "quadctl_sim/controller_interface.hpp"

namespace quadctl_sim {

/// Joint angles of a 3-joint leg standing with the foot under the thigh
/// joint, and the trunk height, such that the CoM is at `com_height`.
template <class ModelT>
typename ModelT::JointVector standingPosture(const ModelT& model, double com_height, double& base_height) {
  typename ModelT::JointVector qj = ModelT::JointVector::Zero();
  quadctl::Data<ModelT> d(model);
  const double r = model.foot_radius > 0 ? model.foot_radius : 0.02;
  double h = com_height;  // trunk origin height, iterated
  for (int it = 0; it < 4; ++it) {
    for (int l = 0; l < ModelT::kLegs; ++l) {
      const int i1 = ModelT::jointIndex(l, 1), i2 = ModelT::jointIndex(l, 2);
      const double l1 = model.joint_placement[i2].p.norm(), l2 = model.foot_offset[l].norm();
      const double L = std::clamp(h - r, 0.05, l1 + l2 - 1e-3);
      // Foot under the thigh joint: law of cosines on the thigh-calf triangle.
      const double knee = std::acos(std::clamp((l1 * l1 + l2 * l2 - L * L) / (2 * l1 * l2), -1.0, 1.0));
      const double calf = -(M_PI - knee);
      const double thigh = std::asin(std::clamp(l2 * std::sin(-calf) / L, -1.0, 1.0));
      qj[ModelT::jointIndex(l, 0)] = 0.0;
      qj[i1] = thigh;
      qj[i2] = calf;
    }
    typename ModelT::ConfigVector q = quadctl::neutralConfiguration(model);
    q.template tail<ModelT::nj>() = qj;
    q[2] = 0.0;
    quadctl::forwardKinematics(model, d, q);
    const double zc = quadctl::centerOfMass(model, d).z();  // CoM relative to the trunk origin
    double zf = 0;
    for (int l = 0; l < ModelT::kLegs; ++l) zf += d.foot_pos[l].z() / ModelT::kLegs;
    // Trunk height that puts the feet at r and the CoM at com_height.
    h += com_height - (h + zc);
    base_height = -zf + r;
  }
  return qj;
}

template <class ModelT>
class PlannerJtController : public ControllerBase<ModelT> {
 public:
  static constexpr int L = ModelT::kLegs;
  static constexpr int nj = ModelT::nj;
  using JV = typename ModelT::JointVector;
  using Planner = quadctl::planner::MotionPlanner<L>;

  struct Params {
    quadctl::planner::PlannerParams<L> planner;
    quadctl::Vec3 swing_kp = quadctl::Vec3(500, 500, 500);  ///< N/m
    quadctl::Vec3 swing_kd = quadctl::Vec3(15, 15, 15);     ///< N s/m
    double kd_joint_swing = 0.3;                            ///< N m s/rad
  };

  explicit PlannerJtController(const ModelT& model, const Params& p = Params()) : model_(model), p_(p), data_(model) {
    p_.planner.force.body.mass = model.totalMass();
    p_.planner.force.body.inertia = lumpedInertia(model);
    planner_ = std::make_unique<Planner>(p_.planner);
    double hb = 0;
    q_nom_ = standingPosture(model, p_.planner.body.nominal_height, hb);
    base_height_ = hb;
  }

  std::string name() const override { return "planner + Jacobian transpose (no WBC)"; }
  JV nominalJoints() const override { return q_nom_; }
  double nominalHeight() const override { return base_height_; }
  std::vector<std::string> stageNames() const override { return {"kinematics", "planner", "mapping"}; }
  std::vector<std::string> gaitNames() const override {
    return {"stand", "static-walk", "trot-walk", "trot", "trot-run"};
  }

  void reset(const ControllerInput<ModelT>& in) override {
    measure(in);
    planner_->reset(ms_);
  }

  const ControllerOutput<ModelT>& tick(const ControllerInput<ModelT>& in, const MotionCommand& cmd) override {
    using clk = std::chrono::steady_clock;
    const auto t0 = clk::now();
    measure(in);
    const auto t1 = clk::now();
    const auto& po = planner_->update(ms_, cmd);
    const auto t2 = clk::now();
    auto& o = out_;
    o.cmd.q_des = in.q.template tail<nj>();
    o.cmd.v_des.setZero();
    o.cmd.kp.setZero();
    o.cmd.kd.setZero();
    for (int l = 0; l < L; ++l) {
      const int j0 = ModelT::jointIndex(l, 0);
      const Eigen::Matrix<double, 3, ModelT::kJointsPerLeg> J =
          J_[l].template block<3, ModelT::kJointsPerLeg>(0, 6 + j0);
      Eigen::Matrix<double, ModelT::kJointsPerLeg, 1> tau = g_.template segment<ModelT::kJointsPerLeg>(6 + j0);
      if (po.stance[l]) {
        tau -= J.transpose() * po.force[l];
      } else {
        const quadctl::Vec3 F = p_.swing_kp.cwiseProduct(po.foot_pos[l] - foot_pos_[l]) +
                                p_.swing_kd.cwiseProduct(po.foot_vel[l] - foot_vel_[l]);
        tau += J.transpose() * F;
        o.cmd.kd.template segment<ModelT::kJointsPerLeg>(j0).setConstant(p_.kd_joint_swing);
      }
      o.cmd.tau_ff.template segment<ModelT::kJointsPerLeg>(j0) = tau;
      o.stance_ref[l] = po.stance[l];
      o.phase[l] = po.phase[l];
      o.foot_ref[l] = po.foot_pos[l];
      o.force_ref[l] = po.force[l];
    }
    o.has_reference = true;
    o.com_ref = po.com_pos;
    o.com_vel_ref = po.com_vel;
    o.R_ref = po.R;
    o.omega_ref = po.omega;
    o.gait = static_cast<int>(po.gait);
    o.qp_failed = po.status.force_fallback;
    o.safe_mode = false;
    const auto t3 = clk::now();
    o.stage_time[0] = std::chrono::duration<double>(t1 - t0).count();
    o.stage_time[1] = std::chrono::duration<double>(t2 - t1).count();
    o.stage_time[2] = std::chrono::duration<double>(t3 - t2).count();
    o.total_time = std::chrono::duration<double>(t3 - t0).count();
    return o;
  }

  /// Inertia of the whole robot at the nominal posture about its CoM, base frame.
  static quadctl::Mat3 lumpedInertia(const ModelT& model) {
    double hb = 0;
    typename ModelT::ConfigVector q = quadctl::neutralConfiguration(model);
    q.template tail<nj>() = standingPosture(model, 0.30, hb);
    quadctl::Data<ModelT> d(model);
    quadctl::forwardKinematics(model, d, q);
    const quadctl::Vec3 c = quadctl::centerOfMass(model, d);
    auto add = [&](const quadctl::Inertia& I, const quadctl::SE3& X, quadctl::Mat3& S) {
      const quadctl::Vec3 r = X.act(I.c) - c;
      S += X.R * I.Ic * X.R.transpose() + I.m * (r.squaredNorm() * quadctl::Mat3::Identity() - r * r.transpose());
    };
    quadctl::Mat3 S = quadctl::Mat3::Zero();
    add(model.base_inertia, d.oMb, S);
    for (int i = 0; i < nj; ++i) add(model.body_inertia[i], d.oMi[i], S);
    return S;
  }

 private:
  void measure(const ControllerInput<ModelT>& in) {
    quadctl::forwardKinematics(model_, data_, in.q, in.v);
    quadctl::computeFootJacobians(model_, data_);
    quadctl::centerOfMassVelocity(model_, data_);
    ms_.com_pos = data_.com;
    ms_.com_vel = data_.com_vel;
    ms_.R = data_.oMb.R;
    ms_.omega = in.v.template segment<3>(3);
    for (int l = 0; l < L; ++l) {
      ms_.foot_pos[l] = data_.foot_pos[l];
      foot_pos_[l] = data_.foot_pos[l];
      foot_vel_[l] = data_.foot_vel[l];
      J_[l] = data_.J_foot[l];
    }
    g_ = quadctl::gravityTerm(model_, data_, in.q);  // runs FK(q) again; J, foot states copied above
  }

  ModelT model_;
  Params p_;
  quadctl::Data<ModelT> data_;
  std::unique_ptr<Planner> planner_;
  quadctl::planner::MeasuredState<L> ms_;
  std::array<quadctl::Vec3, L> foot_pos_{}, foot_vel_{};
  std::array<typename ModelT::Jacobian3, L> J_{};
  typename ModelT::TangentVector g_;
  JV q_nom_;
  double base_height_ = 0.3;
  ControllerOutput<ModelT> out_;
};

}  // namespace quadctl_sim
