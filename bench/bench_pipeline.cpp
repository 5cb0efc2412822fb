// Pipeline benchmarks (control/pipeline.hpp), next to bench_wbc's:
//   BM_PipelineTick        Pipeline::tick: guards + attitude + contact
//                          estimation + kinematic-inertial KF + Controller::tick
//                          + safety, on the synthetic trot as LowStates
//   BM_ControlTick_Trot    Controller::tick alone on the same states (the
//                          same as bench_wbc's, repeated here so the two
//                          medians come from one run)
//   BM_EstimationStages    the estimation stages alone (attitude, leg
//                          kinematics, contact, KF) -- what the pipeline adds
#include <benchmark/benchmark.h>

#include <string>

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
  for (auto _ : state) {
    lowStateAt(trot, (k % 5000) * 0.002, 1000000 + k, s);
    const auto& out = p.tick(s, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
    not_active += p.mode() != control::PipelineMode::Active;
    ++k;
  }
  state.counters["not_active_ticks"] = not_active;
}
BENCHMARK(BM_PipelineTick);

static void BM_ControlTick_Trot(benchmark::State& state) {
  const A1& m = a1();
  static control::Controller<A1> ctl(m);
  quadctl_bench::SyntheticTrot<A1> trot;
  control::Controller<A1>::State st;
  control::MotionCommand cmd;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  cmd.gait = planner::GaitType::Trot;
  long k = 0;
  for (auto _ : state) {
    trot.stateAt(m, (k % 5000) * 0.002, st.q, st.v, st.contact);
    st.time = k * 0.002;
    const auto& out = ctl.tick(st, cmd);
    benchmark::DoNotOptimize(out.tau_ff.data());
    ++k;
  }
}
BENCHMARK(BM_ControlTick_Trot);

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
