// Planner tick cost: gait + body reference + footholds + swing + contact-force QP.
//
// A closed-loop run on the SRB simulator is recorded first (measured states
// of 2000 ticks, after 2 s in the gait); the benchmark then replays those
// states into a copy of the planner taken at the start of the recording, so
// every timed call is a real tick of the steady gait and nothing but
// MotionPlanner::update() is timed (the copy back every 2000 ticks is
// amortised, < 1 % of the time).
// GCC 12 with -O3 -march=native (AVX-512) reports a false -Wmaybe-uninitialized
// inside Eigen's GEMV kernels as inlined into the QP solver; not a real read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "quadctl/planner/planner_all.hpp"
#include "quadctl/planner/srb_simulator.hpp"

using namespace quadctl;
using namespace quadctl::planner;

namespace {
struct Recording {
  PlannerParams<4> params;
  std::unique_ptr<MotionPlanner<4>> start, planner;
  std::vector<MeasuredState<4>> states;
  MotionCommand cmd;

  Recording(GaitType g, double v, int n = 2000) {
    SrbSimulator<4> sim(params.force.body);
    std::array<Vec3, 4> feet;
    for (int i = 0; i < 4; ++i) feet[i] = Vec3(params.foothold.hip_offset[i].x(), params.foothold.hip_offset[i].y(), 0.0);
    sim.reset(Vec3(0, 0, params.body.nominal_height), Mat3::Identity(), feet);
    auto p = std::make_unique<MotionPlanner<4>>(params);
    p->reset(sim.measured());
    cmd.gait = g;
    cmd.lin_vel = Vec3(v, 0.0, 0.0);
    auto step = [&] {
      const MeasuredState<4> m = sim.measured();
      const auto& out = p->update(m, cmd);
      sim.step(params.dt, out.stance, out.foot_pos, out.force);
      return m;
    };
    for (int k = 0; k < 1000; ++k) step();
    start = std::make_unique<MotionPlanner<4>>(*p);
    for (int k = 0; k < n; ++k) states.push_back(step());
    planner = std::make_unique<MotionPlanner<4>>(*start);
  }
};

void tickBench(benchmark::State& state, GaitType g, double v) {
  Recording rec(g, v);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& out = rec.planner->update(rec.states[k], rec.cmd);
    benchmark::DoNotOptimize(out.force[0].data());
    if (++k == rec.states.size()) {
      k = 0;
      *rec.planner = *rec.start;
    }
  }
}

// The contact-force QP alone on the recorded states (its share of the tick).
void forceBench(benchmark::State& state, GaitType g, double v) {
  Recording rec(g, v);
  ContactForcePlanner<4> cf(rec.params.force);
  std::vector<BodyReferenceState> refs;
  std::vector<std::array<bool, 4>> stance;
  MotionPlanner<4> p(*rec.start);
  for (const auto& m : rec.states) {
    const auto& out = p.update(m, rec.cmd);
    refs.push_back(p.bodyReference().state());
    stance.push_back(out.stance);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& r = cf.compute(rec.states[k], refs[k], stance[k], rec.params.dt);
    benchmark::DoNotOptimize(r.force[0].data());
    if (++k == rec.states.size()) k = 0;
  }
}
}  // namespace

static void BM_ContactForceTrot(benchmark::State& s) { forceBench(s, GaitType::Trot, 0.5); }
static void BM_ContactForceStand(benchmark::State& s) { forceBench(s, GaitType::Stand, 0.0); }
BENCHMARK(BM_ContactForceTrot);
BENCHMARK(BM_ContactForceStand);

static void BM_PlannerTick(benchmark::State& s) { tickBench(s, GaitType::Trot, 0.5); }
static void BM_PlannerTickStand(benchmark::State& s) { tickBench(s, GaitType::Stand, 0.0); }
static void BM_PlannerTickTrotRun(benchmark::State& s) { tickBench(s, GaitType::TrotRun, 1.2); }
BENCHMARK(BM_PlannerTick);
BENCHMARK(BM_PlannerTickStand);
BENCHMARK(BM_PlannerTickTrotRun);
