// ControllerConfig (control/controller_config.hpp): the configuration story.
// Inputs take effect (friction_mu, inscribe_pyramid), a default-constructed
// config is usable, derived fields follow the model (A1 and Go2 with the
// same call), overrides are kept, every field is validated (ConfigError at
// construction, SafetyReason::ConfigInvalid at run time), construction-time
// fields changed between ticks are detected and reconfigure() applies them.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "quadctl/control/controller.hpp"
#include "quadctl/io/urdf.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::control;
using Quad = Model<4, 3>;  // A1 and Go2 alike
using Ctl = Controller<Quad>;
using Cfg = ControllerConfig<Quad>;

// A named namespace around the file: its helpers do not collide with the
// other files' of this test in a unity build (CMAKE_UNITY_BUILD, CI).
namespace config_test {
namespace {

const Quad& a1() {
  static const Quad m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}
const Quad& go2() {
  static const Quad m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/go2/go2.urdf").model;
  return m;
}

Ctl::State nominalState(const Ctl& ctl) {
  Ctl::State s;
  s.q = nominalConfiguration(ctl.model(), ctl.config().base_height, ctl.config().q_nominal);
  s.contact = {true, true, true, true};
  return s;
}

/// Ticks standing at the nominal state; checks every output finite and no safe mode.
void standTicks(Ctl& ctl, int n) {
  Ctl::State s = nominalState(ctl);
  Ctl::Command cmd;
  for (int k = 0; k < n; ++k) {
    s.time = k * ctl.config().dt;
    const auto& out = ctl.tick(s, cmd);
    INFO("tick " << k << ": reason " << ctl.diagnostics().reason_text);
    REQUIRE(out.allFinite());
    REQUIRE_FALSE(ctl.diagnostics().safe_mode);
    REQUIRE((ctl.diagnostics().reason == SafetyReason::None));
  }
}

std::string issueField(const Ctl& ctl) {
  const char* f = ctl.configIssue().field;
  return f ? f : "";
}

Vec3 forceSum(const std::array<Vec3, 4>& f) {
  Vec3 s = Vec3::Zero();
  for (const auto& x : f) s += x;
  return s;
}

}  // namespace

TEST_CASE("config: friction_mu and inscribe_pyramid take effect in the planner and the WBC") {
  Cfg cfg = makeControllerConfig(a1());
  CHECK(cfg.planner.force.mu == doctest::Approx(0.6 / std::sqrt(2.0)));
  cfg.friction_mu = 0.3;
  {
    Ctl ctl(a1(), cfg);
    CHECK(ctl.planner().params().force.mu == doctest::Approx(0.3 / std::sqrt(2.0)));
    CHECK(ctl.config().wbc.mu == doctest::Approx(0.3 / std::sqrt(2.0)));
    CHECK(ctl.wholeBodyController().config().mu == doctest::Approx(0.3 / std::sqrt(2.0)));
  }
  cfg.inscribe_pyramid = false;
  Ctl ctl(a1(), cfg);
  CHECK(ctl.planner().params().force.mu == doctest::Approx(0.3));
  CHECK(ctl.config().wbc.mu == doctest::Approx(0.3));
  standTicks(ctl, 5);
  CHECK(ctl.wholeBodyController().config().mu == doctest::Approx(0.3));  // applied in the tick too
}

TEST_CASE("config: a default-constructed ControllerConfig is usable and equals the model's defaults") {
  const Cfg made = makeControllerConfig(a1());
  Ctl ctl(a1(), Cfg{});
  const Cfg& c = ctl.config();
  CHECK(c.planner.force.body.mass == doctest::Approx(a1().totalMass()).epsilon(1e-14));
  CHECK((c.q_nominal - made.q_nominal).norm() == 0.0);
  CHECK(c.base_height == made.base_height);
  CHECK(c.planner.body.nominal_height == made.planner.body.nominal_height);
  CHECK((c.planner.force.body.inertia - made.planner.force.body.inertia).norm() == 0.0);
  for (int l = 0; l < 4; ++l) CHECK((c.planner.foothold.hip_offset[l] - made.planner.foothold.hip_offset[l]).norm() == 0.0);
  standTicks(ctl, 5);
}

TEST_CASE("config: the A1 keeps its figures, derived from its leg geometry") {
  const Cfg c = makeControllerConfig(a1());
  for (int l = 0; l < 4; ++l) CHECK((c.q_nominal.segment<3>(3 * l) - Vec3(0.0, 0.8, -1.6)).norm() < 1e-12);
  // Foot sphere on the ground: 2 x 0.2 cos(0.8) + 0.02 = 0.29871 m (was a fixed 0.30).
  CHECK(c.base_height == doctest::Approx(0.4 * std::cos(0.8) + 0.02).epsilon(1e-12));
  CHECK(c.planner.swing_height == doctest::Approx(0.08).epsilon(1e-12));
  CHECK(c.planner.foothold.max_reach == doctest::Approx(0.18).epsilon(1e-12));
  const double w = a1().totalMass() * 9.81;
  CHECK(c.planner.force.f_max == doctest::Approx(1.1 * w));
  CHECK(c.wbc.f_max == doctest::Approx(1.85 * w));
  CHECK(c.planner.force.R == doctest::Approx(1.9e-3 / (13.741 * 13.741)));
}

TEST_CASE("config: the Go2 with the same call; standing forces sum to m g") {
  const Quad& m = go2();
  Ctl ctl(m);
  const Cfg& c = ctl.config();
  // Derived from go2.urdf: thigh 0.213, calf-to-foot |(-0.002, 0, -0.213)|.
  const double reach = 0.213 + std::hypot(0.002, 0.213);
  CHECK(c.planner.swing_height == doctest::Approx(0.2 * reach).epsilon(1e-12));
  CHECK(c.planner.foothold.max_reach == doctest::Approx(0.45 * reach).epsilon(1e-12));
  CHECK(c.planner.force.body.mass == doctest::Approx(16.087).epsilon(1e-12));
  CHECK(c.planner.force.f_max == doctest::Approx(1.1 * 16.087 * 9.81));
  Data<Quad> d;
  forwardKinematics(m, d, nominalConfiguration(m, c.base_height, c.q_nominal));
  for (int l = 0; l < 4; ++l) {
    CAPTURE(l);
    // Foot under the thigh joint at cos(0.8) of the reach; sphere on the ground.
    const Vec3 thigh = d.oMi[3 * l + 1].p;
    CHECK(std::abs(d.foot_pos[l].x() - thigh.x()) < 1e-12);
    CHECK(thigh.z() - d.foot_pos[l].z() == doctest::Approx(std::cos(0.8) * reach).epsilon(1e-12));
    CHECK(d.foot_pos[l].z() == doctest::Approx(m.foot_radius).epsilon(1e-12));
    for (int k = 0; k < 3; ++k) {
      CHECK(c.q_nominal[3 * l + k] >= m.q_min[3 * l + k]);
      CHECK(c.q_nominal[3 * l + k] <= m.q_max[3 * l + k]);
    }
    CHECK(c.q_nominal[3 * l + 2] < 0.0);  // the knee bends the way the calf range allows
  }
  MESSAGE("Go2 nominal posture " << c.q_nominal.head<3>().transpose() << ", base height " << c.base_height
                                 << " m, CoM height " << c.planner.body.nominal_height << " m");
  standTicks(ctl, 50);
  const double mg = m.totalMass() * 9.81;
  const Vec3 fp = forceSum(ctl.planner().output().force);
  const Vec3 fw = forceSum(ctl.wholeBodyController().solution().force);
  MESSAGE("Go2 standing: planner sum f_z " << fp.z() << " N, WBC " << fw.z() << " N, m g " << mg << " N");
  CHECK(std::abs(fp.z() - mg) < 1e-3 * mg);
  CHECK(std::abs(fw.z() - mg) < 1e-3 * mg);
  CHECK(fp.head<2>().norm() < 1e-3 * mg);
  CHECK(fw.head<2>().norm() < 1e-3 * mg);
  for (int i = 0; i < Quad::nj; ++i) CHECK(std::abs(ctl.output().tau_ff[i]) < m.tau_max[i]);
}

TEST_CASE("config: overrides of derived fields are kept and what follows them follows") {
  Cfg cfg = makeControllerConfig(a1());
  Quad::JointVector q = cfg.q_nominal;
  for (int l = 0; l < 4; ++l) q.segment<3>(3 * l) = Vec3(0.0, 0.9, -1.8);
  cfg.q_nominal = q;
  cfg.planner.force.mu = 0.5;  // what quadctl_sim --ctrl-mu does
  Ctl ctl(a1(), cfg);
  CHECK((ctl.config().q_nominal == q));
  CHECK((ctl.config().wbc.q_nominal == q));
  CHECK(ctl.config().base_height == doctest::Approx(0.4 * std::cos(0.9) + 0.02).epsilon(1e-12));
  CHECK(ctl.planner().params().force.mu == 0.5);
  CHECK(ctl.config().wbc.mu == 0.5);  // follows the planner's
  // Kept through a second derivation, too.
  Cfg again = ctl.config();
  configureFromModel(a1(), again);
  CHECK((again.q_nominal == q));
  CHECK(again.planner.force.mu == 0.5);
}

TEST_CASE("config: every field is validated at construction with a message naming it") {
  struct Case {
    const char* field;
    std::function<void(Cfg&)> set;
  };
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"dt", [](Cfg& c) { c.dt = 0.0; }},
      {"dt", [](Cfg& c) { c.dt = -0.002; }},
      {"dt", [&](Cfg& c) { c.dt = nan; }},
      {"friction_mu", [](Cfg& c) { c.friction_mu = 0.0; }},
      {"ground_height", [&](Cfg& c) { c.ground_height = nan; }},
      {"stance_height_fraction", [](Cfg& c) { c.stance_height_fraction = 1.2; }},
      {"swing_height_fraction", [](Cfg& c) { c.swing_height_fraction = 0.0; }},
      {"step_reach_fraction", [](Cfg& c) { c.step_reach_fraction = -1.0; }},
      {"wbc_force_max_per_weight", [](Cfg& c) { c.wbc_force_max_per_weight = 0.5; }},
      {"srb_inertia", [](Cfg& c) { c.srb_inertia = static_cast<SrbInertiaSource>(7); }},
      {"q_nominal", [&](Cfg& c) { c.q_nominal[4] = nan; }},
      {"base_height", [](Cfg& c) { c.base_height = -0.1; }},
      {"planner.force.f_max", [](Cfg& c) { c.planner.force.f_max = 1.0; }},
      {"planner.force.gains", [](Cfg& c) { c.planner.force.gains.kp[2] = -1.0; }},
      {"planner.force.body.inertia", [](Cfg& c) { c.planner.force.body.inertia = -Mat3::Identity(); }},
      {"planner.swing_height", [](Cfg& c) { c.planner.swing_height = 0.0; }},
      {"wbc.mu", [](Cfg& c) { c.wbc.mu = 0.1; }},  // below the planner's: its forces would be infeasible
      {"wbc.gains.com_kp/kd", [&](Cfg& c) { c.wbc.gains.com_kp[0] = nan; }},
      {"wbc.torque_limit_scale", [](Cfg& c) { c.wbc.torque_limit_scale = 1.5; }},
      {"wbc.mode", [](Cfg& c) { c.wbc.mode = static_cast<wbc::WbcMode>(5); }},
      {"wbc.extra_tasks[1].weight", [&](Cfg& c) { c.wbc.extra_tasks[1] = {1, nan}; }},
      {"wbc.extra_tasks[3].weight", [](Cfg& c) { c.wbc.extra_tasks[3].weight = -1.0; }},  // even while disabled
      {"gains.*.kp/kd", [](Cfg& c) { c.gains.swing.kd[1] = -2.0; }},
      {"disturbance.bandwidth", [](Cfg& c) { c.disturbance.bandwidth = -1.0; }},
      {"disturbance.bandwidth", [](Cfg& c) { c.disturbance.bandwidth = 600.0; }},  // K dt > 1: unstable
      {"disturbance.gain", [](Cfg& c) { c.disturbance.gain = 1.5; }},
      {"disturbance.max_force/max_torque", [&](Cfg& c) { c.disturbance.max_torque[1] = nan; }},
      {"friction_estimator.forgetting", [](Cfg& c) { c.friction_estimator.forgetting = 0.5; }},
      {"friction_estimator.max_damping/max_coulomb", [](Cfg& c) { c.friction_estimator.max_coulomb = -1.0; }},
      {"friction_estimator.*_std", [](Cfg& c) { c.friction_estimator.residual_std = 0.0; }},
      {"friction_estimator.settle_ticks", [](Cfg& c) { c.friction_estimator.settle_ticks = -3; }},
      {"safety.recovery_ticks", [](Cfg& c) { c.safety.recovery_ticks = 0; }},
      {"safety.max_tilt", [](Cfg& c) { c.safety.max_tilt = 0.0; }},
      {"contact_source", [](Cfg& c) { c.contact_source = static_cast<ContactSource>(9); }},
  };
  for (const auto& k : cases) {
    CAPTURE(std::string(k.field));
    Cfg cfg = makeControllerConfig(a1());
    k.set(cfg);
    std::string what;
    try {
      Ctl ctl(a1(), cfg);
    } catch (const ConfigError& e) {
      what = e.what();
    }
    CHECK(what.find(std::string(k.field) + " = ") != std::string::npos);
    MESSAGE(what);
  }
}

TEST_CASE("config: at run time, dt <= 0 or a bad live field is ConfigInvalid; reconfigure() applies changes") {
  Cfg cfg = makeControllerConfig(a1());
  cfg.safety.hold_ticks = 2;
  cfg.safety.recovery_ticks = 2;
  Ctl ctl(a1(), cfg);
  Ctl::State s = nominalState(ctl);
  Ctl::Command cmd;
  auto tick = [&](int n) {
    for (int k = 0; k < n; ++k) {
      s.time += 0.002;
      REQUIRE(ctl.tick(s, cmd).allFinite());
    }
  };
  tick(5);
  CHECK_FALSE(ctl.diagnostics().safe_mode);

  SUBCASE("dt = 0 between ticks") {
    ctl.config().dt = 0.0;
    tick(4);
    CHECK((ctl.diagnostics().reason == SafetyReason::ConfigInvalid));
    CHECK((ctl.diagnostics().mode == SafetyMode::Damping));
    CHECK(issueField(ctl) == "dt");
    ctl.config().dt = 0.002;  // back: recovers
    tick(3);
    CHECK_FALSE(ctl.diagnostics().safe_mode);
    CHECK(ctl.configIssue().ok());
  }
  SUBCASE("friction_mu changed between ticks: detected, then applied by reconfigure()") {
    ctl.config().friction_mu = 0.4;
    tick(1);
    CHECK((ctl.diagnostics().reason == SafetyReason::ConfigInvalid));
    CHECK(issueField(ctl) == "friction_mu");
    Cfg next = ctl.config();
    ctl.reconfigure(next);
    CHECK(ctl.planner().params().force.mu == doctest::Approx(0.4 / std::sqrt(2.0)));
    tick(3);
    CHECK_FALSE(ctl.diagnostics().safe_mode);
    CHECK(ctl.wholeBodyController().config().mu == doctest::Approx(0.4 / std::sqrt(2.0)));
  }
  SUBCASE("NaN WBC gain between ticks: the previous WBC settings stay, then damping with valid gains") {
    const double kp_before = ctl.wholeBodyController().config().gains.com_kp[0];
    ctl.config().wbc.gains.com_kp[0] = std::nan("");
    tick(4);
    CHECK((ctl.diagnostics().reason == SafetyReason::ConfigInvalid));
    CHECK(ctl.wholeBodyController().config().gains.com_kp[0] == kp_before);
    CHECK(ctl.output().kd.allFinite());
  }
  SUBCASE("a live change that is valid takes effect on the next tick") {
    ctl.config().wbc.gains.com_kp[0] = 50.0;
    tick(1);
    CHECK((ctl.diagnostics().reason == SafetyReason::None));
    CHECK(ctl.wholeBodyController().config().gains.com_kp[0] == 50.0);
  }
  SUBCASE("reconfigure with a bad config throws and leaves the controller as it was") {
    Cfg bad = ctl.config();
    bad.dt = -1.0;
    CHECK_THROWS_AS(ctl.reconfigure(bad), ConfigError);
    tick(2);
    CHECK_FALSE(ctl.diagnostics().safe_mode);
  }
}

TEST_CASE("config: legs the posture rule does not know need q_nominal, and say so") {
  Quad m = a1();
  m.joint_axis[1] = Vec3::UnitZ();  // FL thigh about z
  std::string what;
  try {
    Ctl ctl(m);
  } catch (const ConfigError& e) {
    what = e.what();
  }
  CHECK(what.find("q_nominal") != std::string::npos);
  Cfg cfg;
  cfg.q_nominal = nominalPosture<Quad>();  // an override: accepted
  Ctl ctl(m, cfg);
  CHECK((ctl.config().q_nominal == nominalPosture<Quad>()));
}

}  // namespace config_test
