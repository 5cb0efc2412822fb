#pragma once
// Online identification of each joint's drive: viscous damping D, Coulomb
// friction Fc and the error dI of the model's reflected rotor inertia
// (Model::armature), from the swing legs (not in the paper; issue 9).
//
// A URDF rarely knows a gearbox's friction, and it changes with temperature
// and wear; unknown damping of 1.5 N m s/rad costs a swinging A1 calf 15 N m
// at 10 rad/s. A swing leg's joint rows of the equations of motion carry no
// contact force (a foot's contact Jacobian has no columns of another leg),
//   (M_j + dI_j e_j') v_dot + h_j = tau_j - (D_j qd_j + Fc_j tanh(qd_j / v_c)),
// with M the model's mass matrix (its armature on the diagonal), so over one
// tick, with tau_j the torque the motor applied, the midpoint M and h and
// v_dot = (v_k - v_{k-1}) / dt,
//   y_j = tau_j - (M_j v_dot + h_j) = [qd_j, tanh(qd_j / v_c), vdot_j] . [D_j; Fc_j; dI_j]
// is a linear regression: recursive least squares with forgetting, one 3x3
// covariance per joint, started at the model's <dynamics> values and dI = 0.
// dI is identified because a wrong armature is otherwise absorbed by the
// friction terms: with the model's 0.01 kg m^2 on a plant without rotors
// the 2-term fit settled at Fc ~ 1 N m against 0, and fed that forward.
// Samples are taken only from legs in planned swing with no measured contact
// for `settle_ticks` (impacts and scuffs are not friction) and where the
// joint moves; innovations are clipped (robust to the few that remain);
// estimates are kept within [0, max] (dI within [-armature, max]). Stance
// legs keep the last swing estimate: the same gearbox.
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

namespace quadctl::estimation {

/// Settings of JointFrictionEstimator (units per field).
struct JointFrictionEstimatorConfig {
  bool enabled = true;  ///< false: update() does nothing, the estimates stay at their last values
  double forgetting = 0.999;        ///< RLS forgetting factor per sample (memory ~ 1 / (1 - f) samples)
  double min_speed = 0.3;           ///< rad/s, slower samples are not used
  double coulomb_velocity = 0.05;   ///< v_c, rad/s (as JointGainConfig::coulomb_velocity)
  double max_damping = 5.0;         ///< N m s/rad, estimate limit
  double max_coulomb = 1.5;         ///< N m, estimate limit
  double prior_std_damping = 1.0;   ///< N m s/rad, confidence in the model's D at start
  double prior_std_coulomb = 0.3;   ///< N m, confidence in the model's Fc at start
  double residual_std = 0.3;        ///< N m, expected torque noise (scales the covariance)
  /// Innovations are clipped to +- outlier_clip * residual_std (Huber-type
  /// robust RLS; <= 0: no clipping): a guard against the few ticks of a
  /// scuffing foot or a saturated driver. Alone it did not remove the
  /// armature bias (Fc still ~1 N m on the ideal plant): dI did.
  double outlier_clip = 3.0;
  bool identify_armature = true;    ///< fit dI (else it stays 0 and the fit is the 2-term one)
  double prior_std_armature = 0.005;  ///< kg m^2, confidence in the model's armature at start
  double max_armature_error = 0.03;   ///< kg m^2, dI limit (and dI >= -armature: no negative inertia)
  int settle_ticks = 15;            ///< swing ticks after lift-off or contact before sampling
};

/// Per-joint viscous damping D (N m s/rad), Coulomb friction Fc (N m) and
/// armature error dI (kg m^2) by recursive least squares on the swing legs'
/// joint rows (file comment). Heap-free.
template <class ModelT>
class JointFrictionEstimator {
 public:
  ///@{
  static constexpr int Nj = ModelT::nj, Nv = ModelT::nv, Legs = ModelT::kLegs, J = ModelT::kJointsPerLeg;  ///< joints, velocity dimension, legs, joints per leg
  ///@}
  using JointVector = typename ModelT::JointVector;  ///< per joint
  using TangentVector = typename ModelT::TangentVector;  ///< layout of v (world-frame base block)
  using MassMatrix = typename ModelT::MassMatrix;  ///< M on v

  /// Start from the model's values (the prior) with its confidence;
  /// armature: the model's (the lower bound of dI is -armature).
  void reset(const JointFrictionEstimatorConfig& c, const JointVector& damping, const JointVector& coulomb,
             const JointVector& armature = JointVector::Zero()) {
    damping_ = damping;
    coulomb_ = coulomb;
    armature_error_.setZero();
    armature_ = armature.cwiseMax(0.0);
    const double s = c.residual_std * c.residual_std;
    for (auto& P : P_) {
      P.setZero();
      P(0, 0) = c.prior_std_damping * c.prior_std_damping / s;
      P(1, 1) = c.prior_std_coulomb * c.prior_std_coulomb / s;
      P(2, 2) = c.identify_armature ? c.prior_std_armature * c.prior_std_armature / s : 0.0;
    }
    samples_.fill(0);
    have_prev_ = false;
    started_ = true;
  }
  bool started() const { return started_; }  ///< reset() has been called (before it, update() does nothing)

  /// One tick. M, h: the mass matrix and nonlinear effects at the current
  /// state; v the current velocity; tau_applied the mean joint torque the
  /// motors applied over the last tick (e.g. the mean of the last command's
  /// PD law at both ends of it); sampling[l]: leg l was eligible over the last
  /// tick (planned swing, no measured contact). Joints of leg l are
  /// l*J .. l*J+J-1.
  void update(const JointFrictionEstimatorConfig& c, const MassMatrix& M, const TangentVector& h,
              const TangentVector& v, const JointVector& tau_applied, const std::array<bool, Legs>& sampling, double dt) {
    constexpr int nb = Nv - Nj;  // the floating base's coordinates
    if (!c.enabled || !started_) return;
    if (!M.allFinite() || !h.allFinite() || !v.allFinite() || !tau_applied.allFinite() || !(dt > 0.0)) {
      have_prev_ = false;
      return;
    }
    for (int l = 0; l < Legs; ++l) swing_ticks_[l] = sampling[l] ? swing_ticks_[l] + 1 : 0;
    if (have_prev_) {
      const TangentVector vdot = (v - v_prev_) / dt;
      for (int l = 0; l < Legs; ++l) {
        if (swing_ticks_[l] <= c.settle_ticks) continue;
        for (int k = 0; k < J; ++k) {
          const int j = l * J + k, row = nb + j;
          const double qd = 0.5 * (v[row] + v_prev_[row]);
          if (std::abs(qd) < c.min_speed) continue;
          // Midpoint rigid-body torque of the joint row.
          const double rb = 0.5 * (M.row(row).dot(vdot) + M_prev_.row(j).dot(vdot)) + 0.5 * (h[row] + h_prev_[j]);
          const double y = tau_applied[j] - rb;
          fit(c, j, qd, vdot[row], y);
        }
      }
    }
    for (int j = 0; j < Nj; ++j) {
      M_prev_.row(j) = M.row(nb + j);
      h_prev_[j] = h[nb + j];
    }
    v_prev_ = v;
    have_prev_ = true;
  }

  /// Forget the previous sample (after a fault or a gap in the state).
  void interrupt() { have_prev_ = false; swing_ticks_.fill(0); }

  const JointVector& damping() const { return damping_; }  ///< N m s/rad, current estimate of D per joint
  const JointVector& coulomb() const { return coulomb_; }  ///< N m, current estimate of Fc per joint
  /// kg m^2, current estimate of dI per joint: the plant's reflected rotor
  /// inertia minus the model's (feed dI * qdd forward).
  const JointVector& armatureError() const { return armature_error_; }
  /// Samples used per joint since reset.
  int samples(int j) const { return samples_[static_cast<size_t>(j)]; }

 private:
  void fit(const JointFrictionEstimatorConfig& c, int j, double qd, double qdd, double y) {
    const Eigen::Vector3d phi(qd, std::tanh(qd / c.coulomb_velocity), c.identify_armature ? qdd : 0.0);
    Eigen::Matrix3d& P = P_[static_cast<size_t>(j)];
    Eigen::Vector3d theta(damping_[j], coulomb_[j], armature_error_[j]);
    const Eigen::Vector3d Pphi = P * phi;
    const double denom = c.forgetting + phi.dot(Pphi);
    const Eigen::Vector3d K = Pphi / denom;
    double e = y - phi.dot(theta);
    if (c.outlier_clip > 0.0) {
      const double lim = c.outlier_clip * c.residual_std;
      e = std::clamp(e, -lim, lim);
    }
    theta.noalias() += K * e;
    P.noalias() -= K * Pphi.transpose();
    P /= c.forgetting;
    P = 0.5 * (P + P.transpose()).eval();
    // Keep the covariance bounded when excitation is poor (forgetting blows it up).
    const double cap = 10.0 * std::max(P_cap(c), 1e-12);
    if (P.trace() > cap) P *= cap / P.trace();
    damping_[j] = std::clamp(theta[0], 0.0, c.max_damping);
    coulomb_[j] = std::clamp(theta[1], 0.0, c.max_coulomb);
    armature_error_[j] = c.identify_armature ? std::clamp(theta[2], -armature_[j], c.max_armature_error) : 0.0;
    ++samples_[static_cast<size_t>(j)];
  }
  static double P_cap(const JointFrictionEstimatorConfig& c) {
    const double s = c.residual_std * c.residual_std;
    const double sa = c.identify_armature ? c.prior_std_armature * c.prior_std_armature : 0.0;
    return (c.prior_std_damping * c.prior_std_damping + c.prior_std_coulomb * c.prior_std_coulomb + sa) / s;
  }

  JointVector damping_ = JointVector::Zero();
  JointVector coulomb_ = JointVector::Zero();
  JointVector armature_error_ = JointVector::Zero();
  JointVector armature_ = JointVector::Zero();  // the model's, the lower bound of -dI
  std::array<Eigen::Matrix3d, Nj> P_{};
  std::array<int, Nj> samples_{};
  std::array<int, Legs> swing_ticks_{};
  Eigen::Matrix<double, Nj, Nv> M_prev_ = Eigen::Matrix<double, Nj, Nv>::Zero();  // joint rows of the last M
  JointVector h_prev_ = JointVector::Zero();
  TangentVector v_prev_ = TangentVector::Zero();
  bool have_prev_ = false;
  bool started_ = false;
};

}  // namespace quadctl::estimation
