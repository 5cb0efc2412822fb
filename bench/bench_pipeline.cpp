// Pipeline benchmarks (control/pipeline.hpp), next to bench_wbc's:
//   BM_PipelineTick        Pipeline::tick: guards + attitude + contact
//                          estimation + kinematic-inertial KF + Controller::tick
//                          + safety, on the synthetic trot as LowStates
//   BM_ControlTick_Trot    Controller::tick alone on the synthetic trot's
//                          states (the same as bench_wbc's, repeated here so
//                          the medians come from one run)
//   BM_ControlTick_Estimated  Controller::tick alone on the states the
//                          Pipeline's estimator makes of the same LowStates
//                          (recorded once): the Controller's work in
//                          BM_PipelineTick
//   BM_EstimationStages    the estimation stages alone (attitude, leg
//                          kinematics, contact, KF) -- what the pipeline adds
// BM_PipelineTick - BM_ControlTick_Trot is NOT the pipeline's cost: the
// synthetic trot moves the joints without keeping the stance feet still, so
// leg odometry disagrees with the trot's base motion and the estimated state
// is another state. The Controller then re-anchors its reference on 10-40 %
// of the ticks (vs < 1 %), hits the friction and torque limits more often
// and solves more level QPs (counters reanchored, wbc_qp_solves). Callgrind
// on these loops (3000 ticks, -O3): Controller::tick 262k instructions on
// the synthetic states, 279k on the estimated ones, Pipeline::tick 299k. Compare
// BM_PipelineTick with BM_ControlTick_Estimated. The counters are per-tick
// means of the Controller's diagnostics (stage *_us: wall time).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "quadctl/control/instantiate.hpp"
#include "quadctl/control/pipeline.hpp"
#include "quadctl/io/urdf.hpp"
#include "synthetic_trot.hpp"

QUADCTL_EXTERN_CONTROL_STACK(4, 3)

using namespace quadctl;
using A1 = Model<4, 3>;
using Pipe = control::Pipeline<A1>;

namespace {

const A1& a1() {
  static const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  return m;
}

/// The synthetic trot as the robot would report it.
void lowStateAt(const quadctl_bench::SyntheticTrot<A1>& trot, double t, std::uint64_t seq, Pipe::LowState& s) {
  A1::ConfigVector q;
  A1::TangentVector v;
  std::array<bool, 4> c;
  trot.stateAt(a1(), t, q, v, c);
  s.sequence = seq;
  s.time = t;
  s.q = q.tail<12>();
  s.dq = v.tail<12>();
  s.quat = q.segment<4>(3);
  const Mat3 R = Quat(s.quat[3], s.quat[0], s.quat[1], s.quat[2]).toRotationMatrix();
  s.gyro = R.transpose() * v.segment<3>(3);
  s.accel = R.transpose() * Vec3(0, 0, 9.81);
  for (int l = 0; l < 4; ++l) s.foot_force[l] = c[l] ? 60.0 : 0.0;
}

/// A pipeline brought to Active (stand-up through the posture PD) on a still robot.
Pipe& activePipeline() {
  static Pipe p(a1());
  static bool init = false;
  if (!init) {
    Pipe::LowState s;
    s.q = control::nominalPosture<A1>();
    for (int l = 0; l < 4; ++l) s.foot_force[l] = 30.0;
    control::MotionCommand stand;
    stand.gait = planner::GaitType::Stand;
    for (int k = 0; k < 3000 && p.mode() != control::PipelineMode::Active; ++k) {
      if (p.mode() == control::PipelineMode::Passive) p.requestStandUp();
      p.tick(s, stand);
      ++s.sequence;
      s.time += 0.002;
    }
    init = true;
  }
  return p;
}

/// The states the Pipeline's estimator makes of the LowStates BM_PipelineTick
/// feeds (a fresh Pipeline, stood up like activePipeline()), 5000 ticks.
const std::vector<control::Controller<A1>::State>& estimatedStates() {
  static std::vector<control::Controller<A1>::State> states;
  if (states.empty()) {
    auto p = std::make_unique<Pipe>(a1());  // ~0.5 MB: not on the stack
    Pipe::LowState s;
    s.q = control::nominalPosture<A1>();
    for (int l = 0; l < 4; ++l) s.foot_force[l] = 30.0;
    control::MotionCommand stand;
    stand.gait = planner::GaitType::Stand;
    for (int k = 0; k < 3000 && p->mode() != control::PipelineMode::Active; ++k) {
      if (p->mode() == control::PipelineMode::Passive) p->requestStandUp();
      p->tick(s, stand);
      ++s.sequence;
      s.time += 0.002;
    }
    quadctl_bench::SyntheticTrot<A1> trot;
    control::MotionCommand cmd;
    cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
    cmd.gait = planner::GaitType::Trot;
    states.resize(5000);
    for (int k = 0; k < 5000; ++k) {
      lowStateAt(trot, k * 0.002, 1000000 + k, s);
      p->tick(s, cmd);
      auto& st = states[k];
      st.q = p->stateEstimator().q();
      st.v = p->stateEstimator().v();
      for (int l = 0; l < 4; ++l) {
        st.contact[l] = p->diagnostics().contact[l].contact;
        st.swing_extension[l] = p->diagnostics().contact[l].extension;
      }
    }
  }
  return states;
}

/// Per-tick means of what the Controller did (its Diagnostics), as counters:
/// the QP work explains differences in cost between the benchmarks.
struct TickStats {
  double ticks = 0, qp_solves = 0, qp_iterations = 0, backtracks = 0, levels = 0, contacts = 0, relaxed = 0,
         planner_qp_iterations = 0, safe_mode = 0, reanchored = 0, wbc_us = 0, planner_us = 0, terms_us = 0;
  void add(const control::Diagnostics<4>& d) {
    ticks += 1;
    qp_solves += d.wbc.qp_solves;
    qp_iterations += d.wbc.qp_iterations;
    backtracks += d.wbc.backtracks;
    levels += d.wbc.num_levels;
    contacts += d.wbc.num_contacts;
    relaxed += d.wbc.hard_relaxed;
    planner_qp_iterations += d.planner.qp_iterations;
    safe_mode += d.safe_mode;
    reanchored += d.planner.reference_reanchored;
    wbc_us += d.stage_us[static_cast<int>(control::Stage::Wbc)];
    planner_us += d.stage_us[static_cast<int>(control::Stage::Planner)];
    terms_us += d.stage_us[static_cast<int>(control::Stage::RobotTerms)];
  }
  void report(benchmark::State& state) const {
    const double n = ticks > 0 ? ticks : 1;
    state.counters["wbc_qp_solves"] = qp_solves / n;
    state.counters["wbc_qp_iters"] = qp_iterations / n;
    state.counters["wbc_backtracks"] = backtracks / n;
    state.counters["wbc_levels"] = levels / n;
    state.counters["wbc_contacts"] = contacts / n;
    state.counters["wbc_relaxed"] = relaxed / n;
    state.counters["planner_qp_iters"] = planner_qp_iterations / n;
    state.counters["safe_mode"] = safe_mode / n;
    state.counters["reanchored"] = reanchored / n;
    state.counters["wbc_us"] = wbc_us / n;
    state.counters["planner_us"] = planner_us / n;
    state.counters["terms_us"] = terms_us / n;
  }
};

}  // namespace

static void BM_PipelineTick(benchmark::State& state) {
  Pipe& p = activePipeline();
  quadctl_bench::SyntheticTrot<A1> trot;
  Pipe::LowState s;
  control::MotionCommand cmd;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  cmd.gait = planner::GaitType::Trot;
  long k = 0;
  int not_active = 0;
  TickStats stats;
  for (auto _ : state) {
    lowStateAt(trot, (k % 5000) * 0.002, 1000000 + k, s);
    const auto& out = p.tick(s, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
    not_active += p.mode() != control::PipelineMode::Active;
    stats.add(p.controller().diagnostics());
    ++k;
  }
  state.counters["not_active_ticks"] = not_active;
  stats.report(state);
}
BENCHMARK(BM_PipelineTick);

// The Controller alone, commanded a 0.3 m/s trot; `fill(k, st)` supplies
// tick k's state (the two baselines differ only there).
template <class Fill>
static void runControlTicks(benchmark::State& state, control::Controller<A1>& ctl, Fill fill) {
  control::Controller<A1>::State st;
  control::MotionCommand cmd;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  cmd.gait = planner::GaitType::Trot;
  long k = 0;
  TickStats stats;
  for (auto _ : state) {
    fill(k, st);
    st.time = k * 0.002;
    const auto& out = ctl.tick(st, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
    stats.add(ctl.diagnostics());
    ++k;
  }
  stats.report(state);
}

static void BM_ControlTick_Trot(benchmark::State& state) {
  const A1& m = a1();
  static control::Controller<A1> ctl(m);
  quadctl_bench::SyntheticTrot<A1> trot;
  runControlTicks(state, ctl, [&](long k, control::Controller<A1>::State& st) {
    trot.stateAt(m, (k % 5000) * 0.002, st.q, st.v, st.contact);
  });
}
BENCHMARK(BM_ControlTick_Trot);

static void BM_ControlTick_Estimated(benchmark::State& state) {
  const auto& states = estimatedStates();
  static control::Controller<A1> ctl(a1());
  runControlTicks(state, ctl, [&](long k, control::Controller<A1>::State& st) {
    st = states[static_cast<std::size_t>(k % 5000)];
  });
}
BENCHMARK(BM_ControlTick_Estimated);

static void BM_EstimationStages(benchmark::State& state) {
  const A1& m = a1();
  estimation::BaseStateParams<4> bp;
  bp.kf.ground_height = m.foot_radius;
  estimation::BaseStateEstimator<A1> est(m, bp);
  estimation::ContactEstimator<4> ce;
  estimation::ContactEstimator<4>::Inputs in{};
  quadctl_bench::SyntheticTrot<A1> trot;
  Pipe::LowState s;
  long k = 0;
  for (auto _ : state) {
    const double t = (k % 5000) * 0.002;
    lowStateAt(trot, t, k, s);
    est.attitude(s.quat, true, s.gyro, s.accel, 0.002);
    est.kinematics(s.q, s.dq, 0.002);
    for (int l = 0; l < 4; ++l) {
      double th = t / trot.period + trot.offset(l);
      th -= std::floor(th);
      in[l].planned_stance = th >= 0.5;
      in[l].phase = 2.0 * (th >= 0.5 ? th - 0.5 : th);
      in[l].scheduled = true;
      in[l].force = s.foot_force[l];
      in[l].height = est.footHeight(l);
      in[l].speed = est.footSpeed(l);
    }
    const auto& e = ce.update(in, 0.002);
    std::array<bool, 4> c{};
    for (int l = 0; l < 4; ++l) c[l] = e[l].contact;
    est.correct(c, 0.002);
    benchmark::DoNotOptimize(est.q().data());
    ++k;
  }
}
BENCHMARK(BM_EstimationStages);
