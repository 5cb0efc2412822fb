// Benchmarks of quadctl::qp::Solver (Goldfarb-Idnani, heap-free).
//
//  BM_QP_ContactForce/{cold,warm}: 12 forces of 4 stance feet, SRB wrench
//    tracking Hessian G'SG + alpha I, friction pyramid |fx|,|fy| <= mu fz
//    (16 one-sided rows) and fmin <= fz <= fmax (4 two-sided rows):
//    20 rows = 24 one-sided constraints.
//  BM_QP_WbcLevel/{cold,warm}: x = [qdd (18); f (12)] = 30 variables,
//    18 equalities (floating-base dynamics 6, stance-foot accelerations 12),
//    44 rows: 12 dense two-sided torque-limit rows tau = M_j qdd + h_j - Jc_j' f,
//    12 joint-acceleration bounds, 20 friction rows.
// Each benchmark cycles through a periodic sequence of slowly drifting
// problems (as in a 500 Hz loop); "cold" disables warm starting, "warm" uses
// the previous step's active set. Counters: iterations (active-set changes
// per solve), active (active inequality rows), and the worst relative KKT
// residuals over the sequence, measured once before timing.
// GCC 12 with -march=native (AVX-512) reports false -Wmaybe-uninitialized
// and -Warray-bounds inside its own intrinsics headers for Eigen's packet
// code on unreachable paths (GCC bug 105593 and relatives).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "quadctl/qp/qp.hpp"

namespace {
using namespace quadctl::qp;

constexpr int kSeq = 64;  // problems per periodic sequence

// ---------------------------------------------------------------------------
using ForceSolver = Solver<12, 2, 20>;
void contactForce(double t, ForceSolver::ProblemType& p) {
  const double mu = 0.6, fmin = 10.0, fmax = 150.0, alpha = 1e-3;
  p.resize(12, 0, 20);
  Eigen::Matrix<double, 6, 12> G;
  const double px[4] = {0.18, 0.18, -0.18, -0.18}, py[4] = {0.13, -0.13, 0.13, -0.13};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d r(px[k] + 0.02 * std::sin(t + k), py[k] + 0.01 * std::cos(t), -0.3);
    G.block<3, 3>(0, 3 * k).setIdentity();
    Eigen::Matrix3d rx;
    rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    G.block<3, 3>(3, 3 * k) = rx;
  }
  Eigen::Matrix<double, 6, 1> w, S;
  w << 60.0 * std::sin(0.7 * t), 90.0 * std::cos(0.5 * t), 120.0 + 20.0 * std::sin(t), 5.0 * std::sin(t),
      4.0 * std::cos(1.3 * t), 1.0;
  S << 1, 1, 1, 10, 10, 10;
  p.H = G.transpose() * S.asDiagonal() * G;
  p.H.diagonal().array() += alpha;
  p.g = -G.transpose() * S.asDiagonal() * w;
  for (int k = 0; k < 4; ++k) {
    const int c = 3 * k, r0 = 5 * k;
    p.C(r0 + 0, c + 0) = 1;
    p.C(r0 + 0, c + 2) = -mu;
    p.C(r0 + 1, c + 0) = -1;
    p.C(r0 + 1, c + 2) = -mu;
    p.C(r0 + 2, c + 1) = 1;
    p.C(r0 + 2, c + 2) = -mu;
    p.C(r0 + 3, c + 1) = -1;
    p.C(r0 + 3, c + 2) = -mu;
    for (int i = 0; i < 4; ++i) p.u[r0 + i] = 0.0;
    p.C(r0 + 4, c + 2) = 1;
    p.l[r0 + 4] = fmin;
    p.u[r0 + 4] = fmax;
  }
}

// ---------------------------------------------------------------------------
using WbcSolver = Solver<30, 18, 44>;
struct WbcModel {
  Eigen::Matrix<double, 18, 18> M;
  Eigen::Matrix<double, 18, 1> h;
  Eigen::Matrix<double, 3, 18> Jcom;
  std::array<Eigen::Matrix3d, 4> Jleg;
  WbcModel() {
    std::mt19937 gen(7);
    std::normal_distribution<double> nd;
    Eigen::Matrix<double, 18, 18> B;
    for (int i = 0; i < 18; ++i)
      for (int j = 0; j < 18; ++j) B(i, j) = nd(gen);
    M = 0.05 * B * B.transpose();
    M.diagonal().head<3>().array() += 12.0;  // base mass
    M.diagonal().segment<3>(3).array() += 0.5;
    M.diagonal().tail<12>().array() += 0.05;
    for (int i = 0; i < 18; ++i) h[i] = 2.0 * nd(gen);
    h[2] += 12.0 * 9.81;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 18; ++j) Jcom(i, j) = (j < 3 ? (i == j ? 1.0 : 0.0) : 0.05 * nd(gen));
    for (auto& J : Jleg)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J(i, j) = 0.2 * nd(gen) + (i == j ? 0.2 : 0.0);
  }
};

void wbcLevel(const WbcModel& m, double t, WbcSolver::ProblemType& p) {
  const int nq = 18, n = 30;
  p.resize(n, 18, 44);
  // stance-foot Jacobians Jc (12 x 18): base part [I, -[r]x], leg part Jleg
  Eigen::Matrix<double, 12, 18> Jc = Eigen::Matrix<double, 12, 18>::Zero();
  const double px[4] = {0.18, 0.18, -0.18, -0.18}, py[4] = {0.13, -0.13, 0.13, -0.13};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d r(px[k] + 0.01 * std::sin(t), py[k], -0.3);
    Eigen::Matrix3d rx;
    rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    Jc.block<3, 3>(3 * k, 0).setIdentity();
    Jc.block<3, 3>(3 * k, 3) = -rx;
    Jc.block<3, 3>(3 * k, 6 + 3 * k) = m.Jleg[k];
  }
  // equalities: M_b qdd - Jc_b' f = -h_b ; Jc qdd = -Jdv
  p.A.block(0, 0, 6, nq) = m.M.topRows<6>();
  p.A.block(0, nq, 6, 12) = -Jc.leftCols<6>().transpose();
  p.b.head<6>() = -m.h.head<6>();
  p.A.block(6, 0, 12, nq) = Jc;
  for (int i = 0; i < 12; ++i) p.b[6 + i] = -0.5 * std::sin(t + i);
  // objective: base acceleration + CoM tracking, small regularisation
  Eigen::Matrix<double, 6, 1> ades;
  ades << 9.0 * std::sin(0.8 * t), 9.0 * std::cos(0.6 * t), 3.0 * std::sin(t), 6.0 * std::sin(1.1 * t),
      6.0 * std::cos(0.9 * t), 3.0 * std::sin(0.5 * t);
  const Eigen::Vector3d cdes(2.5 * std::cos(0.7 * t), 2.5 * std::sin(0.4 * t), 0.5);
  p.H.setZero();
  p.H.topLeftCorner(6, 6).diagonal().setConstant(10.0);
  p.H.topLeftCorner(nq, nq) += 5.0 * m.Jcom.transpose() * m.Jcom;
  p.H.diagonal().segment(6, 12).array() += 1e-2;
  p.H.diagonal().tail(12).array() += 1e-4;
  p.g.setZero();
  p.g.head(6) = -10.0 * ades;
  p.g.head(nq) -= 5.0 * m.Jcom.transpose() * cdes;
  // rows 0..11: torque limits |M_j qdd + h_j - Jc_j' f| <= tau_max (dense)
  const double tmax = 12.0;
  p.C.block(0, 0, 12, nq) = m.M.bottomRows<12>();
  p.C.block(0, nq, 12, 12) = -Jc.rightCols<12>().transpose();
  for (int i = 0; i < 12; ++i) {
    p.l[i] = -tmax - m.h[6 + i];
    p.u[i] = tmax - m.h[6 + i];
  }
  // rows 12..23: joint accelerations |qdd_j| <= 40
  for (int i = 0; i < 12; ++i) {
    p.C(12 + i, 6 + i) = 1.0;
    p.l[12 + i] = -40.0;
    p.u[12 + i] = 40.0;
  }
  // rows 24..43: friction pyramids and normal-force bounds
  const double mu = 0.6;
  for (int k = 0; k < 4; ++k) {
    const int c = nq + 3 * k, r0 = 24 + 5 * k;
    p.C(r0 + 0, c + 0) = 1;
    p.C(r0 + 0, c + 2) = -mu;
    p.C(r0 + 1, c + 0) = -1;
    p.C(r0 + 1, c + 2) = -mu;
    p.C(r0 + 2, c + 1) = 1;
    p.C(r0 + 2, c + 2) = -mu;
    p.C(r0 + 3, c + 1) = -1;
    p.C(r0 + 3, c + 2) = -mu;
    for (int i = 0; i < 4; ++i) p.u[r0 + i] = 0.0;
    p.C(r0 + 4, c + 2) = 1;
    p.l[r0 + 4] = 5.0;
    p.u[r0 + 4] = 150.0;
  }
}

template <class S>
double relKkt(const typename S::ProblemType& p, const typename S::ResultType& r) {
  // same relative measure as tests/qp: residual / (1 + magnitude of its terms)
  const double xi = r.x.template lpNorm<Eigen::Infinity>();
  double mag = 1.0 + p.H.cwiseAbs().rowwise().sum().maxCoeff() * xi + p.g.template lpNorm<Eigen::Infinity>();
  if (p.meq() > 0) mag += p.A.cwiseAbs().colwise().sum().maxCoeff() * r.y.template lpNorm<Eigen::Infinity>();
  if (p.min() > 0) mag += p.C.cwiseAbs().colwise().sum().maxCoeff() * r.z.template lpNorm<Eigen::Infinity>();
  const double dscale = 1.0 + std::max(p.A.cwiseAbs().maxCoeff(), p.C.cwiseAbs().maxCoeff()) * xi * p.n();
  return std::max(r.dual_residual / mag, r.primal_residual / dscale);
}

template <class S, class Build>
void runSequence(benchmark::State& state, bool warm, Build build) {
  auto problems = std::make_unique<std::vector<typename S::ProblemType>>(kSeq);
  for (int k = 0; k < kSeq; ++k) build(2.0 * M_PI * k / kSeq, (*problems)[k]);
  auto solver = std::make_unique<S>();
  solver->settings.warm_start = warm;
  auto r = std::make_unique<typename S::ResultType>();
  // accuracy / statistics pass (not timed)
  double worst = 0.0;
  long iters = 0, active = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < kSeq; ++k) {
      if (solver->solve((*problems)[k], *r) != Status::Optimal) {
        state.SkipWithError("QP not optimal");
        return;
      }
      if (pass == 1) {
        worst = std::max(worst, relKkt<S>((*problems)[k], *r));
        iters += r->iterations;
        active += r->num_active;
      }
    }
  int k = 0;
  for (auto _ : state) {
    const Status st = solver->solve((*problems)[k], *r);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(r->x.data());
    k = (k + 1) % kSeq;
  }
  state.counters["iterations"] = static_cast<double>(iters) / kSeq;
  state.counters["active"] = static_cast<double>(active) / kSeq;
  state.counters["kkt_rel"] = worst;
}

void BM_QP_ContactForce(benchmark::State& state) {
  runSequence<ForceSolver>(state, state.range(0) != 0, contactForce);
}
void BM_QP_WbcLevel(benchmark::State& state) {
  static const WbcModel model;
  runSequence<WbcSolver>(state, state.range(0) != 0,
                         [](double t, WbcSolver::ProblemType& p) { wbcLevel(model, t, p); });
}

BENCHMARK(BM_QP_ContactForce)->ArgName("warm")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QP_WbcLevel)->ArgName("warm")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
}  // namespace
