#pragma once
// Shared helpers of the QP tests: random problem generators, KKT checks and a
// brute-force reference solver (these may allocate; only the solver is run
// inside NoHeapScope).
//
// Eigen's own asserts (bounds checks and the EIGEN_RUNTIME_NO_MALLOC check)
// are compiled out under NDEBUG; keep them on in every build of these tests,
// so a heap allocation by Eigen inside a NoHeapScope aborts in Release too.
// This header must be included before any Eigen header in each test TU.
#include <cstdio>
#include <cstdlib>
#ifndef eigen_assert
#define eigen_assert(x)                                                                       \
  do {                                                                                        \
    if (!(x)) {                                                                               \
      std::fprintf(stderr, "eigen_assert failed: %s (%s:%d)\n", #x, __FILE__, __LINE__); \
      std::abort();                                                                           \
    }                                                                                         \
  } while (false)
#endif

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <random>
#include <vector>

#include "quadctl/qp/qp.hpp"

// The two solver shapes both test files use are compiled once, in
// test_qp_random.cpp (qp::Solver's members are all out of class).
extern template class quadctl::qp::Solver<30, 10, 60>;
extern template class quadctl::qp::Solver<4, 2, 6>;

#include <doctest/doctest.h>
#include <string>

// doctest stringifies operands with an unqualified toString(), which finds
// quadctl::qp::toString(Status) by ADL; compare statuses as strings instead.
#define QPT_STATUS(expr) std::string(::quadctl::qp::toString(expr))
#define CHECK_STATUS(expr, expected) CHECK(QPT_STATUS(expr) == QPT_STATUS(expected))
#define REQUIRE_STATUS(expr, expected) REQUIRE(QPT_STATUS(expr) == QPT_STATUS(expected))

namespace qpt {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(unsigned long long seed) : gen(seed) {}
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(gen); }
  double uniform(double a = 0.0, double b = 1.0) { return std::uniform_real_distribution<double>(a, b)(gen); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(gen); }  // [a, b]
  bool coin(double p = 0.5) { return uniform() < p; }
  MatrixXd randn(int r, int c) {
    MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = normal();
    return m;
  }
  VectorXd randn(int r) { return randn(r, 1); }
};

/// A problem in plain dynamic Eigen types (the test's side); copied into the
/// solver's bounded Problem with toProblem().
struct Dyn {
  MatrixXd H, A, C;
  VectorXd g, b, l, u;
  int n() const { return static_cast<int>(g.size()); }
  int meq() const { return static_cast<int>(b.size()); }
  int min() const { return static_cast<int>(l.size()); }
};

template <class P>
void toProblem(const Dyn& d, P& p) {
  p.resize(d.n(), d.meq(), d.min());
  p.H = d.H;
  p.g = d.g;
  if (d.meq() > 0) p.A = d.A;
  p.b = d.b;
  if (d.min() > 0) p.C = d.C;
  p.l = d.l;
  p.u = d.u;
}

/// Symmetric positive definite matrix with eigenvalues log-uniform in [lo, hi].
inline MatrixXd randomSpd(Rng& rng, int n, double lo, double hi) {
  Eigen::HouseholderQR<MatrixXd> qr(rng.randn(n, n));
  MatrixXd Q = qr.householderQ();
  VectorXd lam(n);
  for (int i = 0; i < n; ++i) lam[i] = std::exp(rng.uniform(std::log(lo), std::log(hi)));
  MatrixXd H = Q * lam.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

/// Relative KKT errors. Every residual is divided by (1 + the magnitude of the
/// terms it is made of), i.e. the test tolerance 1e-9 is relative to the data
/// and solution norms:
///   stationarity  |Hx+g+A'y+C'z|_inf / (1 + |H||x| + |g| + |A'||y| + |C'||z|)
///   primal        row residual / (1 + |row|_1 |x|_inf + |rhs|)
///   complement.   |z_i| |C_i x - bound_i| / ((1 + |z|_inf)(1 + |C_i|_1 |x|_inf + |bound_i|))
///   sign          z_i > 0 only with active[i] = +1 (finite u_i), z_i < 0 only
///                 with active[i] = -1 (finite l_i), z_i = 0 when inactive
struct Kkt {
  double stationarity = 0, primal = 0, complementarity = 0;
  bool sign_ok = true;
  double worst() const { return std::max({stationarity, primal, complementarity}); }
};

template <class P, class R>
Kkt kkt(const P& p, const R& r) {
  Kkt k;
  const int n = p.n(), meq = p.meq(), min = p.min();
  const VectorXd x = r.x;
  const double xi = x.lpNorm<Eigen::Infinity>();
  VectorXd res = p.H * x + p.g;
  double mag = 1.0 + MatrixXd(p.H).cwiseAbs().rowwise().sum().maxCoeff() * xi + p.g.template lpNorm<Eigen::Infinity>();
  if (meq > 0) {
    res += p.A.transpose() * r.y;
    mag += MatrixXd(p.A).cwiseAbs().colwise().sum().maxCoeff() * r.y.template lpNorm<Eigen::Infinity>();
  }
  if (min > 0) {
    res += p.C.transpose() * r.z;
    mag += MatrixXd(p.C).cwiseAbs().colwise().sum().maxCoeff() * r.z.template lpNorm<Eigen::Infinity>();
  }
  k.stationarity = res.lpNorm<Eigen::Infinity>() / mag;
  for (int i = 0; i < meq; ++i) {
    const double v = p.A.row(i).dot(x);
    k.primal = std::max(k.primal, std::abs(v - p.b[i]) / (1.0 + p.A.row(i).template lpNorm<1>() * xi + std::abs(p.b[i])));
  }
  const double zi = min > 0 ? r.z.template lpNorm<Eigen::Infinity>() : 0.0;
  for (int i = 0; i < min; ++i) {
    const double v = p.C.row(i).dot(x);
    const double rs = p.C.row(i).template lpNorm<1>() * xi;
    if (std::isfinite(p.l[i])) k.primal = std::max(k.primal, (p.l[i] - v) / (1.0 + rs + std::abs(p.l[i])));
    if (std::isfinite(p.u[i])) k.primal = std::max(k.primal, (v - p.u[i]) / (1.0 + rs + std::abs(p.u[i])));
    const double zv = r.z[i];
    if (zv > 0) {
      if (r.active[i] != 1 || !std::isfinite(p.u[i])) k.sign_ok = false;
      else
        k.complementarity = std::max(k.complementarity, zv * std::abs(v - p.u[i]) / ((1 + zi) * (1 + rs + std::abs(p.u[i]))));
    } else if (zv < 0) {
      if (r.active[i] != -1 || !std::isfinite(p.l[i])) k.sign_ok = false;
      else
        k.complementarity = std::max(k.complementarity, -zv * std::abs(v - p.l[i]) / ((1 + zi) * (1 + rs + std::abs(p.l[i]))));
    } else if (zv != 0.0) {
      k.sign_ok = false;  // NaN
    }
    if (r.active[i] == 0 && zv != 0.0) k.sign_ok = false;
    // an active row must be tight (checked like the primal residual)
    if (r.active[i] == 1) k.complementarity = std::max(k.complementarity, std::abs(v - p.u[i]) / (1 + rs + std::abs(p.u[i])));
    if (r.active[i] == -1) k.complementarity = std::max(k.complementarity, std::abs(v - p.l[i]) / (1 + rs + std::abs(p.l[i])));
  }
  (void)n;
  return k;
}

inline double objective(const Dyn& d, const VectorXd& x) { return 0.5 * x.dot(d.H * x) + d.g.dot(x); }

/// Brute force: every assignment of each inequality row to {inactive, at l,
/// at u} (equalities always active), KKT system solved by a complete
/// orthogonal decomposition (so singular H and dependent rows are fine: only
/// consistent systems are kept), primal-feasible candidates compared. The
/// smallest objective is the optimum of the convex QP. Returns false if no
/// feasible candidate exists (infeasible or unbounded).
inline bool bruteForce(const Dyn& d, VectorXd& xbest, double& fbest) {
  const int n = d.n(), meq = d.meq(), m = d.min();
  int total = 1;
  for (int i = 0; i < m; ++i) total *= 3;
  fbest = kInf;
  const double scale = 1.0 + d.H.cwiseAbs().maxCoeff() + d.g.cwiseAbs().maxCoeff();
  for (int code = 0; code < total; ++code) {
    int c = code;
    std::vector<int> rows, sides;
    bool skip = false;
    for (int i = 0; i < m; ++i) {
      const int s = c % 3 - 1;
      c /= 3;
      if (s == 0) continue;
      if (s < 0 && !std::isfinite(d.l[i])) skip = true;
      if (s > 0 && !std::isfinite(d.u[i])) skip = true;
      if (s > 0 && d.l[i] == d.u[i]) skip = true;  // same as s < 0
      rows.push_back(i);
      sides.push_back(s);
    }
    if (skip) continue;
    const int k = meq + static_cast<int>(rows.size());
    MatrixXd K = MatrixXd::Zero(n + k, n + k);
    VectorXd rhs = VectorXd::Zero(n + k);
    K.topLeftCorner(n, n) = d.H;
    rhs.head(n) = -d.g;
    for (int i = 0; i < meq; ++i) {
      K.block(n + i, 0, 1, n) = d.A.row(i);
      K.block(0, n + i, n, 1) = d.A.row(i).transpose();
      rhs[n + i] = d.b[i];
    }
    for (int j = 0; j < static_cast<int>(rows.size()); ++j) {
      const int i = rows[j];
      K.block(n + meq + j, 0, 1, n) = d.C.row(i);
      K.block(0, n + meq + j, n, 1) = d.C.row(i).transpose();
      rhs[n + meq + j] = sides[j] < 0 ? d.l[i] : d.u[i];
    }
    Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(K);
    const VectorXd sol = cod.solve(rhs);
    if ((K * sol - rhs).norm() > 1e-9 * scale * (1 + sol.norm())) continue;
    const VectorXd x = sol.head(n);
    bool feas = true;
    for (int i = 0; i < meq && feas; ++i) feas = std::abs(d.A.row(i).dot(x) - d.b[i]) <= 1e-9 * (1 + x.norm());
    for (int i = 0; i < m && feas; ++i) {
      const double v = d.C.row(i).dot(x);
      feas = v >= d.l[i] - 1e-9 * (1 + x.norm()) && v <= d.u[i] + 1e-9 * (1 + x.norm());
    }
    if (!feas) continue;
    const double f = objective(d, x);
    if (f < fbest) {
      fbest = f;
      xbest = x;
    }
  }
  return std::isfinite(fbest);
}

/// Random feasible problem: a feasible point xf is drawn first and every
/// constraint is built to contain it. Degenerate features by flag.
struct GenOptions {
  bool duplicates = false;  // duplicate and parallel (scaled, sign-flipped) rows
  bool zero_rows = false;   // all-zero rows
  bool equal_bounds = false;
  bool one_sided = false;
  bool tight = false;  // rows tight at xf (active at xf if the optimum is there)
  double gscale = 5.0;
  double hcond = 1e3;
};

inline Dyn randomFeasible(Rng& rng, int n, int meq, int min, const GenOptions& o, VectorXd* xf_out = nullptr) {
  Dyn d;
  d.H = randomSpd(rng, n, 1.0 / o.hcond, 1.0);
  const VectorXd xf = rng.randn(n);
  if (xf_out) *xf_out = xf;
  d.g = o.gscale * rng.randn(n);
  d.A = rng.randn(meq, n);
  if (o.duplicates && meq >= 2) d.A.row(meq - 1) = -3.0 * d.A.row(0);  // consistent parallel equality
  d.b = d.A * xf;
  d.C = rng.randn(min, n);
  d.l.resize(min);
  d.u.resize(min);
  for (int i = 0; i < min; ++i) {
    const int kind = rng.integer(0, 9);
    if (o.duplicates && i > 0 && kind <= 1) {
      const int j = rng.integer(0, i - 1);
      const double alpha = kind == 0 ? 1.0 : (rng.coin() ? 2.0 : -0.5);
      d.C.row(i) = alpha * d.C.row(j);
      double lo = alpha > 0 ? alpha * d.l[j] : alpha * d.u[j];
      double hi = alpha > 0 ? alpha * d.u[j] : alpha * d.l[j];
      if (rng.coin()) {  // different but consistent bounds
        const double v = d.C.row(i).dot(xf);
        if (std::isfinite(lo)) lo = std::min(v, lo + rng.uniform(-0.3, 0.3));
        if (std::isfinite(hi)) hi = std::max(v, hi + rng.uniform(-0.3, 0.3));
      }
      d.l[i] = lo;
      d.u[i] = hi;
      continue;
    }
    if (o.zero_rows && kind == 2) {
      d.C.row(i).setZero();
      d.l[i] = rng.coin() ? -kInf : -rng.uniform();
      d.u[i] = rng.coin() ? kInf : rng.uniform();
      if (rng.coin(0.3)) d.l[i] = d.u[i] = 0.0;
      continue;
    }
    const double v = d.C.row(i).dot(xf);
    d.l[i] = v - rng.uniform(0.0, 1.0);
    d.u[i] = v + rng.uniform(0.0, 1.0);
    if (o.tight && kind >= 7) {
      if (rng.coin())
        d.l[i] = v;
      else
        d.u[i] = v;
    }
    if (o.equal_bounds && kind == 3) d.l[i] = d.u[i] = v;
    if (o.one_sided && (kind == 4 || kind == 5)) {
      if (rng.coin())
        d.l[i] = -kInf;
      else
        d.u[i] = kInf;
    }
  }
  return d;
}

/// Problem whose optimum x* is known and is a degenerate vertex: nt > n rows
/// (nt - n more than generic) pass through x*, g is chosen so that the KKT
/// conditions hold with non-negative multipliers (some exactly zero).
inline Dyn degenerateVertex(Rng& rng, int n, int meq, int min, int nt, VectorXd& xstar) {
  Dyn d;
  d.H = randomSpd(rng, n, 1e-2, 1.0);
  xstar = rng.randn(n);
  d.A = rng.randn(meq, n);
  d.b = d.A * xstar;
  d.C = rng.randn(min, n);
  d.l.resize(min);
  d.u.resize(min);
  VectorXd grad = -d.H * xstar - d.A.transpose() * rng.randn(meq);
  for (int i = 0; i < min; ++i) {
    const double v = d.C.row(i).dot(xstar);
    if (i < nt) {
      const double lam = rng.coin(0.2) ? 0.0 : rng.uniform(0.1, 1.0);
      if (rng.coin()) {  // upper tight, z = +lam
        d.u[i] = v;
        d.l[i] = rng.coin() ? -kInf : v - rng.uniform(0.1, 1.0);
        grad -= lam * d.C.row(i).transpose();
      } else {  // lower tight, z = -lam
        d.l[i] = v;
        d.u[i] = rng.coin() ? kInf : v + rng.uniform(0.1, 1.0);
        grad += lam * d.C.row(i).transpose();
      }
    } else {
      d.l[i] = v - rng.uniform(0.1, 1.0);
      d.u[i] = v + rng.uniform(0.1, 1.0);
    }
  }
  d.g = grad;  // H x* + g + A'y + C'z = 0 with the chosen y, z
  return d;
}

}  // namespace qpt
