// The Pipeline in the loop on the simulated A1 (Simbody): sensors from
// SimRobotIo (noise, biases, yaw drift, quantisation, one tick of latency),
// the state estimated, ground truth for the metrics only.
//   (a) stand up from lying on the folded legs: the largest step of the
//       applied joint torque between ticks;
//   (b) trot in place for 3 s with the estimator in the loop: base velocity
//       RMS error, height error, yaw drift;
//   (c) the state stops arriving for 50 ms mid-trot: the pipeline ends in
//       latched damping (reason: state stale), the robot does not crash.
#include <doctest/doctest.h>

#include <cmath>

#include "quadctl/io/urdf.hpp"
#include "quadctl_sim/pipeline_controller.hpp"
#include "quadctl_sim/simulation.hpp"
#include "a1_stack.hpp"

using namespace quadctl_sim;
using A1 = quadctl::Model<4, 3>;
using PC = PipelineController<A1>;

namespace {
const A1& a1() {
  static const A1 m = quadctl::loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}
}  // namespace

TEST_CASE("pipeline in Simbody: stand up from lying, trot in place on estimated state, state outage -> damping") {
  const A1& m = a1();
  const auto ctl_cfg = quadctl::control::makeControllerConfig(m);
  auto pcfg = PC::Pipe::defaultConfig(m, ctl_cfg);
  // No bias calibration before the stand-up: the simulated trunk has no
  // contact geometry, so a robot left passive on folded legs would sink. The
  // biases (robot_io.hpp defaults) are then left to the filters.
  pcfg.calibrate_at_start = false;
  // For the same reason "lying" is a deep crouch carried by the legs: the
  // gains must come up fast (a real A1 lies on its belly and calf stops).
  pcfg.startup.ramp_time = 0.05;
  pcfg.startup.q_lie << 0.0, 1.1, -2.4;
  PC pc(m, ctl_cfg, pcfg);
  Simulation<A1> sim(m);
  // Lying: the legs folded (StartupConfig::q_lie), resting on the feet.
  A1::ConfigVector q = quadctl::neutralConfiguration(m);
  for (int l = 0; l < 4; ++l) q.segment<3>(7 + 3 * l) = pcfg.startup.q_lie;
  q[2] = sim.standingBaseHeight(q);
  const double lying_height = q[2];
  sim.initialize(q, A1::TangentVector::Zero(), JointCommand<12>());
  ControllerInput<A1> in;
  MotionCommand stand;
  stand.gait = quadctl::planner::GaitType::Stand;
  auto tick = [&](const MotionCommand& c) {
    const auto& meas = sim.measure();
    in.t = meas.t;
    in.q = meas.q;
    in.v = meas.v;
    in.measurement = &meas;
    const auto& out = pc.tick(in, c);
    sim.setCommand(out.cmd);
    sim.step();
    return sim.measure();
  };

  // (a) stand-up.
  A1::JointVector tau_prev = sim.measure().tau_applied;
  double max_step = 0.0, min_height = 1.0;
  int k = 0;
  for (; k < 3000 && pc.pipeline().mode() != quadctl::control::PipelineMode::Active; ++k) {
    const auto& meas = tick(stand);
    if (k % 100 == 0 || pc.pipeline().mode() == quadctl::control::PipelineMode::Damping) {
      const auto& d = pc.pipeline().diagnostics();
      if (k % 100 == 0 || d.latched != quadctl::control::GuardFault::None)
        MESSAGE("t " << meas.t << " mode " << std::string(d.mode_text) << " fault " << std::string(d.fault_text)
                     << " joint " << d.fault_joint << " z " << meas.q[2] << " kp0 " << pc.pipeline().output().kp[1]);
      if (d.latched != quadctl::control::GuardFault::None) break;
    }
    max_step = std::max(max_step, (meas.tau_applied - tau_prev).cwiseAbs().maxCoeff());
    tau_prev = meas.tau_applied;
    min_height = std::min(min_height, meas.q[2]);
  }
  const auto& ms = sim.measure();
  MESSAGE("stand-up from " << lying_height << " m (lowest " << min_height << " m) to " << ms.q[2] << " m in "
                           << k * 0.002 << " s; max applied torque step " << max_step << " N m/tick");
  REQUIRE((pc.pipeline().mode() == quadctl::control::PipelineMode::Active));
  CHECK(max_step < 3.0);
  CHECK(std::abs(ms.q[2] - ctl_cfg.base_height) < 0.03);

  // (b) trot in place, 3 s.
  MotionCommand trot;
  trot.gait = quadctl::planner::GaitType::Trot;
  double v2 = 0.0, h2 = 0.0, hmax = 0.0;
  int n = 0, early = 0, late = 0;
  auto yawErr = [&](const A1::ConfigVector& qt) {
    const double ye = quadctl::yawOf(quadctl::rotationFromQuat(quadctl::baseQuaternion<A1>(pc.pipeline().stateEstimator().q())));
    const double yt = quadctl::yawOf(quadctl::rotationFromQuat(quadctl::baseQuaternion<A1>(qt)));
    return std::remainder(ye - yt, 2.0 * M_PI);
  };
  const double yaw0 = yawErr(sim.measure().q);
  bool fell = false;
  for (int i = 0; i < 1500; ++i) {
    const auto& meas = tick(trot);
    const auto& est = pc.pipeline().stateEstimator();
    if (i >= 250) {  // after the gait has started
      v2 += (est.v().head<3>() - meas.v.head<3>()).squaredNorm();
      const double he = est.q()[2] - meas.q[2];
      h2 += he * he;
      hmax = std::max(hmax, std::abs(he));
      ++n;
    }
    early += pc.pipeline().diagnostics().early_touchdowns;
    late += pc.pipeline().diagnostics().late_touchdowns;
    fell = fell || sim.checkFall().fell;
  }
  const double v_rms = std::sqrt(v2 / n), h_rms = std::sqrt(h2 / n);
  const double yaw_drift = yawErr(sim.measure().q) - yaw0;
  MESSAGE("trot in place 3 s on the estimate: velocity RMS error " << v_rms << " m/s, height RMS error " << h_rms
                                                                   << " m (max " << hmax << "), yaw drift " << yaw_drift
                                                                   << " rad; contact events: early " << early
                                                                   << ", late " << late << " foot-ticks");
  CHECK_FALSE(fell);
  CHECK((pc.pipeline().mode() == quadctl::control::PipelineMode::Active));
  CHECK(v_rms < 0.15);
  CHECK(h_rms < 0.03);
  CHECK(std::abs(yaw_drift) < 0.05);

  // (c) 50 ms outage mid-trot.
  pc.io().setDelivering(false);
  bool saw_hold = false;
  for (int i = 0; i < 25; ++i) {
    tick(trot);
    saw_hold = saw_hold || pc.pipeline().diagnostics().held_last;
  }
  pc.io().setDelivering(true);
  const auto& dg = pc.pipeline().diagnostics();
  MESSAGE("after a 50 ms outage: mode " << std::string(dg.mode_text) << ", latched " << std::string(toString(dg.latched)));
  CHECK(saw_hold);
  CHECK((pc.pipeline().mode() == quadctl::control::PipelineMode::Damping));
  CHECK((dg.latched == quadctl::control::GuardFault::StateStale));
  // Damped: the robot settles without torque and without NaN for 0.5 s.
  double tau_max = 0.0;
  for (int i = 0; i < 250; ++i) {
    const auto& meas = tick(trot);
    REQUIRE(meas.q.allFinite());
    tau_max = std::max(tau_max, pc.pipeline().output().tau_ff.cwiseAbs().maxCoeff());
  }
  CHECK(tau_max == 0.0);
  CHECK(pc.pipeline().output().kp.maxCoeff() == 0.0);
  MESSAGE("damped 0.5 s: base height " << sim.measure().q[2] << " m");
}
