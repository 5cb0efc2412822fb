// tick_replay: a deterministic replay of the full control tick on a
// synthetic trotting state sequence of the A1 (synthetic_trot.hpp: base pose
// and joints varying smoothly, contact flags from the trot pairs) with the
// operator commanding a 0.3 m/s trot. Prints per-stage mean, median, p99 and
// maximum wall time (us, from the Controller's own diagnostics, i.e.
// std::chrono::steady_clock) as JSON, plus how many ticks needed a QP.
//
//   tick_replay [ticks=20000] [warmup=200] [mode=hierarchical|weighted]
// The warm-up ticks (first touches of the code and data) are not counted.
// "total_thread_cpu" is the same tick timed with the thread's CPU clock
// (CLOCK_THREAD_CPUTIME_ID, read outside the tick): on a shared machine its
// maximum is the algorithm's worst case, while the steady_clock maximum also
// contains preemption by other processes.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "quadctl/control/instantiate.hpp"
#include "quadctl/io/urdf.hpp"
#include "synthetic_trot.hpp"

// The stack itself is compiled once, in a1_stack.cpp (same flags).
QUADCTL_EXTERN_CONTROL_STACK(4, 3)

using namespace quadctl;
using A1 = Model<4, 3>;

int main(int argc, char** argv) {
  const long ticks = argc > 1 ? std::atol(argv[1]) : 20000;
  const long warmup = argc > 2 ? std::atol(argv[2]) : 200;
  const bool weighted = argc > 3 && std::strcmp(argv[3], "weighted") == 0;
  const A1 model = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  auto cfg = control::makeControllerConfig(model);
  if (weighted) cfg.wbc.mode = wbc::WbcMode::Weighted;
  static control::Controller<A1> ctl(model, cfg);  // large: not on the stack
  quadctl_bench::SyntheticTrot<A1> trot;
  control::Controller<A1>::State st;
  control::MotionCommand cmd;
  cmd.lin_vel = Vec3(0.3, 0.0, 0.0);
  cmd.gait = planner::GaitType::Trot;

  constexpr int S = control::kStageCount;
  std::vector<std::vector<double>> t(S + 1);  // + thread CPU time of the tick
  for (auto& v : t) v.reserve(static_cast<size_t>(ticks));
  long qp_ticks = 0, safe_ticks = 0, backtracks = 0, worst_tick = -1;
  double worst_cpu = -1.0;
  std::vector<double> cpu_qp, cpu_no_qp;  // thread CPU time, ticks with / without a level QP
  cpu_qp.reserve(static_cast<size_t>(ticks));
  cpu_no_qp.reserve(static_cast<size_t>(ticks));
  long stance_hist[5] = {0, 0, 0, 0, 0};
  for (long k = 0; k < warmup + ticks; ++k) {
    const double time = 0.002 * static_cast<double>(k);
    trot.stateAt(model, time, st.q, st.v, st.contact);
    st.time = time;
    timespec c0, c1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    ctl.tick(st, cmd);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    if (k < warmup) continue;
    const auto& dg = ctl.diagnostics();
    for (int s = 0; s < S; ++s) t[s].push_back(dg.stage_us[s]);
    t[S].push_back(1e6 * static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-3 * static_cast<double>(c1.tv_nsec - c0.tv_nsec));
    const double cpu = t[S].back();
    if (cpu > worst_cpu) {
      worst_cpu = cpu;
      worst_tick = k;
    }
    (dg.wbc.qp_solves > 0 ? cpu_qp : cpu_no_qp).push_back(cpu);
    qp_ticks += dg.wbc.qp_solves > 0;
    backtracks += dg.wbc.backtracks;
    safe_ticks += dg.safe_mode;
    ++stance_hist[dg.wbc.num_contacts];
  }
  std::printf("{\n  \"program\": \"tick_replay\",\n  \"mode\": \"%s\",\n  \"ticks\": %ld,\n  \"warmup\": %ld,\n",
              weighted ? "weighted" : "hierarchical", ticks, warmup);
  std::printf("  \"ticks_with_qp\": %ld,\n  \"backtracks\": %ld,\n  \"safe_mode_ticks\": %ld,\n", qp_ticks, backtracks,
              safe_ticks);
  auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("  \"worst_tick\": %ld,\n  \"median_thread_cpu_with_qp\": %.3f,\n  \"median_thread_cpu_without_qp\": %.3f,\n",
              worst_tick, median(cpu_qp), median(cpu_no_qp));
  std::printf("  \"stance_feet_histogram\": [%ld, %ld, %ld, %ld, %ld],\n", stance_hist[0], stance_hist[1],
              stance_hist[2], stance_hist[3], stance_hist[4]);
  std::printf("  \"stages_us\": {\n");
  for (int s = 0; s <= S; ++s) {
    std::vector<double>& v = t[s];
    double mean = 0.0;
    for (double x : v) mean += x;
    mean /= std::max<size_t>(1, v.size());
    std::sort(v.begin(), v.end());
    const double med = v.empty() ? 0.0 : v[v.size() / 2];
    const double p99 = v.empty() ? 0.0 : v[std::min(v.size() - 1, v.size() * 99 / 100)];
    const double p999 = v.empty() ? 0.0 : v[std::min(v.size() - 1, v.size() * 999 / 1000)];
    const double mx = v.empty() ? 0.0 : v.back();
    std::printf("    \"%s\": {\"mean\": %.3f, \"median\": %.3f, \"p99\": %.3f, \"p99.9\": %.3f, \"max\": %.3f}%s\n",
                s < S ? control::toString(static_cast<control::Stage>(s)) : "total_thread_cpu", mean, med, p99, p999, mx,
                s < S ? "," : "");
  }
  std::printf("  }\n}\n");
  return safe_ticks == 0 ? 0 : 1;
}
