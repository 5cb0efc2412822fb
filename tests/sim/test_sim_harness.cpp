// The Simbody harness itself (simbody_demo/include/quadctl_sim): standing
// with the fallback controller, torque saturation, push impulse, fall
// detection, contact sensing, the plant scaled to the Go2.  The scenario tests are CTest runs of
// quadctl_sim (tests/sim/CMakeLists.txt).
#include <doctest/doctest.h>

#include "quadctl/dynamics/center_of_mass.hpp"
#include "quadctl/dynamics/kinematics.hpp"
#include "quadctl/io/urdf.hpp"
#include "quadctl_sim/robots.hpp"
#include "quadctl_sim/runner.hpp"
#include "quadctl_sim/stand_controller.hpp"
#include "a1_stack.hpp"  // extern: the A1 stack is compiled once, in quadctl_sim_stack

using namespace quadctl_sim;
using A1 = quadctl::Model<4, 3>;

namespace {

const A1& a1() {
  static const A1 m = quadctl::loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

A1::ConfigVector standingQ(const Simulation<A1>& sim, const StandController<A1>& c, double lift = 0.0) {
  A1::ConfigVector q = quadctl::neutralConfiguration(a1());
  q.tail<12>() = c.nominalJoints();
  q[2] = sim.standingBaseHeight(q) + lift;
  return q;
}

}  // namespace

TEST_CASE("stand controller holds the A1 for 5 s, contact forces sum to m g within 2%") {
  StandController<A1> ctrl(a1());
  RunOptions opt;
  opt.verbose = false;
  const RunResult r = runScenario(a1(), ctrl, standScenario(), opt);
  CHECK_FALSE(r.fell);
  CHECK(r.pass);
  CHECK(r.m.at("max_force_sum_error") < 0.02);
  CHECK(r.m.at("base_drift_m") < 0.005);      // compliant contact creeps: tolerance, not zero
  CHECK(r.m.at("max_foot_slip_m") < 0.005);
  CHECK(r.m.at("max_orientation_error_rad") < 0.01);
  MESSAGE("standing RTF " << r.rtf << "x (wall), force sum error " << r.m.at("max_force_sum_error"));
}

TEST_CASE("a limp robot falls and the fall is detected") {
  StandController<A1> limp(a1(), StandController<A1>::limp());
  RunOptions opt;
  opt.verbose = false;
  const RunResult r = runScenario(a1(), limp, standScenario(), opt);
  CHECK(r.fell);
  CHECK_FALSE(r.pass);
  MESSAGE("fall: " << r.fall_reason);
}

TEST_CASE("joint torques saturate at the URDF effort limits after the PD sum") {
  Simulation<A1> sim(a1());
  StandController<A1> c(a1());
  JointCommand<12> cmd;
  cmd.kp.setConstant(1000.0);
  cmd.kd.setConstant(10.0);
  cmd.q_des = c.nominalJoints();
  cmd.q_des[1] += 1.0;   // a 1000 N m demand
  cmd.tau_ff[4] = -80.0;  // feed-forward alone above the limit
  sim.initialize(standingQ(sim, c), A1::TangentVector::Zero(), cmd);
  const auto& m = sim.measure();
  CHECK(m.tau_demanded[1] > 900.0);
  CHECK(m.tau_demanded[4] < -79.0);
  for (int i = 0; i < 12; ++i) CHECK(std::abs(m.tau_applied[i]) <= a1().tau_max[i] + 1e-9);
  CHECK(m.tau_applied[1] == doctest::Approx(a1().tau_max[1]));
  CHECK(m.tau_applied[4] == doctest::Approx(-a1().tau_max[4]));
  sim.step();
  const auto& m2 = sim.measure();
  for (int i = 0; i < 12; ++i) CHECK(std::abs(m2.tau_applied[i]) <= a1().tau_max[i] + 0.05);  // + damping
}

TEST_CASE("q_des is advanced by v_des over the hold, PD evaluated continuously") {
  SimConfig cfg;
  cfg.plant.damping = 0.0;
  Simulation<A1> sim(a1(), cfg);
  StandController<A1> c(a1());
  JointCommand<12> cmd;
  cmd.q_des = c.nominalJoints();
  cmd.v_des.setConstant(1.0);
  cmd.kp.setConstant(20.0);
  sim.initialize(standingQ(sim, c, 1.0), A1::TangentVector::Zero(), cmd);  // in the air
  double dem, app;
  // At t0 + 1 ms with q = q_des(t0): the error is v_des * 1 ms (advanced) or 0 (held).
  PlantConfig frictionless;
  frictionless.damping = 0.0;
  MotorForceImpl<12> m(sim.robot().matter, {}, a1().tau_max, frictionless, true);
  m.setCommand(cmd, 0.0);
  m.torque(0, cmd.q_des[0], 0.0, 0.001, dem, app);
  CHECK(dem == doctest::Approx(20.0 * 0.001));
  MotorForceImpl<12> h(sim.robot().matter, {}, a1().tau_max, frictionless, false);
  h.setCommand(cmd, 0.0);
  h.torque(0, cmd.q_des[0], 0.0, 0.001, dem, app);
  CHECK(dem == doctest::Approx(0.0));
}

TEST_CASE("plant joint model: viscous + smooth Coulomb friction after saturation, torque-speed line") {
  PlantConfig p;
  plantPreset("realistic", p);
  Simulation<A1> sim(a1(), SimConfig());
  JointCommand<12> cmd;
  cmd.tau_ff.setConstant(100.0);  // beyond every effort limit
  MotorForceImpl<12> m(sim.robot().matter, {}, a1().tau_max, p, false);
  m.setCommand(cmd, 0.0);
  double dem, app;
  // Below the torque-speed knee: full effort, then friction -D qd - Fc tanh(qd / v_c).
  m.torque(0, 0.0, 2.0, 0.0, dem, app);
  CHECK(dem == doctest::Approx(100.0));
  CHECK(app == doctest::Approx(a1().tau_max[0] - 1.5 * 2.0 - 0.25 * std::tanh(2.0 / 0.02)));
  // Motoring at 15.5 rad/s: the limit falls linearly from 10 to 21 rad/s.
  m.torque(0, 0.0, 15.5, 0.0, dem, app);
  CHECK(app == doctest::Approx(a1().tau_max[0] * (21.0 - 15.5) / 11.0 - 1.5 * 15.5 - 0.25 * std::tanh(15.5 / 0.02)));
  // Braking (torque against the motion) is not speed-limited.
  m.torque(0, 0.0, -15.5, 0.0, dem, app);
  CHECK(app == doctest::Approx(a1().tau_max[0] + 1.5 * 15.5 + 0.25 * std::tanh(15.5 / 0.02)));
  // Coulomb is continuous through zero velocity.
  CHECK(p.frictionTorque(0.0) == 0.0);
  CHECK(p.frictionTorque(1e-3) == doctest::Approx(-1.5e-3 - 0.25 * std::tanh(0.05)));
}

TEST_CASE("a 160 N x 50 ms push delivers 8 N s to the robot") {
  Simulation<A1> sim(a1());
  StandController<A1> c(a1());
  JointCommand<12> cmd;
  cmd.q_des = c.nominalJoints();
  cmd.kp.setConstant(30.0);
  cmd.kd.setConstant(1.0);
  sim.initialize(standingQ(sim, c, 1.0), A1::TangentVector::Zero(), cmd);  // 1 m up: no contact
  Push p;
  p.start = 0.01;
  p.duration = 0.05;
  p.magnitude = 160.0;
  p.direction = quadctl::Vec3(0, -1, 0);
  const std::vector<Push> pushes{p};
  quadctl::Data<A1> d(a1());
  const double mass = a1().totalMass();
  for (int k = 0; k < 50; ++k) {
    sim.setPushForce(pushForceAt(pushes, sim.time()));
    sim.step();
  }
  const auto& m = sim.measure();
  quadctl::forwardKinematics(a1(), d, m.q, m.v);
  const quadctl::Vec3 vc = quadctl::centerOfMassVelocity(a1(), d);
  CHECK(mass * vc.y() == doctest::Approx(-8.0).epsilon(2e-3));  // CPodes accuracy 1e-3
  CHECK(mass * vc.x() == doctest::Approx(0.0).scale(1.0).epsilon(1e-6));
  CHECK(vc.z() == doctest::Approx(-9.81 * 0.1).epsilon(1e-4));  // free fall meanwhile
  for (int l = 0; l < 4; ++l) CHECK_FALSE(m.contact[l]);
}

TEST_CASE("measured contact forces: feet only, on the ground, weight carried") {
  Simulation<A1> sim(a1());
  StandController<A1> c(a1());
  sim.initialize(standingQ(sim, c), A1::TangentVector::Zero(), JointCommand<12>());
  const auto& m = sim.measure();
  double fz = 0;
  for (int l = 0; l < 4; ++l) {
    CHECK(m.contact[l]);
    CHECK(m.foot_force[l].z() > 0.0);
    CHECK(m.contact_point[l].z() == doctest::Approx(0.0).scale(1.0).epsilon(2e-3));
    fz += m.foot_force[l].z();
  }
  CHECK(fz > 0.0);
  CHECK_FALSE(sim.checkFall().fell);
}

namespace {

const A1& go2() {
  static const A1 m = quadctl::loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/go2/go2.urdf").model;
  return m;
}

}  // namespace

TEST_CASE("plant presets scaled to a robot: the A1 unchanged, the Go2 by its ratings and calf reduction") {
  RobotProfile a1p, go2p;
  REQUIRE(robotProfile("a1", a1p));
  REQUIRE(robotProfile("go2", go2p));
  CHECK_FALSE(robotProfile("b1", go2p));
  REQUIRE(robotProfile("go2", go2p));
  PlantConfig ref, p;
  plantPreset("realistic", ref);
  // The A1's figures derived from its URDF give factors of exactly 1.
  p = ref;
  adaptToRobot(p, actuatorsFor(a1p, a1()));
  CHECK(p.damping == ref.damping);
  CHECK(p.coulomb == ref.coulomb);
  CHECK(p.rotor_inertia == ref.rotor_inertia);
  CHECK(p.gear_ratio == ref.gear_ratio);
  CHECK(p.speed_knee == ref.speed_knee);
  CHECK(p.speed_max == ref.speed_max);
  for (int i = 0; i < 12; ++i) CHECK(p.frictionTorque(0.7, i) == ref.frictionTorque(0.7));
  // Go2: hip and thigh 23.7 N m / 30.1 rad/s, calf 45.43 N m / 15.70 rad/s.
  const ActuatorFigures a = actuatorsFor(go2p, go2());
  CHECK(a.torque_rating == doctest::Approx(23.7));
  CHECK(a.speed_rating == doctest::Approx(30.1));
  CHECK(a.reduction[0] == 1.0);
  CHECK(a.reduction[1] == 1.0);
  const double rc = 45.43 / 23.7;
  CHECK(a.reduction[2] == doctest::Approx(rc));
  CHECK(a.reduction[2] == doctest::Approx(30.1 / 15.70).epsilon(1e-3));  // the velocities agree
  p = ref;
  adaptToRobot(p, a);
  CHECK(p.damping == doctest::Approx(1.5 * 23.7 / 33.5));
  CHECK(p.coulomb == doctest::Approx(0.25 * 23.7 / 33.5));
  CHECK(p.rotorInertiaOf(0) == doctest::Approx(1.11842e-4 * 6.33 * 6.33));
  CHECK(p.rotorInertiaOf(5) == doctest::Approx(1.11842e-4 * 6.33 * 6.33 * rc * rc));  // FR calf
  CHECK(p.gearRatioOf(8) == doctest::Approx(6.33 * rc));                             // RL calf
  // Friction: the calf's is the hip's times the reduction (same fraction of its rating).
  CHECK(p.frictionTorque(0.5, 2) == doctest::Approx(rc * p.frictionTorque(0.5, 0)));
  CHECK(p.frictionTorque(0.5, 11) == doctest::Approx(rc * p.frictionTorque(0.5, 1)));
  // Torque-speed line: zero at each joint's URDF velocity limit, full below the knee.
  CHECK(p.torqueLimit(23.7, 1.0, 30.1, 0) == doctest::Approx(0.0).scale(1.0));
  CHECK(p.torqueLimit(45.43, 1.0, 15.70, 2) < 0.05);  // 15.70 x 1.917 = 30.095 at the motor
  CHECK(p.torqueLimit(45.43, 1.0, 7.0, 2) == doctest::Approx(45.43));
  CHECK(p.torqueLimit(45.43, 1.0, 10.0, 2) < 0.75 * 45.43);  // above its knee, 14.33 / 1.917 = 7.5 rad/s
  CHECK(p.torqueLimit(23.7, 1.0, 10.0, 1) == doctest::Approx(23.7));
}

TEST_CASE("Go2 plant with per-joint rotors: the calf rotor turns at 6.33 x 1.917 the joint speed") {
  PlantConfig p;
  plantPreset("realistic", p);
  RobotProfile r;
  REQUIRE(robotProfile("go2", r));
  adaptToRobot(p, actuatorsFor(r, go2()));
  SimConfig cfg;
  cfg.plant = p;
  cfg.fall_geometry = r.fall;
  Simulation<A1> sim(go2(), cfg);
  REQUIRE(sim.robot().rotors.size() == 12u);
  StandController<A1> c(go2());
  A1::ConfigVector q = quadctl::neutralConfiguration(go2());
  q.tail<12>() = c.nominalJoints();
  q[2] = sim.standingBaseHeight(q) + 1.0;  // in the air
  A1::TangentVector v = A1::TangentVector::Zero();
  v[6 + 2] = 1.0;  // FL calf
  v[6 + 1] = 0.5;  // FL thigh
  sim.initialize(q, v, JointCommand<12>());
  const SimTK::State& s = sim.integrator().getState();
  sim.robot().system.realize(s, SimTK::Stage::Velocity);
  CHECK(sim.robot().rotors[2].getOneU(s, 0) == doctest::Approx(6.33 * 45.43 / 23.7));
  CHECK(sim.robot().rotors[1].getOneU(s, 0) == doctest::Approx(0.5 * 6.33));
  // The Go2's fall shapes: standing is not a fall, a trunk on the ground is.
  q[2] -= 1.0;
  sim.initialize(q, A1::TangentVector::Zero(), JointCommand<12>());
  CHECK_FALSE(sim.checkFall().fell);
  q[2] = 0.05;
  sim.initialize(q, A1::TangentVector::Zero(), JointCommand<12>());
  CHECK(sim.checkFall().fell);
}

TEST_CASE("geared rotor (addGearedRotor) on one pin joint: qdd = tau / (I_link + Ia), energy, gear reaction") {
  // Issue 9: Simbody 3.7 has no armature; the plant's rotor body geared by a
  // SpeedCoupler must act as one. One pin joint off the ground frame (tilted
  // axis, offset link CoM), no gravity, a constant joint torque.
  using namespace SimTK;
  const double m = 1.3, d = 0.07, Izz_c = 4e-3;  // link: mass, CoM offset from the axis, central axis inertia
  const double I_link = Izz_c + m * d * d;       // about the joint axis (parallel axes)
  const double Ia = 0.01, N = 9.1, tau = 2.5;    // reflected rotor inertia, gear ratio, N m
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  const Inertia I_origin = Inertia(Vec3(2e-3, 3e-3, Izz_c)).shiftFromMassCenter(Vec3(d, 0, 0), m);
  const Transform X_PF(Rotation(0.4, XAxis), Vec3(0.1, -0.05, 0.2));
  MobilizedBody::Pin link(matter.Ground(), X_PF, Body::Rigid(MassProperties(m, Vec3(d, 0, 0), I_origin)), Transform());
  const MobilizedBody::Pin rotor = addGearedRotor(matter, matter.Ground(), X_PF, link, Ia, N);
  Force::MobilityConstantForce(forces, link, 0, tau);
  State s = system.realizeTopology();
  const double qd0 = 0.7;  // a moving joint: still no velocity term about a fixed axis
  link.setOneU(s, 0, qd0);
  rotor.setOneU(s, 0, N * qd0);
  system.realize(s, Stage::Acceleration);
  const double qdd = link.getOneUDot(s, 0);
  const double qdd_expected = tau / (I_link + Ia);
  MESSAGE("qdd " << qdd << " rad/s^2, analytic " << qdd_expected << " (without the rotor " << tau / I_link << ")");
  CHECK(std::abs(qdd - qdd_expected) <= 1e-6 * qdd_expected);
  CHECK(std::abs(rotor.getOneUDot(s, 0) - N * qdd) <= 1e-6 * N * qdd);
  // Gear reaction. Simbody returns the constraint forces that the equations
  // subtract (M udot = f - G' lambda): on the joint Ia qdd (the reflected
  // rotor inertia's torque, tau - I_link qdd), on the rotor -I_r N qdd, N times
  // smaller and opposite.
  Vector_<SpatialVec> body_forces;
  Vector mobility_forces;
  matter.calcConstraintForcesFromMultipliers(s, s.getMultipliers(), body_forces, mobility_forces);
  const double f_joint = mobility_forces[link.getFirstUIndex(s)], f_rotor = mobility_forces[rotor.getFirstUIndex(s)];
  MESSAGE("constraint mobility forces: joint " << f_joint << " N m, rotor " << f_rotor << " N m");
  CHECK(std::abs(f_joint - Ia * qdd) <= 1e-6 * Ia * qdd);
  CHECK(std::abs(f_joint - (tau - I_link * qdd)) <= 1e-6 * Ia * qdd);
  CHECK(std::abs(f_rotor + Ia * qdd / N) <= 1e-6 * Ia * qdd / N);
  // Energy: from rest, the work tau q equals the kinetic energy of link and
  // rotor, 1/2 (I_link + Ia) qd^2, the rotor's share Ia / (I_link + Ia).
  State s0 = system.getDefaultState();
  RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-10);
  integ.initialize(s0);
  TimeStepper ts(system, integ);
  ts.initialize(s0);
  ts.stepTo(0.5);
  const State& s1 = integ.getState();
  system.realize(s1, Stage::Velocity);
  const double q1 = link.getOneQ(s1, 0), qd1 = link.getOneU(s1, 0);
  const double work = tau * q1, ke = system.calcKineticEnergy(s1);
  MESSAGE("after 0.5 s: q " << q1 << " rad, work " << work << " J, kinetic energy " << ke << " J");
  CHECK(std::abs(q1 - 0.5 * qdd_expected * 0.25) <= 1e-6 * q1);
  CHECK(std::abs(ke - work) <= 1e-6 * work);
  CHECK(std::abs(ke - 0.5 * (I_link + Ia) * qd1 * qd1) <= 1e-6 * ke);
  CHECK(std::abs(rotor.getOneU(s1, 0) - N * qd1) <= 1e-6 * N * qd1);
}

TEST_CASE("joint-limit stops (SimbodyRobotOptions::stop_stiffness): zero inside the range, -k x (1 + d qd) beyond it") {
  // The plant's mechanical stops (plant.hpp). The stop's generalised force is
  // recovered as M (udot_stops - udot_free) on the A1 without gravity and
  // contact, so nothing else differs between the two systems.
  const double k = 1000.0, d = 1.0;
  SimbodyRobotOptions free_opt, stop_opt;
  free_opt.gravity = stop_opt.gravity = false;
  free_opt.contact = stop_opt.contact = false;
  stop_opt.stop_stiffness = k;
  stop_opt.stop_dissipation = d;
  SimbodyRobot<A1> free_robot(a1(), free_opt), stop_robot(a1(), stop_opt);
  struct Case {
    int joint;
    double excess, qd;  // beyond the limit (+: above q_max, -: below q_min; 0: inside), joint rate
  };
  for (const Case c : {Case{6, -0.05, -0.8}, Case{6, -0.05, 0.4}, Case{2, 0.03, 0.5}, Case{4, 0.02, -2.0}, Case{0, 0.0, 3.0}}) {
    A1::ConfigVector q = quadctl::neutralConfiguration(a1());
    for (int i = 0; i < 12; ++i) q[7 + i] = 0.5 * (a1().q_min[i] + a1().q_max[i]);
    const double lim = c.excess > 0 ? a1().q_max[c.joint] : c.excess < 0 ? a1().q_min[c.joint] : q[7 + c.joint];
    q[7 + c.joint] = lim + c.excess;
    A1::TangentVector v = A1::TangentVector::Zero();
    v[6 + c.joint] = c.qd;
    SimTK::State sf = free_robot.system.getDefaultState(), ss = stop_robot.system.getDefaultState();
    free_robot.setState(sf, q, v);
    stop_robot.setState(ss, q, v);
    free_robot.system.realize(sf, SimTK::Stage::Acceleration);
    stop_robot.system.realize(ss, SimTK::Stage::Acceleration);
    SimTK::Vector f;
    stop_robot.matter.multiplyByM(ss, ss.getUDot() - sf.getUDot(), f);
    // Simbody: x = q - limit, f = -k x (1 + d qd) above, -k x (1 - d qd) below, never pulling.
    const double x = c.excess;
    double expected = x > 0 ? std::min(0.0, -k * x * (1 + d * c.qd)) : x < 0 ? std::max(0.0, -k * x * (1 - d * c.qd)) : 0.0;
    const int u = SimbodyRobot<A1>::simbodyU(6 + c.joint);
    MESSAGE("joint " << c.joint << " excess " << c.excess << " qd " << c.qd << ": stop torque " << f[u] << " N m (expected "
                     << expected << ")");
    CHECK(std::abs(f[u] - expected) <= 1e-9 * k + 1e-9);
    double other = 0.0;
    for (int i = 0; i < f.size(); ++i)
      if (i != u) other = std::max(other, std::abs(f[i]));
    CHECK(other <= 1e-9);
  }
}

TEST_CASE("standup and outage gates: each target fails when its metric misses it") {
  // The figures of a passing run (sim_standup_realistic / sim_outage_realistic),
  // then one metric at a time moved past its target.
  std::map<std::string, double> su{{"non_finite_commands", 0}, {"qp_failures", 0}, {"safe_mode_ticks", 0},
                                   {"standup_handover_time_s", 1.85}, {"standup_height_error_m", 0.0014},
                                   {"standup_max_torque_step_Nm", 1.15}, {"standup_peak_torque_Nm", 9.4},
                                   {"est_velocity_rms_error_mps", 0.01}, {"est_height_rms_error_m", 0.002},
                                   {"est_tilt_rms_error_rad", 0.0014}, {"est_yaw_drift_rad", 0.008}};
  GateInput in;
  in.m = &su;
  const Scenario s_up = standupScenario();
  CHECK(evaluateGates(s_up, in).empty());
  for (const auto& kb : std::vector<std::pair<std::string, double>>{
           {"standup_handover_time_s", NAN}, {"standup_height_error_m", 0.05}, {"standup_max_torque_step_Nm", 3.5},
           {"est_yaw_drift_rad", -0.06}, {"safe_mode_ticks", 1}}) {
    const std::string key = kb.first;  // (clang 14: a structured binding cannot be captured)
    auto m = su;
    m[key] = kb.second;
    in.m = &m;
    CHECK_MESSAGE(evaluateGates(s_up, in).size() == 1u, key);
  }
  std::map<std::string, double> out{{"non_finite_commands", 0}, {"qp_failures", 0}, {"safe_mode_ticks", 0},
                                    {"outage_held_ticks", 10}, {"outage_stale_latched", 1}, {"outage_final_damping", 1},
                                    {"outage_latch_delay_s", 0.02}, {"outage_ticks_not_damping_after_latch", 0},
                                    {"outage_max_tau_ff_after_latch_Nm", 0}, {"outage_max_kp_after_latch", 0},
                                    {"outage_damped_time_s", 0.528}};
  const Scenario s_out = outageScenario();
  in.m = &out;
  CHECK(evaluateGates(s_out, in).empty());
  for (const auto& kb : std::vector<std::pair<std::string, double>>{
           {"outage_held_ticks", 0}, {"outage_stale_latched", 0}, {"outage_final_damping", 0},
           {"outage_latch_delay_s", NAN}, {"outage_ticks_not_damping_after_latch", 3},
           {"outage_max_tau_ff_after_latch_Nm", 0.5}, {"outage_max_kp_after_latch", 20}, {"outage_damped_time_s", 0.2},
           {"non_finite_commands", 1}}) {
    const std::string key = kb.first;
    auto m = out;
    m[key] = kb.second;
    in.m = &m;
    CHECK_MESSAGE(evaluateGates(s_out, in).size() == 1u, key);
  }
  in.m = &out;
  in.fell = true;  // a fall before the latch
  CHECK(evaluateGates(s_out, in).size() == 1u);
}
