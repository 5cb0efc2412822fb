// Whole-body controller and full control tick on the A1 (Google Benchmark).
//   BM_RobotTerms          computeAllTerms: one FK pass, CRBA, RNEA, foot/CoM Jacobians and drifts
//   BM_WbcStance4          robot terms + Table 3 tasks + hierarchy + eq. 32, four feet
//   BM_WbcTrot             the same, two stance feet (a trot pair)
//   BM_WbcTrot_Limits      trot with references beyond the limits (QP path)
//   BM_WbcTrot_Weighted    trot, weighted mode (one QP)
//   BM_ControlTick_Trot    Controller::tick: planner + WBC + joint commands,
//                          replaying a synthetic trot (the planner trotting)
//   BM_ControlTick_Trot_Go2  the same on the Go2 (models/go2/go2.urdf, its
//                          derived configuration, the trot at its standing height)
//   BM_ControlTick_Stand   Controller::tick standing on four feet
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "quadctl/control/instantiate.hpp"
#include "quadctl/io/urdf.hpp"
#include "synthetic_trot.hpp"

// The stack itself is compiled once, in a1_stack.cpp (same flags).
QUADCTL_EXTERN_CONTROL_STACK(4, 3)

using namespace quadctl;
using A1 = Model<4, 3>;

namespace {

const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

struct WbcFixture {
  A1::ConfigVector q;
  A1::TangentVector v;
  wbc::WbcReference<4> ref;
  Data<A1> d;

  WbcFixture(const std::array<bool, 4>& stance, double scale) {
    const A1& m = a1();
    quadctl_bench::SyntheticTrot<A1> trot;
    std::array<bool, 4> c;
    trot.stateAt(m, 0.05, q, v, c);
    computeAllTerms(m, d, q, v);
    ref.com_pos = d.com + scale * Vec3(0.01, -0.01, 0.01);
    ref.com_vel = Vec3(0.3, 0.0, 0.0);
    ref.R = d.oMb.R * expSO3(scale * Vec3(0.02, -0.03, 0.01));
    ref.omega = scale * Vec3(0.1, 0.0, 0.1);
    ref.stance = stance;
    int nc = 0;
    for (bool b : stance) nc += b;
    for (int l = 0; l < 4; ++l) {
      ref.foot_pos[l] = d.foot_pos[l] + scale * Vec3(0.01, 0.0, 0.02);
      ref.foot_vel[l] = scale * Vec3(0.5, 0.0, 0.2);
      ref.force[l] = stance[l] ? Vec3(scale * 3.0, 0.0, m.totalMass() * 9.81 / nc) : Vec3::Zero();
    }
  }
};

void runWbc(benchmark::State& state, const std::array<bool, 4>& stance, double scale, wbc::WbcMode mode) {
  const A1& m = a1();
  WbcFixture f(stance, scale);
  static wbc::WholeBodyController<A1> w(m);
  w.config().mode = mode;
  int qps = 0;
  for (auto _ : state) {
    computeAllTerms(m, f.d, f.q, f.v);
    const auto& s = w.solve(f.d, f.q, f.v, f.ref);
    benchmark::DoNotOptimize(s.tau.data());
    qps = w.summary().qp_solves;
  }
  if (!w.solution().success) state.SkipWithError("WBC failed");
  state.counters["qp_solves"] = qps;
  state.counters["variables"] = w.summary().num_variables;
}

}  // namespace

static void BM_RobotTerms(benchmark::State& state) {
  const A1& m = a1();
  WbcFixture f({true, true, true, true}, 1.0);
  for (auto _ : state) {
    computeAllTerms(m, f.d, f.q, f.v);
    benchmark::DoNotOptimize(f.d.M.data());
  }
}
BENCHMARK(BM_RobotTerms);

static void BM_WbcStance4(benchmark::State& state) {
  runWbc(state, {true, true, true, true}, 1.0, wbc::WbcMode::Hierarchical);
}
BENCHMARK(BM_WbcStance4);

static void BM_WbcTrot(benchmark::State& state) {
  runWbc(state, {true, false, false, true}, 1.0, wbc::WbcMode::Hierarchical);
}
BENCHMARK(BM_WbcTrot);

static void BM_WbcTrot_Limits(benchmark::State& state) {
  runWbc(state, {true, false, false, true}, 40.0, wbc::WbcMode::Hierarchical);
}
BENCHMARK(BM_WbcTrot_Limits);

static void BM_WbcStance4_Limits(benchmark::State& state) {
  runWbc(state, {true, true, true, true}, 40.0, wbc::WbcMode::Hierarchical);
}
BENCHMARK(BM_WbcStance4_Limits);

static void BM_WbcTrot_Weighted(benchmark::State& state) {
  runWbc(state, {true, false, false, true}, 1.0, wbc::WbcMode::Weighted);
}
BENCHMARK(BM_WbcTrot_Weighted);

static void BM_WbcStance4_Weighted(benchmark::State& state) {
  runWbc(state, {true, true, true, true}, 1.0, wbc::WbcMode::Weighted);
}
BENCHMARK(BM_WbcStance4_Weighted);

static void BM_ControlTick_Trot(benchmark::State& state) {
  const A1& m = a1();
  static control::Controller<A1> ctl(m);
  quadctl_bench::SyntheticTrot<A1> trot;
  control::Controller<A1>::State st;
  control::MotionCommand cmd;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  cmd.gait = planner::GaitType::Trot;
  long k = 0;
  int safe = 0;
  for (auto _ : state) {
    trot.stateAt(m, (k % 5000) * 0.002, st.q, st.v, st.contact);  // 10 s loop
    st.time = k * 0.002;
    const auto& out = ctl.tick(st, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
    safe += ctl.diagnostics().safe_mode;
    ++k;
  }
  state.counters["safe_mode_ticks"] = safe;
}
BENCHMARK(BM_ControlTick_Trot);

static void BM_ControlTick_Trot_Go2(benchmark::State& state) {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/go2/go2.urdf").model;
  static control::Controller<A1> ctl(m);
  quadctl_bench::SyntheticTrot<A1> trot;
  trot.height = ctl.config().base_height;
  trot.nominal = ctl.config().q_nominal.head<3>();
  control::Controller<A1>::State st;
  control::MotionCommand cmd;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  cmd.gait = planner::GaitType::Trot;
  long k = 0;
  int safe = 0;
  for (auto _ : state) {
    trot.stateAt(m, (k % 5000) * 0.002, st.q, st.v, st.contact);  // 10 s loop
    st.time = k * 0.002;
    const auto& out = ctl.tick(st, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
    safe += ctl.diagnostics().safe_mode;
    ++k;
  }
  state.counters["safe_mode_ticks"] = safe;
}
BENCHMARK(BM_ControlTick_Trot_Go2);

static void BM_ControlTick_Stand(benchmark::State& state) {
  const A1& m = a1();
  static control::Controller<A1> ctl(m);
  control::Controller<A1>::State st;
  st.q = control::nominalConfiguration(m, 0.30, control::nominalPosture<A1>());
  st.contact = {true, true, true, true};
  control::MotionCommand cmd;
  long k = 0;
  for (auto _ : state) {
    st.time = k++ * 0.002;
    const auto& out = ctl.tick(st, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
  }
}
BENCHMARK(BM_ControlTick_Stand);
