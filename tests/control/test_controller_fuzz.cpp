// The real-time entry points are noexcept (checked at compile time); the
// heap counter sees malloc (Eigen's allocator) in Release builds; the
// Controller-level heap scope covers flight phases and the fault paths; a Controller fuzz over random finite and non-finite
// states, commands and contact flags never yields a non-finite command.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>

#include "alloc_counter.hpp"
#include "quadctl/control/controller.hpp"
#include "quadctl/io/urdf.hpp"
#include "synthetic_trot.hpp"
#include "a1_stack.hpp"  // the A1 stack is compiled once, in the test support library

using namespace quadctl;
using namespace quadctl::control;
using A1 = Model<4, 3>;
using Ctl = Controller<A1>;
using Vec4 = Eigen::Vector4d;

// ---- noexcept of the real-time entry points --------------------------------
static_assert(noexcept(std::declval<Ctl&>().tick(std::declval<const Ctl::State&>(),
                                                 std::declval<const Ctl::Command&>())),
              "Controller::tick is noexcept");
static_assert(noexcept(std::declval<planner::MotionPlanner<4>&>().update(
                  std::declval<const planner::MeasuredState<4>&>(), std::declval<const planner::MotionCommand&>())),
              "MotionPlanner::update is noexcept");
static_assert(noexcept(std::declval<planner::GaitScheduler<4>&>().update(0.002, 0.0, std::nullopt)),
              "GaitScheduler::update is noexcept");
static_assert(noexcept(std::declval<wbc::WholeBodyController<A1>&>().solve(
                  std::declval<const Data<A1>&>(), std::declval<const A1::ConfigVector&>(),
                  std::declval<const A1::TangentVector&>(), std::declval<const wbc::WbcReference<4>&>())),
              "WholeBodyController::solve is noexcept");
static_assert(noexcept(std::declval<qp::Solver<12, 0, 20>&>().solve(std::declval<const qp::Problem<12, 0, 20>&>(),
                                                                   std::declval<qp::Result<12, 0, 20>&>())),
              "qp::Solver::solve is noexcept");

// A named namespace around the file: its helpers do not collide with the
// other files' of this test in a unity build (CMAKE_UNITY_BUILD, CI).
namespace controller_fuzz_test {
namespace {
const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

Ctl::State standingState(const A1& m) {
  Ctl::State s;
  s.q = nominalConfiguration(m, 0.30, nominalPosture<A1>());
  s.v.setZero();
  s.contact = {true, true, true, true};
  return s;
}

bool bounded(const A1& m, const Ctl::Output& o) {
  if (!o.allFinite()) return false;
  for (int i = 0; i < A1::nj; ++i)
    if (std::abs(o.tau_ff[i]) > m.tau_max[i] * (1 + 1e-12) || o.kp[i] < 0 || o.kd[i] < 0) return false;
  return true;
}

#ifdef NDEBUG
constexpr int kFuzzTicks = 100000;
#else
constexpr int kFuzzTicks = 4000;  // Debug + sanitizers at -O0: ~100x slower per tick
#endif
}  // namespace

TEST_CASE("heap counter: malloc, calloc and realloc are counted, not only operator new") {
  if (!quadctl_test::countsMalloc()) {
    MESSAGE("SKIPPED: AddressSanitizer owns malloc; this build counts operator new and Eigen's check only");
    return;
  }
  long n = 0;
  {
    quadctl_test::NoHeapScope scope;
    void* volatile p = std::malloc(16);
    void* volatile q = std::calloc(2, 8);
    void* volatile r = std::realloc(nullptr, 32);
    std::free(p);
    std::free(q);
    std::free(r);
    n = scope.allocations();
  }
  CHECK(n == 3);
#ifdef NDEBUG
  // Eigen's own check is compiled out here: only the malloc counter sees this.
  long eig = 0;
  {
    quadctl_test::NoHeapScope scope;
    Eigen::VectorXd v(64);
    v.setOnes();
    eig = scope.allocations();
    CHECK(v.sum() == 64.0);
  }
  CHECK(eig >= 1);
#endif
}

TEST_CASE("controller heap scope: flight phases, hold-last and damping") {
  const A1& m = a1();
  SUBCASE("trot-run: flight phases with no foot in contact") {
    auto cfg = makeControllerConfig(m);
    Ctl ctl(m, cfg);
    quadctl_bench::SyntheticTrot<A1> trot;
    Ctl::Command run;
    run.lin_vel = Vec3(0.8, 0.0, 0.0);
    run.gait = planner::GaitType::TrotRun;
    Ctl::State st;
    for (int k = 0; k < 100; ++k) {
      trot.stateAt(m, k * 0.002, st.q, st.v, st.contact);
      st.time = k * 0.002;
      ctl.tick(st, run);
    }
    int flight = 0;
    bool finite = true;
    long allocs = 0;
    {
      quadctl_test::NoHeapScope scope;
      for (int k = 100; k < 700; ++k) {
        trot.stateAt(m, k * 0.002, st.q, st.v, st.contact);
        st.time = k * 0.002;
        finite = finite && ctl.tick(st, run).allFinite();
        flight += ctl.diagnostics().wbc_ran && ctl.wholeBodyController().summary().num_contacts == 0;
      }
      allocs = scope.allocations();
    }
    CHECK(allocs == 0);
    CHECK(finite);
    CHECK(flight > 0);
  }
  SUBCASE("fault paths: hold-last, then damping with and without leg gravity, then recovery") {
    for (DampingTorque dt : {DampingTorque::LegGravity, DampingTorque::Zero}) {
      auto cfg = makeControllerConfig(m);
      cfg.safety.damping_torque = dt;
      Ctl ctl(m, cfg);
      Ctl::State s = standingState(m);
      Ctl::Command cmd;
      for (int k = 0; k < 20; ++k) ctl.tick(s, cmd);
      Ctl::State nan_state = s, tilted = s;
      nan_state.v[7] = std::nan("");
      tilted.q.segment<4>(3) = Vec4(1.0, 0.0, 0.0, 0.0);  // upside down: valid state, damping with gravity
      std::array<int, 3> modes{};
      bool ok = true;
      long allocs = 0;
      {
        quadctl_test::NoHeapScope scope;
        for (int k = 0; k < 3 * cfg.safety.hold_ticks; ++k) {
          ok = ok && bounded(m, ctl.tick(nan_state, cmd));
          ++modes[static_cast<int>(ctl.diagnostics().mode)];
        }
        for (int k = 0; k < 10; ++k) {
          ok = ok && bounded(m, ctl.tick(tilted, cmd));
          ++modes[static_cast<int>(ctl.diagnostics().mode)];
        }
        for (int k = 0; k < 3 * cfg.safety.recovery_ticks; ++k) {
          ok = ok && bounded(m, ctl.tick(s, cmd));
          ++modes[static_cast<int>(ctl.diagnostics().mode)];
        }
        allocs = scope.allocations();
      }
      CHECK(allocs == 0);
      CHECK(ok);
      CHECK(modes[static_cast<int>(SafetyMode::HoldLast)] == cfg.safety.hold_ticks);
      CHECK(modes[static_cast<int>(SafetyMode::Damping)] > 0);
      CHECK(modes[static_cast<int>(SafetyMode::Normal)] > 0);
      CHECK((ctl.diagnostics().mode == SafetyMode::Normal));
    }
  }
}

TEST_CASE("controller fuzz: random finite and non-finite states, commands and contact flags") {
  const A1& m = a1();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  auto special = [&]() {
    const double r = u01(rng);
    return r < 0.4 ? nan : r < 0.7 ? inf : r < 0.9 ? -inf : 1e300;
  };
  for (int mode = 0; mode < 2; ++mode) {
    auto cfg = makeControllerConfig(m);
    cfg.wbc.mode = mode ? wbc::WbcMode::Weighted : wbc::WbcMode::Hierarchical;
    cfg.contact_source = mode ? ContactSource::PlannedAndMeasured : ContactSource::Planned;
    Ctl ctl(m, cfg);
    const Ctl::State nominal = standingState(m);
    Ctl::State s = nominal;
    Ctl::Command cmd;
    long bad = 0, safe = 0, normal = 0, allocs = 0;
    const int ticks = kFuzzTicks / 2;
    {
      quadctl_test::NoHeapScope scope;
      for (int k = 0; k < ticks; ++k) {
        // A random walk near the nominal stance, with occasional jumps.
        if (k % 1000 == 0 || u01(rng) < 0.002) s = nominal;
        const double amp = u01(rng) < 0.05 ? 0.5 : 0.01;
        for (int i = 0; i < 3; ++i) s.q[i] += 0.1 * amp * u(rng);
        for (int i = 7; i < A1::nq; ++i) s.q[i] += amp * u(rng);
        Vec4 quat = s.q.segment<4>(3) + 0.05 * amp * Vec4(u(rng), u(rng), u(rng), u(rng));
        s.q.segment<4>(3) = quat.normalized();
        for (int i = 0; i < A1::nv; ++i) s.v[i] = 0.9 * s.v[i] + amp * u(rng);
        for (auto& c : s.contact) c = u01(rng) < 0.7;
        s.time += 0.002;
        Ctl::State in = s;
        const double r = u01(rng);
        if (r < 0.01) in.q[std::uniform_int_distribution<int>(0, A1::nq - 1)(rng)] = special();
        else if (r < 0.02) in.v[std::uniform_int_distribution<int>(0, A1::nv - 1)(rng)] = special();
        else if (r < 0.025) in.q.segment<4>(3) *= 1.0 + 0.2 * u(rng);  // not unit
        else if (r < 0.027) in.time = special();
        if (k % 200 == 0) {
          cmd = Ctl::Command();
          cmd.lin_vel = Vec3(2.0 * u(rng), 0.5 * u(rng), 0.0);
          cmd.ang_vel = Vec3(0.0, 0.0, 2.0 * u(rng));
          const double g = u01(rng);
          if (g < 0.5) cmd.gait = static_cast<planner::GaitType>(std::uniform_int_distribution<int>(-1, 6)(rng));
          if (u01(rng) < 0.1) cmd.gait = planner::GaitType::Stand;
          if (u01(rng) < 0.05) cmd.lin_vel[0] = special();
          if (u01(rng) < 0.05) cmd.ang_vel[2] = 1e9;
        }
        const auto& out = ctl.tick(in, cmd);
        bad += !bounded(m, out);
        safe += ctl.diagnostics().safe_mode;
        normal += !ctl.diagnostics().safe_mode;
      }
      allocs = scope.allocations();
    }
    MESSAGE("mode " << mode << ": " << ticks << " ticks, " << normal << " normal, " << safe << " in safe mode");
    CHECK(bad == 0);
    CHECK(allocs == 0);
    CHECK(normal > ticks / 10);  // the fuzz exercises control, not only the safe mode
    CHECK(safe > 0);
  }
}

}  // namespace controller_fuzz_test
