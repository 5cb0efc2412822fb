// QP solver tests: infeasibility, invalid input, warm start, semidefinite and
// rank-deficient Hessians (regularisation effect), heap freedom, iteration cap.
#include "qp_test_common.hpp"

#include "alloc_counter.hpp"

#include <doctest/doctest.h>

#include <memory>

using namespace quadctl::qp;
using qpt::Dyn;
using qpt::kInf;
using qpt::MatrixXd;
using qpt::VectorXd;

namespace {

using Small = Solver<6, 4, 8>;

// Contact-force-like QP: 12 forces of 4 stance feet, wrench tracking
//   min |G f - w|^2_S + alpha |f|^2, friction pyramid |fx|,|fy| <= mu fz,
//   fmin <= fz <= fmax (5 rows per foot: 4 one-sided + 1 two-sided).
using Force = Solver<12, 0, 20>;
void contactForceProblem(double time, Force::ProblemType& p) {
  const double mu = 0.6, fmin = 10.0, fmax = 150.0, alpha = 1e-3;
  p.resize(12, 0, 20);
  Eigen::Matrix<double, 6, 12> G;
  const double px[4] = {0.18, 0.18, -0.18, -0.18}, py[4] = {0.13, -0.13, 0.13, -0.13};
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector3d r(px[k] + 0.02 * std::sin(time + k), py[k], -0.3);
    G.block<3, 3>(0, 3 * k).setIdentity();
    Eigen::Matrix3d rx;
    rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    G.block<3, 3>(3, 3 * k) = rx;
  }
  Eigen::Matrix<double, 6, 1> w, S;
  // Desired wrench: weight plus a drifting lateral push (saturates friction).
  w << 60.0 * std::sin(0.7 * time), 90.0 * std::cos(0.5 * time), 120.0 + 20.0 * std::sin(time), 5.0 * std::sin(time),
      4.0 * std::cos(1.3 * time), 1.0;
  S << 1, 1, 1, 10, 10, 10;
  p.H = G.transpose() * S.asDiagonal() * G;
  p.H.diagonal().array() += alpha;
  p.g = -G.transpose() * S.asDiagonal() * w;
  for (int k = 0; k < 4; ++k) {
    const int c = 3 * k, r0 = 5 * k;
    p.C(r0 + 0, c + 0) = 1;
    p.C(r0 + 0, c + 2) = -mu;  // fx - mu fz <= 0
    p.C(r0 + 1, c + 0) = -1;
    p.C(r0 + 1, c + 2) = -mu;  // -fx - mu fz <= 0
    p.C(r0 + 2, c + 1) = 1;
    p.C(r0 + 2, c + 2) = -mu;
    p.C(r0 + 3, c + 1) = -1;
    p.C(r0 + 3, c + 2) = -mu;
    for (int i = 0; i < 4; ++i) p.u[r0 + i] = 0.0;
    p.C(r0 + 4, c + 2) = 1;  // fmin <= fz <= fmax
    p.l[r0 + 4] = fmin;
    p.u[r0 + 4] = fmax;
  }
}

// WBC-level-like QP (30 variables, 18 equalities, 44 rows) from random data.
using Wbc = Solver<30, 18, 44>;
Dyn wbcLevel(qpt::Rng& rng) {
  Dyn d;
  const int n = 30, meq = 18, min = 44;
  const MatrixXd T = rng.randn(24, n);
  d.H = T.transpose() * T + 1e-3 * MatrixXd::Identity(n, n);
  d.g = -T.transpose() * (5.0 * rng.randn(24));
  const VectorXd xf = rng.randn(n);
  d.A = rng.randn(meq, n);
  d.b = d.A * xf;
  d.C = rng.randn(min, n);
  d.l = d.C * xf - VectorXd::Constant(min, 0.5);
  d.u = d.C * xf + VectorXd::Constant(min, 0.5);
  return d;
}

template <class S>
Status solveDyn(S& s, const Dyn& d, typename S::ResultType& r) {
  auto p = std::make_unique<typename S::ProblemType>();
  qpt::toProblem(d, *p);
  return s.solve(*p, r);
}

Dyn tiny(int n, int meq, int min) {
  Dyn d;
  d.H = MatrixXd::Identity(n, n);
  d.g = VectorXd::Constant(n, -1.0);
  d.A = MatrixXd::Zero(meq, n);
  d.b = VectorXd::Zero(meq);
  d.C = MatrixXd::Zero(min, n);
  d.l = VectorXd::Constant(min, -kInf);
  d.u = VectorXd::Constant(min, kInf);
  return d;
}

}  // namespace

TEST_CASE("qp: status strings and a hand-checked problem") {
  CHECK(std::string(toString(Status::Optimal)) == "Optimal");
  CHECK(std::string(toString(Status::Infeasible)) == "Infeasible");
  CHECK(std::string(toString(Status::MaxIterations)) == "MaxIterations");
  CHECK(std::string(toString(Status::InvalidInput)) == "InvalidInput");
  // min 1/2|x|^2 - x1 - x2 s.t. x1 <= 0.5, 0.1 <= x2 <= 0.25, x1 + x2 = 0.6
  Dyn d = tiny(2, 1, 2);
  d.A << 1, 1;
  d.b << 0.6;
  d.C << 1, 0, 0, 1;
  d.u << 0.5, 0.25;
  d.l[1] = 0.1;
  Small s;
  Small::ResultType r;
  REQUIRE_STATUS(solveDyn(s, d, r), Status::Optimal);
  CHECK(r.x[0] == doctest::Approx(0.35).epsilon(1e-12));
  CHECK(r.x[1] == doctest::Approx(0.25).epsilon(1e-12));
  CHECK(r.active[0] == 0);
  CHECK(r.active[1] == 1);  // upper bound of row 1
  CHECK(r.z[1] > 0.0);
  CHECK(r.num_active == 1);
  // stationarity: x - 1 + y (1,1) + z (0,1) = 0 -> y = 0.65, z1 = 0.1
  CHECK(r.y[0] == doctest::Approx(0.65).epsilon(1e-12));
  CHECK(r.z[1] == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(r.dual_residual < 1e-14);
  CHECK(r.primal_residual < 1e-14);
  CHECK(r.objective == doctest::Approx(0.5 * (0.35 * 0.35 + 0.25 * 0.25) - 0.6).epsilon(1e-12));
  // lower side: x2 >= 0.3 instead -> z < 0, active = -1
  d.l[1] = 0.4;
  d.u[1] = kInf;
  REQUIRE_STATUS(solveDyn(s, d, r), Status::Optimal);
  CHECK(r.x[1] == doctest::Approx(0.4).epsilon(1e-12));
  CHECK(r.z[1] == doctest::Approx(-0.2).epsilon(1e-12));
  CHECK(r.active[1] == -1);
  CHECK(r.z[1] < 0.0);
  const qpt::Kkt e = qpt::kkt(*std::make_unique<Small::ProblemType>([&] {
    Small::ProblemType p;
    qpt::toProblem(d, p);
    return p;
  }()), r);
  CHECK(e.sign_ok);
  CHECK(e.worst() < 1e-14);
}

TEST_CASE("qp: MEqMax = 0 instantiation and empty constraint sets") {
  Force s;  // MEqMax = 0, used here with n = 3 of 12
  Force::ProblemType p(3, 0, 0);
  Force::ResultType r;
  p.H.setIdentity();
  p.H *= 2.0;
  p.g << 2, -4, 6;
  REQUIRE_STATUS(s.solve(p, r), Status::Optimal);
  CHECK((r.x - Eigen::Vector3d(-1, 2, -3)).norm() < 1e-8);
  CHECK(r.iterations == 0);
  Solver<2, 1, 1> s1;  // capacity 1 (stored as 2, Eigen needs it)
  Solver<2, 1, 1>::ProblemType p1(2, 1, 1);
  Solver<2, 1, 1>::ResultType r1;
  p1.H.setIdentity();
  p1.A << 1, 1;
  p1.b << 1;
  p1.C << 1, 0;
  p1.u << 0.25;
  REQUIRE_STATUS(s1.solve(p1, r1), Status::Optimal);
  CHECK((r1.x - Eigen::Vector2d(0.25, 0.75)).norm() < 1e-12);
  Solver<2, 0, 0> s0;  // no constraint capacity at all
  Solver<2, 0, 0>::ProblemType p0(2, 0, 0);
  Solver<2, 0, 0>::ResultType r0;
  p0.H.setIdentity();
  p0.g << 1, 2;
  REQUIRE_STATUS(s0.solve(p0, r0), Status::Optimal);
  CHECK((r0.x + Eigen::Vector2d(1, 2)).norm() < 1e-8);
}

TEST_CASE("qp: infeasible problems are reported Infeasible, never Optimal") {
  Small s;
  Small::ResultType r;
  {  // l > u
    Dyn d = tiny(2, 0, 1);
    d.C << 1, 1;
    d.l << 1.0;
    d.u << 0.0;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  {  // contradictory bounds on two parallel rows: x1 >= 1 and 2 x1 <= 1
    Dyn d = tiny(2, 0, 2);
    d.C << 1, 0, 2, 0;
    d.l[0] = 1.0;
    d.u[1] = 1.0;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  {  // all-zero row that demands 0 >= 1
    Dyn d = tiny(2, 0, 1);
    d.l << 1.0;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  {  // inconsistent equalities: x1 + x2 = 1, 2 x1 + 2 x2 = 3
    Dyn d = tiny(2, 2, 0);
    d.A << 1, 1, 2, 2;
    d.b << 1, 3;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  {  // three inconsistent equalities in two variables
    Dyn d = tiny(2, 3, 0);
    d.A << 1, 0, 0, 1, 1, 1;
    d.b << 1, 1, 3;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  {  // consistent dependent equalities are fine (y = 0 for the dropped one)
    Dyn d = tiny(2, 3, 0);
    d.A << 1, 0, 0, 1, 1, 1;
    d.b << 1, 1, 2;
    REQUIRE_STATUS(solveDyn(s, d, r), Status::Optimal);
    CHECK((r.x - Eigen::Vector2d(1, 1)).norm() < 1e-12);
    CHECK(r.y[2] == 0.0);
    CHECK(r.dual_residual < 1e-12);
  }
  {  // equality against inequality: x1 = 0, x1 >= 1
    Dyn d = tiny(2, 1, 1);
    d.A << 1, 0;
    d.C << 1, 0;
    d.l << 1.0;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  {  // empty polytope: x_i >= 1, x1 + x2 + x3 <= 1
    Dyn d = tiny(3, 0, 4);
    d.C << 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
    d.l << 1, 1, 1, -kInf;
    d.u << kInf, kInf, kInf, 1;
    CHECK_STATUS(solveDyn(s, d, r), Status::Infeasible);
  }
  // Random infeasible polytopes by Farkas: rows c_1..c_k and lambda > 0 with
  // sum lambda_i c_i = 0 and sum lambda_i l_i > 0, so no x has all c_i x >= l_i.
  qpt::Rng rng(99);
  auto big = std::make_unique<Solver<30, 10, 60>>();
  int infeasible = 0, total = 0;
  for (int k = 0; k < 300; ++k) {
    const int n = rng.integer(2, 30);
    const int kr = rng.integer(2, std::min(n + 1, 20));
    const int extra = rng.integer(0, 30);
    const int meq = rng.integer(0, std::min(5, n - 1));
    Dyn d = qpt::randomFeasible(rng, n, meq, extra + kr, qpt::GenOptions{});
    // Farkas rows live in the null space of A so that they stay the cause.
    VectorXd lam(kr);
    for (int i = 0; i < kr; ++i) lam[i] = rng.uniform(0.2, 1.0);
    VectorXd sum = VectorXd::Zero(n);
    double lsum = 0.0;
    for (int i = 0; i < kr; ++i) {
      const int row = extra + i;
      if (i < kr - 1) d.C.row(row) = rng.randn(n).transpose();
      else d.C.row(row) = -sum.transpose() / lam[i];
      if (i < kr - 1) sum += lam[i] * d.C.row(row).transpose();
      d.l[row] = rng.uniform(-1.0, 1.0);
      if (i == kr - 1) d.l[row] = (-lsum + rng.uniform(0.01, 1.0)) / lam[i];
      lsum += lam[i] * d.l[row];
      d.u[row] = rng.coin() ? kInf : d.l[row] + rng.uniform(0.0, 2.0);
    }
    big->settings.warm_start = (k % 2 == 0);
    const Status st = solveDyn(*big, d, *std::make_unique<Solver<30, 10, 60>::ResultType>());
    CAPTURE(k);
    CHECK_STATUS(st, Status::Infeasible);
    ++total;
    infeasible += st == Status::Infeasible;
  }
  MESSAGE("random Farkas-infeasible problems: " << infeasible << " / " << total << " reported Infeasible");
}

TEST_CASE("qp: invalid input") {
  Small s;
  Small::ResultType r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto base = [] {
    Dyn d = tiny(3, 1, 2);
    d.A << 1, 1, 1;
    d.b << 1;
    d.C << 1, 0, 0, 0, 1, 0;
    d.l << -1, -kInf;
    d.u << 1, 2;
    return d;
  };
  REQUIRE_STATUS(solveDyn(s, base(), r), Status::Optimal);
  for (int which = 0; which < 7; ++which) {
    for (double bad : {nan, kInf}) {
      Dyn d = base();
      switch (which) {
        case 0: d.H(1, 1) = bad; break;
        case 1: d.g[2] = bad; break;
        case 2: d.A(0, 1) = bad; break;
        case 3: d.b[0] = bad; break;
        case 4: d.C(1, 2) = bad; break;
        case 5: d.l[0] = bad; break;
        case 6: d.u[1] = bad; break;
      }
      CAPTURE(which);
      CAPTURE(bad);
      if (which == 5 && std::isinf(bad)) d.l[0] = -kInf;
      if (which >= 5 && std::isinf(bad)) {
        CHECK_STATUS(solveDyn(s, d, r), Status::Optimal);  // infinite bounds are allowed
      } else {
        CHECK_STATUS(solveDyn(s, d, r), Status::InvalidInput);
        CHECK(r.iterations == 0);
      }
    }
  }
  {  // non-convex: indefinite, and negative beyond the regularisation
    Dyn d = base();
    d.H(2, 2) = -1.0;
    CHECK_STATUS(solveDyn(s, d, r), Status::InvalidInput);
    d.H(2, 2) = -1e-6;
    CHECK_STATUS(solveDyn(s, d, r), Status::InvalidInput);
    d.H(2, 2) = -1e-12;  // below eps = 1e-9 * max H_ii: tolerated as rounding
    CHECK_STATUS(solveDyn(s, d, r), Status::Optimal);
  }
  {  // non-symmetric
    Dyn d = base();
    d.H(0, 1) = 0.5;
    d.H(1, 0) = -0.5;
    CHECK_STATUS(solveDyn(s, d, r), Status::InvalidInput);
  }
  {  // inconsistent sizes, n = 0
    Small::ProblemType p(3, 1, 2);
    p.H.setIdentity();
    p.H.resize(2, 2);
    CHECK_STATUS(s.solve(p, r), Status::InvalidInput);
    Small::ProblemType p0(0, 0, 0);
    CHECK_STATUS(s.solve(p0, r), Status::InvalidInput);
  }
  {  // invalid settings
    Small s2;
    s2.settings.feasibility_tol = 0.0;
    CHECK_STATUS(solveDyn(s2, base(), r), Status::InvalidInput);
    s2.settings.feasibility_tol = 1e-9;
    s2.settings.regularisation = -1.0;
    CHECK_STATUS(solveDyn(s2, base(), r), Status::InvalidInput);
  }
  {  // regularisation = 0 needs a positive definite H
    Small s2;
    s2.settings.regularisation = 0.0;
    Dyn d = base();
    CHECK_STATUS(solveDyn(s2, d, r), Status::Optimal);
    d.H(2, 2) = 0.0;
    CHECK_STATUS(solveDyn(s2, d, r), Status::InvalidInput);
  }
}

TEST_CASE("qp: warm start matches cold start in <= iterations on a drifting contact-force QP") {
  auto warm = std::make_unique<Force>();
  auto cold = std::make_unique<Force>();
  cold->settings.warm_start = false;
  auto p = std::make_unique<Force::ProblemType>();
  Force::ResultType rw, rc;
  long it_w = 0, it_c = 0;
  int warm_used = 0, active_total = 0;
  double worst = 0.0;
  for (int step = 0; step < 200; ++step) {
    contactForceProblem(0.01 * step, *p);
    REQUIRE_STATUS(warm->solve(*p, rw), Status::Optimal);
    REQUIRE_STATUS(cold->solve(*p, rc), Status::Optimal);
    const double dx = (rw.x - rc.x).lpNorm<Eigen::Infinity>() / (1.0 + rc.x.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, dx);
    CHECK(dx <= 1e-9);
    CHECK(std::abs(rw.objective - rc.objective) <= 1e-9 * (1 + std::abs(rc.objective)));
    CHECK(rw.iterations <= rc.iterations);
    it_w += rw.iterations;
    it_c += rc.iterations;
    warm_used += rw.warm_started;
    active_total += rc.num_active;
    CHECK(qpt::kkt(*p, rw).worst() <= 1e-9);
  }
  MESSAGE("200 steps: warm iterations " << it_w << ", cold " << it_c << ", mean active rows "
                                        << active_total / 200.0 << ", warm guess used " << warm_used
                                        << " times, worst |x_warm - x_cold| rel " << worst);
  CHECK(it_w < it_c);
  CHECK(active_total > 200);  // constraints really are active
  // explicit guess: setWarmStart with the cold solution's active set
  contactForceProblem(0.5, *p);
  REQUIRE_STATUS(cold->solve(*p, rc), Status::Optimal);
  auto fresh = std::make_unique<Force>();
  fresh->setWarmStart(rc.active, p->min());
  CHECK(fresh->warmStartSize() == rc.num_active);
  REQUIRE_STATUS(fresh->solve(*p, rw), Status::Optimal);
  CHECK(rw.warm_started);
  CHECK(rw.iterations == 0);
  CHECK((rw.x - rc.x).norm() <= 1e-9 * (1 + rc.x.norm()));
  fresh->resetWarmStart();
  CHECK(fresh->warmStartSize() == 0);
}

TEST_CASE("qp: warm start with a wrong or stale guess still gives the cold answer") {
  qpt::Rng rng(2024);
  auto s = std::make_unique<Wbc>();
  auto c = std::make_unique<Wbc>();
  c->settings.warm_start = false;
  Wbc::ResultType rw, rc;
  for (int k = 0; k < 50; ++k) {
    const Dyn d = wbcLevel(rng);
    std::array<signed char, 44> guess{};
    for (auto& a : guess) a = static_cast<signed char>(rng.integer(-1, 1));  // nonsense guess
    if (k % 2) s->setWarmStart(guess, 44);
    REQUIRE_STATUS(solveDyn(*s, d, rw), Status::Optimal);
    REQUIRE_STATUS(solveDyn(*c, d, rc), Status::Optimal);
    CHECK((rw.x - rc.x).lpNorm<Eigen::Infinity>() <= 1e-9 * (1 + rc.x.lpNorm<Eigen::Infinity>()));
  }
}

TEST_CASE("qp: semidefinite H, null-space projected least squares (equalities fix the null space)") {
  // Level-2-like: min |M x - m|^2 s.t. E x = f, rank M = 12 < n = 30, E: 18 rows.
  qpt::Rng rng(31);
  auto s = std::make_unique<Wbc>();
  auto s0 = std::make_unique<Wbc>();
  s0->settings.refinement_steps = 0;  // plain regularised solution
  Wbc::ResultType r, r0;
  double worst = 0, worst0 = 0, worst_f = 0, worst_ratio = 0;
  for (int k = 0; k < 20; ++k) {
    const int n = 30, rk = 12, meq = 18;
    const MatrixXd M = rng.randn(rk, n);
    const VectorXd m = rng.randn(rk);
    Dyn d;
    d.H = M.transpose() * M;
    d.g = -M.transpose() * m;
    d.A = rng.randn(meq, n);
    d.b = d.A * rng.randn(n);
    d.C.resize(0, n);
    d.l.resize(0);
    d.u.resize(0);
    // reference by the null-space method (Eigen, allocating)
    Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(d.A);
    const VectorXd xp = cod.solve(d.b);
    const MatrixXd Z = Eigen::FullPivLU<MatrixXd>(d.A).kernel();
    const VectorXd wz = (M * Z).colPivHouseholderQr().solve(m - M * xp);
    const VectorXd xs = xp + Z * wz;
    REQUIRE_STATUS(solveDyn(*s, d, r), Status::Optimal);
    REQUIRE_STATUS(solveDyn(*s0, d, r0), Status::Optimal);
    const double e = (VectorXd(r.x) - xs).norm() / (1 + xs.norm());
    const double e0 = (VectorXd(r0.x) - xs).norm() / (1 + xs.norm());
    const double fs = qpt::objective(d, xs);
    worst = std::max(worst, e);
    worst0 = std::max(worst0, e0);
    worst_f = std::max(worst_f, std::abs(r.objective - fs) / (1 + std::abs(fs)));
    CHECK(e <= 1e-9);
    // Bias of the plain regularised solution: |x_eps - x*| <= eps / lambda_red |x*|
    // with lambda_red the smallest eigenvalue of the reduced Hessian Z'HZ.
    const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(d.A.transpose()).householderQ();
    const MatrixXd Zo = Q.rightCols(n - meq);
    const double lred = Eigen::SelfAdjointEigenSolver<MatrixXd>(Zo.transpose() * d.H * Zo).eigenvalues().minCoeff();
    const double eps = 1e-9 * d.H.diagonal().maxCoeff();
    const double bound = eps / lred * xs.norm();
    CHECK((VectorXd(r0.x) - xs).norm() <= bound + 1e-12 * (1 + xs.norm()));
    worst_ratio = std::max(worst_ratio, (VectorXd(r0.x) - xs).norm() / bound);
    CHECK(std::abs(r.objective - fs) <= 1e-9 * (1 + std::abs(fs)));
  }
  MESSAGE("null-space LS: |x - x*|/(1+|x*|) with refinement " << worst << ", without (eps = 1e-9 max H_ii) " << worst0
                                                             << ", objective rel error " << worst_f
                                                             << ", bias / (eps/lambda_red |x*|) <= " << worst_ratio);
}

TEST_CASE("qp: rank-deficient H with inequalities: known unique optimum and brute force") {
  qpt::Rng rng(57);
  auto s = std::make_unique<Solver<30, 10, 60>>();
  auto s0 = std::make_unique<Solver<30, 10, 60>>();
  s0->settings.refinement_steps = 0;
  auto r = std::make_unique<Solver<30, 10, 60>::ResultType>();
  auto r0 = std::make_unique<Solver<30, 10, 60>::ResultType>();
  double worst = 0, worst0 = 0;
  int compared_x = 0;
  // (a) H = M'M of rank rk; the optimum x* is made unique by meq equalities and
  //     nt strictly active rows with meq + nt >= n - rk (g chosen from KKT).
  for (int k = 0; k < 60; ++k) {
    const int n = rng.integer(4, 20), rk = rng.integer(1, n - 1);
    const int meq = rng.integer(0, std::min(n - rk, 6));
    const int nt = n - rk - meq + rng.integer(0, 2);
    const int min = nt + rng.integer(0, 20);
    const MatrixXd M = rng.randn(rk, n);
    Dyn d;
    d.H = M.transpose() * M;
    const VectorXd xs = rng.randn(n);
    d.A = rng.randn(meq, n);
    d.b = d.A * xs;
    d.C = rng.randn(min, n);
    d.l.resize(min);
    d.u.resize(min);
    VectorXd g = -d.H * xs - d.A.transpose() * rng.randn(meq);
    for (int i = 0; i < min; ++i) {
      const double v = d.C.row(i).dot(xs);
      if (i < nt) {  // strictly active upper bound, z = lam > 0
        const double lam = rng.uniform(0.2, 1.0);
        d.u[i] = v;
        d.l[i] = -kInf;
        g -= lam * d.C.row(i).transpose();
      } else {
        d.l[i] = v - rng.uniform(0.1, 1.0);
        d.u[i] = v + rng.uniform(0.1, 1.0);
      }
    }
    d.g = g;
    CAPTURE(k);
    REQUIRE_STATUS(solveDyn(*s, d, *r), Status::Optimal);
    REQUIRE_STATUS(solveDyn(*s0, d, *r0), Status::Optimal);
    const double e = (VectorXd(r->x) - xs).norm() / (1 + xs.norm());
    const double e0 = (VectorXd(r0->x) - xs).norm() / (1 + xs.norm());
    // x* is unique iff [M; A; C_T] has full column rank; compare x only where
    // that is well conditioned (sigma_min >= 1e-2), the objective always.
    MatrixXd K(rk + meq + nt, n);
    K << M, d.A, d.C.topRows(nt);
    const double smin = Eigen::JacobiSVD<MatrixXd>(K).singularValues().minCoeff();
    if (smin >= 1e-2) {
      CHECK(e <= 1e-8);
      ++compared_x;
      worst = std::max(worst, e);
      worst0 = std::max(worst0, e0);
    }
    CHECK(std::abs(r->objective - qpt::objective(d, xs)) <= 1e-9 * (1 + std::abs(qpt::objective(d, xs))));
  }
  MESSAGE("rank-deficient H, unique optimum (" << compared_x << " well-conditioned of 60): |x - x*| rel with refinement "
                                               << worst << ", without " << worst0);
  CHECK(compared_x >= 40);
  // (b) brute force with least-squares data (g = -M'm, in the range of H) on
  //     n <= 4; the optimum may be non-unique: compare objective values.
  Small sb;
  Small::ResultType rb;
  double worst_f = 0;
  for (int k = 0; k < 60; ++k) {
    const int n = rng.integer(2, 4), rk = rng.integer(1, n - 1);
    const MatrixXd M = rng.randn(rk, n);
    qpt::GenOptions o;
    Dyn d = qpt::randomFeasible(rng, n, rng.integer(0, 1), rng.integer(n, 6), o);
    d.H = M.transpose() * M;
    d.g = -M.transpose() * (3.0 * rng.randn(rk));
    VectorXd xb;
    double fb;
    if (!qpt::bruteForce(d, xb, fb)) continue;  // unbounded in a null direction
    CAPTURE(k);
    REQUIRE_STATUS(solveDyn(sb, d, rb), Status::Optimal);
    const double ef = std::abs(rb.objective - fb) / (1 + std::abs(fb));
    worst_f = std::max(worst_f, ef);
    CHECK(ef <= 1e-9);
    CHECK(rb.primal_residual <= 1e-9 * (1 + VectorXd(rb.x).norm()));
  }
  MESSAGE("semidefinite brute force: worst rel objective error " << worst_f);
}

TEST_CASE("qp: regularisation effect on a positive definite problem is bounded by eps / lambda_min") {
  // Without refinement the solver returns the minimiser of the problem with
  // H + eps I; with the same active set |x_eps - x*| <= eps/lambda_min |x*|.
  qpt::Rng rng(8);
  auto s0 = std::make_unique<Solver<30, 10, 60>>();
  s0->settings.refinement_steps = 0;
  auto s = std::make_unique<Solver<30, 10, 60>>();
  auto exact = std::make_unique<Solver<30, 10, 60>>();
  exact->settings.regularisation = 0.0;
  auto r0 = std::make_unique<Solver<30, 10, 60>::ResultType>();
  auto r = std::make_unique<Solver<30, 10, 60>::ResultType>();
  auto re = std::make_unique<Solver<30, 10, 60>::ResultType>();
  double worst_ratio = 0, worst_ref = 0;
  for (int k = 0; k < 100; ++k) {
    const int n = rng.integer(2, 30);
    qpt::GenOptions o;
    o.hcond = 1e4;
    const Dyn d = qpt::randomFeasible(rng, n, rng.integer(0, std::min(5, n - 1)), rng.integer(0, 40), o);
    REQUIRE_STATUS(solveDyn(*exact, d, *re), Status::Optimal);
    REQUIRE_STATUS(solveDyn(*s0, d, *r0), Status::Optimal);
    REQUIRE_STATUS(solveDyn(*s, d, *r), Status::Optimal);
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(d.H);
    const double lmin = es.eigenvalues().minCoeff(), eps = 1e-9 * d.H.diagonal().maxCoeff();
    const double bound = eps / lmin * VectorXd(re->x).norm() + 1e-12 * (1 + VectorXd(re->x).norm());
    const double dev0 = (r0->x - re->x).norm(), dev = (r->x - re->x).norm();
    CHECK(dev0 <= bound);
    CHECK(dev <= std::max(1e-3 * bound, 1e-12 * (1 + VectorXd(re->x).norm())));
    worst_ratio = std::max(worst_ratio, dev0 / bound);
    worst_ref = std::max(worst_ref, dev / (1 + VectorXd(re->x).norm()));
  }
  MESSAGE("regularisation bias: max |x_eps - x_exact| / (eps/lambda_min |x|) = "
          << worst_ratio << "; after refinement (default settings) max |x - x_exact|/(1+|x|) = " << worst_ref);
}

TEST_CASE("qp: heap freedom of cold, warm, infeasible and invalid solves") {
  qpt::Rng rng(5);
  auto s = std::make_unique<Wbc>();
  auto p = std::make_unique<Wbc::ProblemType>();
  auto r = std::make_unique<Wbc::ResultType>();
  qpt::toProblem(wbcLevel(rng), *p);
  auto pf = std::make_unique<Force::ProblemType>();
  auto sf = std::make_unique<Force>();
  Force::ResultType rf;
  contactForceProblem(0.3, *pf);
  Status st[6];
  long allocations = 0;
  {
    quadctl_test::NoHeapScope scope;
    s->resetWarmStart();
    st[0] = s->solve(*p, *r);  // cold
    p->g[0] += 0.1;
    st[1] = s->solve(*p, *r);  // warm
    st[2] = sf->solve(*pf, rf);
    st[3] = sf->solve(*pf, rf);
    p->l[3] = p->u[3] + 1.0;
    st[4] = s->solve(*p, *r);  // infeasible
    p->l[3] = p->u[3] - 1.0;
    p->g[1] = std::numeric_limits<double>::quiet_NaN();
    st[5] = s->solve(*p, *r);  // invalid
    allocations = scope.allocations();
  }
  CHECK(allocations == 0);
  CHECK_STATUS(st[0], Status::Optimal);
  CHECK_STATUS(st[1], Status::Optimal);
  CHECK_STATUS(st[2], Status::Optimal);
  CHECK_STATUS(st[3], Status::Optimal);
  CHECK_STATUS(st[4], Status::Infeasible);
  CHECK_STATUS(st[5], Status::InvalidInput);
}

TEST_CASE("qp: iteration cap gives MaxIterations, never a wrong Optimal") {
  qpt::Rng rng(17);
  auto s = std::make_unique<Wbc>();
  s->settings.warm_start = false;
  auto r = std::make_unique<Wbc::ResultType>();
  const Dyn d = wbcLevel(rng);
  REQUIRE_STATUS(solveDyn(*s, d, *r), Status::Optimal);
  const int needed = r->iterations;
  const VectorXd xopt = r->x;
  REQUIRE(needed >= 3);
  for (int cap = 1; cap < needed; ++cap) {
    s->settings.max_iterations = cap;
    CAPTURE(cap);
    CHECK_STATUS(solveDyn(*s, d, *r), Status::MaxIterations);
    CHECK(r->iterations == cap);
  }
  s->settings.max_iterations = needed;
  CHECK_STATUS(solveDyn(*s, d, *r), Status::Optimal);
  CHECK((VectorXd(r->x) - xopt).norm() <= 1e-12 * (1 + xopt.norm()));
  // automatic cap (<= 0) is 3 (n + meq + min) + 10
  s->settings.max_iterations = 0;
  CHECK_STATUS(solveDyn(*s, d, *r), Status::Optimal);
  MESSAGE("WBC-level problem needs " << needed << " active-set changes cold");
}
