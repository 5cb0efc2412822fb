// realtime_runner [ticks] [--rt] [path/to/a1.urdf]: a fixed-rate 500 Hz
// loop around quadctl::control::Pipeline, the shape of a robot's main loop.
//
//   for every period T (absolute deadlines, clock_nanosleep TIMER_ABSTIME on
//   CLOCK_MONOTONIC, so a slow tick does not shift the later ones):
//     transport.receive(state)            LowState from the robot
//     cmd = pipeline.tick(state, command) guards, estimation, Controller, safety
//     transport.send(cmd)                 LowCommand to the motors
//   a tick that ends after its deadline is an overrun (counted; the loop
//   then re-synchronises to the next future deadline instead of bursting).
//
// --rt asks for SCHED_FIFO (priority 80) and mlockall(MCL_CURRENT |
// MCL_FUTURE); without the permission (no CAP_SYS_NICE / RLIMIT_MEMLOCK)
// it says so and runs with the default scheduler.
//
// The transport is an interface (Transport below); docs/robot_interface.md
// shows how a robot SDK implements it. LoopbackTransport here is a
// kinematic stand-in for a robot (joints follow the command through a
// first-order lag, IMU at rest, feet loaded) so the example runs anywhere,
// as a test: exit code 0 when the pipeline stood up, went Active and never
// damped. The Simbody simulator is another transport
// (simbody_demo/include/quadctl_sim/robot_io.hpp).
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "quadctl/control/pipeline.hpp"
#include "quadctl/io/urdf.hpp"

using namespace quadctl;
using A1 = Model<4, 3>;
using Pipe = control::Pipeline<A1>;

/// What the loop needs from a robot link (UDP to the motor board, shared memory, a simulator).
template <int Legs, int J>
class Transport {
 public:
  virtual ~Transport() = default;
  /// The newest state; false when nothing new arrived (the state is left as is).
  virtual bool receive(robot::LowState<Legs, J>& s) = 0;
  virtual void send(const robot::LowCommand<Legs, J>& c) = 0;
};

/// A robot made of arithmetic: the joints follow q_des with a 20 ms lag.
class LoopbackTransport : public Transport<4, 3> {
 public:
  explicit LoopbackTransport(const A1::JointVector& q0) {
    s_.q = q0;
    s_.foot_force = {30.0, 30.0, 30.0, 30.0};
  }
  bool receive(robot::LowState<4, 3>& s) override {
    s = s_;
    return true;
  }
  void send(const robot::LowCommand<4, 3>& c) override {
    const double dt = 0.002, lag = 0.02;
    const A1::JointVector q_prev = s_.q;
    s_.q += (dt / lag) * (c.q_des - s_.q);
    s_.dq = (s_.q - q_prev) / dt;
    s_.tau_est = c.torque(s_.q, s_.dq);
    ++s_.sequence;
    s_.time += dt;
  }

 private:
  robot::LowState<4, 3> s_;
};

static timespec addNs(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}
static long diffNs(const timespec& a, const timespec& b) {  // a - b
  return (a.tv_sec - b.tv_sec) * 1000000000L + (a.tv_nsec - b.tv_nsec);
}

int main(int argc, char** argv) {
  long ticks = 400;
  bool rt = false;
  std::string urdf = std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rt") rt = true;
    else if (!a.empty() && a[0] >= '0' && a[0] <= '9') ticks = std::atol(a.c_str());
    else urdf = a;
  }
  if (rt) {
    sched_param sp{};
    sp.sched_priority = 80;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::printf("SCHED_FIFO not permitted (%s): default scheduler\n", std::strerror(errno));
    else
      std::printf("SCHED_FIFO priority 80\n");
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::printf("mlockall not permitted (%s): pages may fault\n", std::strerror(errno));
    else
      std::printf("memory locked\n");
  }

  const A1 model = loadUrdf<4, 3>(urdf).model;
  const auto ctl_cfg = control::makeControllerConfig(model);
  auto cfg = Pipe::defaultConfig(model, ctl_cfg);
  // A short start-up so the example reaches Active within a few hundred ticks.
  cfg.calibrate_at_start = false;
  cfg.startup.ramp_time = 0.1;
  cfg.startup.move_time = 0.3;
  cfg.startup.hold_time = 0.05;
  cfg.startup.handover_time = 0.1;
  Pipe pipeline(model, ctl_cfg, cfg);  // construct (and allocate) everything before the loop

  A1::JointVector q_lie;
  for (int l = 0; l < 4; ++l) q_lie.segment<3>(3 * l) = cfg.startup.q_lie;
  LoopbackTransport link(q_lie);
  Transport<4, 3>& transport = link;
  robot::LowState<4, 3> state;
  control::MotionCommand command;
  command.gait = planner::GaitType::Stand;
  pipeline.requestStandUp();

  const long period_ns = static_cast<long>(cfg.dt * 1e9);
  std::vector<double> tick_us(static_cast<size_t>(ticks));
  long overruns = 0, damped = 0, active_ticks = 0, no_state = 0;
  double max_step = 0.0;
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long k = 0; k < ticks; ++k) {
    next = addNs(next, period_ns);
    timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!transport.receive(state)) ++no_state;  // the pipeline's watchdog decides what it means
    if (pipeline.mode() == control::PipelineMode::Active) {
      command.gait = planner::GaitType::Trot;  // trot in place once standing
    }
    const auto& cmd = pipeline.tick(state, command);
    transport.send(cmd);
    timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    tick_us[static_cast<size_t>(k)] = 1e-3 * static_cast<double>(diffNs(t1, t0));
    damped += pipeline.mode() == control::PipelineMode::Damping;
    active_ticks += pipeline.mode() == control::PipelineMode::Active;
    max_step = std::max(max_step, pipeline.diagnostics().max_torque_step);
    if (diffNs(t1, next) > 0) {  // finished after the deadline
      ++overruns;
      while (diffNs(t1, next) > 0) next = addNs(next, period_ns);  // skip the missed periods
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  std::sort(tick_us.begin(), tick_us.end());
  const auto pct = [&](double p) { return tick_us[static_cast<size_t>(p * static_cast<double>(tick_us.size() - 1))]; };
  std::printf("%ld ticks at %.0f Hz: %ld overruns, tick median %.1f us, p99 %.1f us, max %.1f us\n", ticks,
              1.0 / cfg.dt, overruns, pct(0.5), pct(0.99), tick_us.back());
  std::printf("final mode %s, %ld ticks active, %ld damped, max torque step %.3f N m/tick, %ld ticks without new state\n",
              control::toString(pipeline.mode()), active_ticks, damped, max_step, no_state);
  const bool ok = active_ticks > 0 && damped == 0;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
