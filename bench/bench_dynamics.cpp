// Rigid-body algorithms on the A1 (models/a1/a1.urdf) at random states.
#include <benchmark/benchmark.h>
#include <random>
#include <vector>
#include "quadctl/dynamics/dynamics.hpp"
#include "quadctl/io/urdf.hpp"

using namespace quadctl;
using A1 = Model<4, 3>;

namespace {

struct States {
  A1 model;
  std::vector<A1::ConfigVector> q;
  std::vector<A1::TangentVector> v, a;
  States() : model(loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 256; ++k) {
      A1::ConfigVector qk = neutralConfiguration(model);
      qk.head<3>() = Vec3(u(rng), u(rng), 0.3);
      setBaseQuaternion<A1>(qk, Quat(Eigen::AngleAxisd(u(rng), Vec3(u(rng), u(rng), u(rng)).normalized())));
      for (int i = 0; i < A1::nj; ++i) qk[7 + i] = u(rng);
      A1::TangentVector vk, ak;
      for (int i = 0; i < A1::nv; ++i) vk[i] = 2 * u(rng), ak[i] = 5 * u(rng);
      q.push_back(qk);
      v.push_back(vk);
      a.push_back(ak);
    }
  }
};
const States& states() {
  static const States s;
  return s;
}

template <class F>
void run(benchmark::State& st, F&& f) {
  const States& s = states();
  static Data<A1> d;
  std::size_t k = 0;
  for (auto _ : st) {
    f(s, d, k & 255);
    ++k;
    benchmark::ClobberMemory();
  }
}

}  // namespace

static void BM_ForwardKinematics(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    forwardKinematics(s.model, d, s.q[k], s.v[k]);
    benchmark::DoNotOptimize(d.foot_pos[3]);
  });
}
static void BM_FootJacobians(benchmark::State& st) {  // FK(q, v) + 4 Jacobians + 4 Jdot v
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    forwardKinematics(s.model, d, s.q[k], s.v[k]);
    computeFootJacobians(s.model, d);
    computeFootJdotV(s.model, d, s.v[k]);
    benchmark::DoNotOptimize(d.foot_Jdotv[3]);
  });
}
static void BM_RNEA(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    benchmark::DoNotOptimize(rnea(s.model, d, s.q[k], s.v[k], s.a[k]));
  });
}
static void BM_CRBA(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) { benchmark::DoNotOptimize(crba(s.model, d, s.q[k])); });
}
static void BM_NonlinearEffects(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    benchmark::DoNotOptimize(nonLinearEffects(s.model, d, s.q[k], s.v[k]));
  });
}
static void BM_CoMJacobian(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    forwardKinematics(s.model, d, s.q[k]);
    benchmark::DoNotOptimize(comJacobian(s.model, d));
  });
}
// Everything a WBC tick needs: M, h, 4 foot Jacobians, 4 Jdot v.
static void BM_WbcTerms(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    nonLinearEffects(s.model, d, s.q[k], s.v[k]);  // leaves FK(q, v) in d
    crbaFromKinematics(s.model, d);
    computeFootJacobians(s.model, d);
    computeFootJdotV(s.model, d, s.v[k]);
    benchmark::DoNotOptimize(d.M);
  });
}
BENCHMARK(BM_ForwardKinematics);
BENCHMARK(BM_FootJacobians);
BENCHMARK(BM_RNEA);
BENCHMARK(BM_CRBA);
BENCHMARK(BM_NonlinearEffects);
BENCHMARK(BM_CoMJacobian);
// computeAllTerms: the above plus CoM, its Jacobian and Jdot v.
static void BM_AllTerms(benchmark::State& st) {
  run(st, [](const States& s, Data<A1>& d, std::size_t k) {
    computeAllTerms(s.model, d, s.q[k], s.v[k]);
    benchmark::DoNotOptimize(d.M);
  });
}
BENCHMARK(BM_WbcTerms);
BENCHMARK(BM_AllTerms);
