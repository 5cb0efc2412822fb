#pragma once
// Contact-force optimisation on the single rigid body (paper Sect. 2.4,
// eqs. 17-28).
//
// Frame: WORLD for everything -- PD errors, the rows of M (eq. 24) and the
// forces. The rotational rows use the full world inertia I_W = R I_B R^T
// (eq. 21 with the full R rather than Rz(yaw), exact for any tilt) and keep
// the gyroscopic term that eq. 20 drops (it only shifts the target):
//   [pdd; wd] = M f + gbar,  M = [ I/m ... ; I_W^-1 [r_i]x ... ],  r_i = p_i - p_com.
// Diagonal gains and weights are given on (x, y, z, roll, pitch, yaw) of the
// HEADING frame (yaw of the measured base) and applied as Rz K Rz^T, so that
// "roll" is about the walking direction whatever the yaw.
// Orientation error: e_R = Log(R_des R^T) (world), never Euler differences.
//
// QP (eq. 28), variables = forces of stance feet only (swing feet eliminated,
// their force is exactly 0):
//   min 1/2 |M f + gbar - a_des|^2_Q + 1/2 |f|^2_R
//   s.t. |f_x| <= mu f_z, |f_y| <= mu f_z (pyramid, eq. 26; flat ground, normal z)
//        f_min <= f_z <= f_max
// The tracking is a cost, so a request outside the limits (pull-up, huge
// lateral acceleration) still has a solution: the best force inside the
// pyramid; `limits_active` reports it. If the solver nevertheless fails
// (non-Optimal, e.g. non-finite inputs or iteration cap), a fallback keeps
// the output valid: the last good forces (if younger than fallback_max_age)
// on the legs still in stance, scaled to the same total normal force (new
// stance legs get f_min); otherwise m g spread evenly over the stance feet.
// Every returned force is projected into the pyramid and bounds.
#include <algorithm>
#include <array>
#include <cmath>

#include "quadctl/planner/body_reference.hpp"
#include "quadctl/planner/state.hpp"
#include "quadctl/qp/qp.hpp"
#include "quadctl/spatial/friction_pyramid.hpp"

namespace quadctl::planner {

using Vec6 = Eigen::Matrix<double, 6, 1>;  ///< 6-vector: linear over angular parts (see each use), world unless noted

/// Single-rigid-body mass properties: mass (kg) and inertia about the CoM in
/// the body frame (kg m^2).
struct SrbInertia {
  double mass = 13.68;  ///< kg
  Mat3 inertia = Vec3(0.17, 0.57, 0.64).asDiagonal();  ///< kg m^2, about the CoM, body frame
  /// The paper's Table 1 (A1). The Controller passes the model's total mass
  /// and, by default, its composite inertia about the CoM at the nominal
  /// stance instead (ControllerConfig::srb_inertia).
  static SrbInertia table1() { return SrbInertia(); }
};

/// PD gains of eq. 27 on (x, y, z, roll, pitch, yaw) of the heading frame,
/// in acceleration units (1/s^2, 1/s).
struct PdGains {
  Vec6 kp = Vec6::Zero();  ///< 1/s^2, on (x, y, z, roll, pitch, yaw) of the heading frame
  Vec6 kd = Vec6::Zero();  ///< 1/s, same axes

  /// The paper's Table 2. There the WBC's own CoM and orientation tasks
  /// (eq. 46) close the loop and these forces are only a regularisation
  /// target; alone they are weak: roll/pitch Kd = 0.05 1/s is zeta ~ 0.006,
  /// z (420, 10) is zeta 0.24, x/y Kp = 1 is nearly velocity-only. On the
  /// exact SRB loop they still balance, but with a 10 ms force lag, +-10 %
  /// leg force gain errors and +10 % mass / +30 % inertia (tests/planner
  /// rig), walking at 0.5 m/s tilts the body 0.47 rad (tuned: 0.008), and
  /// 6 s after a 0.6 m/s lateral kick while trotting it is still 0.13 m off
  /// (tuned: 0.002 m).
  static PdGains table2() {
    PdGains g;
    g.kp << 1, 1, 420, 20, 10, 1;
    g.kd << 30, 30, 10, 0.05, 0.05, 15;
    return g;
  }
  /// Defaults, tuned on that closed-loop rig: every axis near critical
  /// damping. x/y Kp 30, Kd 25 (Kd 12, zeta 1.1, until issue 9: with the
  /// contact forces weighted up in the WBC, Kd 12 let the A1 fall in the
  /// turn scenario in Simbody; Kd 25 passes it); z Kp 400, Kd 40 (zeta 1, the
  /// Table 2 stiffness); roll/pitch Kp 300, Kd 35 (zeta 1; the body inertia
  /// is small, so stiff attitude costs little force); yaw Kp 100, Kd 20.
  static PdGains tuned() {
    PdGains g;
    g.kp << 30, 30, 400, 300, 300, 100;
    g.kd << 25, 25, 40, 35, 35, 20;
    return g;
  }
};

/// Where ContactForceResult::force came from.
enum class ForceSource {
  Qp,                ///< the QP solution
  NoContact,         ///< no stance foot (flight): all forces zero, QP not run
  FallbackLastGood,  ///< QP failed: last good forces on the current stance set
  FallbackStatic,    ///< QP failed, no usable last good: m g shared by the stance feet
};

/// Name of a force source for logs.
inline const char* forceSourceName(ForceSource s) {
  switch (s) {
    case ForceSource::Qp: return "qp";
    case ForceSource::NoContact: return "no-contact";
    case ForceSource::FallbackLastGood: return "fallback-last-good";
    case ForceSource::FallbackStatic: return "fallback-static";
  }
  return "unknown";
}

/// Settings of the single-rigid-body force QP, eqs. 17-28 (units per field).
struct ContactForceParams {
  SrbInertia body = SrbInertia::table1();  ///< the body's mass and inertia (Controller: from the model)
  PdGains gains = PdGains::tuned();  ///< eq. 27 PD gains, heading frame
  /// Q of eq. 28 on (x, y, z, roll, pitch, yaw) accelerations, heading
  /// frame: height and attitude first, then horizontal and yaw.
  Vec6 Q = (Vec6() << 1.0, 1.0, 5.0, 5.0, 5.0, 1.0).finished();
  /// R of eq. 28 (per force component, 1/N^2 against Q's (m/s^2)^-2): small
  /// enough to cost < 0.1 % of m g in tracking, large enough to fix the
  /// internal forces the wrench leaves free and keep H well conditioned.
  double R = 1e-5;
  double mu = 0.6;      ///< friction coefficient of the pyramid
  double f_min = 2.0;   ///< N, stance normal force lower bound (keeps contacts loaded)
  double f_max = 150.0; ///< N, per foot
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< m/s^2, world
  double fallback_max_age = 0.1;  ///< s, last good forces older than this are not reused
};

/// The force QP's answer for one tick.
template <int Legs>
struct ContactForceResult {
  std::array<Vec3, Legs> force{};  ///< world, force ON the body AT foot i; zero for swing feet
  ForceSource source = ForceSource::NoContact;  ///< where force came from
  qp::Status qp_status = qp::Status::Optimal;  ///< of the last solve (meaningless for NoContact)
  int qp_iterations = 0;  ///< active-set changes of the last solve
  bool limits_active = false;  ///< a pyramid or normal-force bound is active (request not fully met)
  double projection = 0.0;     ///< N, largest change the final projection made to the QP forces (round-off)
  Vec6 acc_des = Vec6::Zero();       ///< eq. 27 target [pdd; wdot], world
  Vec6 acc_achieved = Vec6::Zero();  ///< M f + gbar with the returned forces (gravity only in flight)
  /// The forces are a fallback (the QP failed this tick).
  bool fallback() const { return source == ForceSource::FallbackLastGood || source == ForceSource::FallbackStatic; }
};

/// The contact-force QP on the single rigid body (eqs. 17-28; file comment),
/// with a friction pyramid and fallbacks; heap-free.
template <int Legs>
class ContactForcePlanner {
 public:
  static constexpr int kN = 3 * Legs;  ///< QP variables: a 3-D force per foot
  static constexpr int kMIn = FrictionPyramid::kRows * Legs;  ///< QP inequality rows: the pyramid and normal-force rows per foot
  // No equality rows (resized to 0), but MEqMax = 2: a 0 bound trips an Eigen
  // assert (zero-size storage) and 1 is rejected for column-major 1 x N storage.
  using QpSolver = qp::Solver<kN, 2, kMIn>;  ///< the dense QP solver
  using Problem = qp::Problem<kN, 2, kMIn>;  ///< the QP
  using QpResult = qp::Result<kN, 2, kMIn>;  ///< the QP's solution and info
  using Result = ContactForceResult<Legs>;  ///< what compute() returns

  explicit ContactForcePlanner(const ContactForceParams& p = ContactForceParams()) : p_(p) {}  ///< With the given settings; no fallback memory.

  /// Eq. 27: feed-forward + PD, [CoM acceleration; angular acceleration], world.
  Vec6 desiredAcceleration(const MeasuredState<Legs>& m, const BodyReferenceState& d) const {
    const Mat3 Rh = rotZ(yawOf(m.R));
    const Vec3 ep = Rh.transpose() * (d.pos - m.com_pos);
    const Vec3 ev = Rh.transpose() * (d.vel - m.com_vel);
    const Vec3 eR = Rh.transpose() * logSO3(d.R * m.R.transpose());
    const Vec3 ew = Rh.transpose() * (d.omega - m.omega);
    const auto& kp = p_.gains.kp;
    const auto& kd = p_.gains.kd;
    Vec6 a;
    a.head<3>() = d.acc + Rh * (kp.head<3>().cwiseProduct(ep) + kd.head<3>().cwiseProduct(ev));
    a.tail<3>() = d.omega_dot + Rh * (kp.tail<3>().cwiseProduct(eR) + kd.tail<3>().cwiseProduct(ew));
    return a;
  }

  /// Forces for this tick. `stance[i]`: foot i is in contact; moment arms
  /// from m.foot_pos; dt (s) ages the fallback memory.
  const Result& compute(const MeasuredState<Legs>& m, const BodyReferenceState& d, const std::array<bool, Legs>& stance,
                        double dt);

  /// The pyramid and normal-force bounds of the parameters (eq. 26).
  FrictionPyramid pyramid() const { return FrictionPyramid{p_.mu, p_.f_min, p_.f_max}; }
  /// Project f into the pyramid and the normal-force bounds.
  Vec3 clip(const Vec3& f) const { return pyramid().clip(f); }

  const Result& result() const { return res_; }  ///< the last compute()'s result
  const ContactForceParams& params() const { return p_; }  ///< settings
  ContactForceParams& params() { return p_; }  ///< settings; changes apply at the next compute()
  QpSolver& solver() { return solver_; }  ///< the QP solver (its settings)
  /// Forget the fallback memory and the warm start.
  void reset() {
    have_last_ = false;
    age_ = 0.0;
    solver_.resetWarmStart();
  }

 private:
  // Rows of eq. 24 for the stance feet, rotated into the heading frame so the
  // diagonal Q applies on heading axes; H = A^T Q A + R I, g = -A^T Q b.
  void buildProblem(const MeasuredState<Legs>& m, const Vec6& a_des, int ns) {
    const int n = 3 * ns;
    prob_.resize(n, 0, FrictionPyramid::kRows * ns);
    const Mat3 Rh = rotZ(yawOf(m.R));
    const Mat3 IwInv = m.R * p_.body.inertia.inverse() * m.R.transpose();
    const Mat3 Iw = m.R * p_.body.inertia * m.R.transpose();
    const double im = 1.0 / p_.body.mass;
    // Target b = a_des - gbar (+ gyroscopic term, see the header).
    Vec6 b;
    // A known disturbance d (MeasuredState::disturbance) does part of the work:
    // the feet provide M a_des - m g - d.
    b.head<3>() = Rh.transpose() * (a_des.head<3>() - p_.gravity - im * m.disturbance.template head<3>());
    b.tail<3>() = Rh.transpose() * (a_des.tail<3>() + IwInv * (m.omega.cross(Iw * m.omega) - m.disturbance.template tail<3>()));
    Eigen::Matrix<double, 6, kN> A = Eigen::Matrix<double, 6, kN>::Zero();
    const Mat3 ang = Rh.transpose() * IwInv;
    const Mat3 lin = im * Rh.transpose();
    for (int j = 0; j < ns; ++j) {
      const Vec3 r = m.foot_pos[idx_[j]] - m.com_pos;
      A.template block<3, 3>(0, 3 * j) = lin;
      A.template block<3, 3>(3, 3 * j) = ang * skew(r);
    }
    // With B = Q^1/2 A, H = B^T B is exactly symmetric in floating point.
    const Vec6 sq = p_.Q.cwiseSqrt();
    const Eigen::Matrix<double, 6, kN> B = sq.asDiagonal() * A;
    prob_.H.noalias() = B.leftCols(n).transpose().lazyProduct(B.leftCols(n));  // small: no GEMM blocking
    prob_.H.diagonal().array() += p_.R;
    prob_.g.noalias() = -(B.leftCols(n).transpose() * sq.cwiseProduct(b));
    const FrictionPyramid py = pyramid();
    for (int j = 0; j < ns; ++j) py.writeRows(prob_.C, prob_.l, prob_.u, FrictionPyramid::kRows * j, 3 * j);
  }

  void fallback(const std::array<bool, Legs>& stance, int ns) {
    Result& out = res_;
    bool shared = false;
    double fz_last = 0.0, fz_kept = 0.0;
    if (have_last_ && age_ <= p_.fallback_max_age) {
      for (int i = 0; i < Legs; ++i) {
        if (!last_stance_[i]) continue;
        fz_last += last_good_[i].z();
        if (stance[i]) {
          fz_kept += last_good_[i].z();
          shared = true;
        }
      }
    }
    if (shared && fz_kept > 0.0) {
      const double s = fz_last / fz_kept;
      for (int i = 0; i < Legs; ++i) {
        if (!stance[i]) continue;
        out.force[i] = last_stance_[i] ? Vec3(s * last_good_[i]) : Vec3(0.0, 0.0, p_.f_min);
      }
      out.source = ForceSource::FallbackLastGood;
    } else {
      const double fz = p_.body.mass * -p_.gravity.z() / ns;
      for (int i = 0; i < Legs; ++i)
        if (stance[i]) out.force[i] = Vec3(0.0, 0.0, fz);
      out.source = ForceSource::FallbackStatic;
    }
  }

  Vec6 achieved(const MeasuredState<Legs>& m, const std::array<Vec3, Legs>& f, const std::array<bool, Legs>& stance) const {
    Vec3 F = Vec3::Zero(), tau = Vec3::Zero();
    for (int i = 0; i < Legs; ++i) {
      if (!stance[i]) continue;
      F += f[i];
      tau += (m.foot_pos[i] - m.com_pos).cross(f[i]);
    }
    const Mat3 Iw = m.R * p_.body.inertia * m.R.transpose();
    Vec6 a;
    a.head<3>() = F / p_.body.mass + p_.gravity;
    a.tail<3>() = Iw.inverse() * (tau - m.omega.cross(Iw * m.omega));
    return a;
  }

  ContactForceParams p_;
  QpSolver solver_;
  Problem prob_;
  QpResult qpres_;
  Result res_;
  std::array<int, Legs> idx_{};
  std::array<bool, Legs> prev_stance_{};
  std::array<bool, Legs> last_stance_{};
  std::array<Vec3, Legs> last_good_{};
  double age_ = 0.0;
  bool have_last_ = false;
};

template <int Legs>
auto ContactForcePlanner<Legs>::compute(const MeasuredState<Legs>& m, const BodyReferenceState& d,
                                        const std::array<bool, Legs>& stance, double dt) -> const Result& {
  Result& out = res_;
  for (auto& f : out.force) f.setZero();
  out.limits_active = false;
  age_ += std::isfinite(dt) && dt > 0.0 ? dt : 0.0;
  int ns = 0;
  for (int i = 0; i < Legs; ++i)
    if (stance[i]) idx_[ns++] = i;
  const bool inputs_ok = m.valid() && d.pos.allFinite() && d.vel.allFinite() && d.acc.allFinite() &&
                         d.R.allFinite() && d.omega.allFinite() && d.omega_dot.allFinite();
  out.acc_des = inputs_ok ? desiredAcceleration(m, d) : Vec6::Zero();
  out.acc_achieved << p_.gravity, Vec3::Zero();
  if (ns == 0) {
    out.source = ForceSource::NoContact;
    out.qp_iterations = 0;
    return out;
  }
  if (stance != prev_stance_) solver_.resetWarmStart();  // active-set indices changed meaning
  prev_stance_ = stance;

  bool ok = false;
  if (inputs_ok) {
    buildProblem(m, out.acc_des, ns);
    out.qp_status = solver_.solve(prob_, qpres_);
    out.qp_iterations = qpres_.iterations;
    ok = out.qp_status == qp::Status::Optimal && qpres_.x.allFinite();
  } else {
    out.qp_status = qp::Status::InvalidInput;
    out.qp_iterations = 0;
  }
  if (ok) {
    for (int j = 0; j < ns; ++j) out.force[idx_[j]] = qpres_.x.template segment<3>(3 * j);
    out.limits_active = qpres_.num_active > 0;
    out.source = ForceSource::Qp;
  } else {
    fallback(stance, ns);
  }
  out.projection = 0.0;
  for (int i = 0; i < Legs; ++i) {
    if (!stance[i]) continue;
    const Vec3 c = clip(out.force[i]);
    if (ok) out.projection = std::max(out.projection, (c - out.force[i]).cwiseAbs().maxCoeff());
    out.force[i] = c;
  }
  if (ok) {
    last_good_ = out.force;
    last_stance_ = stance;
    age_ = 0.0;
    have_last_ = true;
  }
  if (inputs_ok) out.acc_achieved = achieved(m, out.force, stance);
  return out;
}

}  // namespace quadctl::planner
