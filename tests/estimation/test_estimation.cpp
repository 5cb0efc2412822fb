#include <doctest/doctest.h>
#include <random>
#include "alloc_counter.hpp"
#include "quadctl/estimation/kinematic_inertial_estimator.hpp"
#include "test_models.hpp"

using namespace quadctl;
using Estimator = KinematicInertialEstimator<4>;

namespace {

// A base moving forward while bobbing and swaying; feet fixed on the ground
// in stance, swinging legs report whatever their (moving) foot does.
struct Truth {
  static Vec3 p(double t) { return Vec3(0.4 * t, 0.05 * std::sin(3 * t), 0.3 + 0.02 * std::sin(5 * t)); }
  static Vec3 v(double t) { return Vec3(0.4, 0.15 * std::cos(3 * t), 0.1 * std::cos(5 * t)); }
  static Vec3 a(double t) { return Vec3(0.0, -0.45 * std::sin(3 * t), -0.5 * std::sin(5 * t)); }
};

void runTrot(Estimator& est, double T, std::mt19937& rng, double noise, double* vel_err, double* pos_err) {
  const double dt = 0.002;
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<Vec3, 4> feet;
  const std::array<Vec3, 4> hips = {Vec3(0.18, 0.13, 0), Vec3(0.18, -0.13, 0), Vec3(-0.18, 0.13, 0), Vec3(-0.18, -0.13, 0)};
  for (int l = 0; l < 4; ++l) feet[l] = hips[l];
  std::array<Vec3, 4> rel;
  for (int l = 0; l < 4; ++l) rel[l] = feet[l] - Truth::p(0);
  est.reset(Truth::p(0), Truth::v(0) + Vec3(0.3, -0.2, 0.1), rel);  // wrong initial velocity
  double ve = 0, pe = 0;
  for (int k = 1; k * dt <= T; ++k) {
    const double t = k * dt;
    const double phase = std::fmod(t / 0.4, 1.0);
    Estimator::Measurement m;
    m.accel = Truth::a(t) + noise * Vec3(n(rng), n(rng), n(rng));
    for (int l = 0; l < 4; ++l) {
      const bool pairA = (l == 0 || l == 3);
      m.contact[l] = pairA ? phase < 0.5 : phase >= 0.5;
      if (!m.contact[l]) feet[l] = Vec3(hips[l].x() + Truth::p(t).x(), hips[l].y(), 0.08);  // swinging
      else feet[l].z() = 0.0;  // lands below where it swung, then stays put
      m.foot_rel_pos[l] = feet[l] - Truth::p(t) + noise * 0.01 * Vec3(n(rng), n(rng), n(rng));
      m.foot_rel_vel[l] = (m.contact[l] ? Vec3(-Truth::v(t)) : Vec3(Vec3(0.4, 0, 0) - Truth::v(t))) +
                          noise * 0.05 * Vec3(n(rng), n(rng), n(rng));
    }
    REQUIRE(est.update(m, dt));
    if (t > 1.0) {
      ve = std::max(ve, (est.velocity() - Truth::v(t)).norm());
      pe = std::max(pe, (est.position() - Truth::p(t)).norm());
    }
  }
  *vel_err = ve;
  *pos_err = pe;
}

}  // namespace

TEST_CASE("estimator converges to the true base velocity while trotting (no noise)") {
  Estimator est;
  std::mt19937 rng(1);
  double ve, pe;
  runTrot(est, 4.0, rng, 0.0, &ve, &pe);
  MESSAGE("noise-free: max velocity error " << ve << " m/s, max position error " << pe << " m");
  CHECK(ve < 1e-3);
  CHECK(pe < 0.02);
}

TEST_CASE("estimator with sensor noise: bounded velocity and height errors") {
  Estimator est;
  std::mt19937 rng(2);
  double ve, pe;
  runTrot(est, 6.0, rng, 1.0, &ve, &pe);
  MESSAGE("noisy: max velocity error " << ve << " m/s, max position error " << pe << " m");
  CHECK(ve < 0.1);
  CHECK(std::abs(est.position().z() - Truth::p(6.0).z()) < 0.01);
}

TEST_CASE("estimator rejects non-finite measurements and keeps its estimate") {
  Estimator est;
  est.reset(Vec3(0, 0, 0.3), Vec3::Zero(), {Vec3(0.2, 0.1, -0.3), Vec3(0.2, -0.1, -0.3), Vec3(-0.2, 0.1, -0.3), Vec3(-0.2, -0.1, -0.3)});
  Estimator::Measurement m;
  m.contact = {true, true, true, true};
  m.foot_rel_pos = {Vec3(0.2, 0.1, -0.3), Vec3(0.2, -0.1, -0.3), Vec3(-0.2, 0.1, -0.3), Vec3(-0.2, -0.1, -0.3)};
  const Vec3 p0 = est.position();
  m.accel.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(est.update(m, 0.002));
  CHECK_FALSE(est.ok());
  CHECK(est.position() == p0);
  m.accel.setZero();
  m.foot_rel_vel[2].y() = std::numeric_limits<double>::infinity();
  CHECK_FALSE(est.update(m, 0.002));
  m.foot_rel_vel[2].setZero();
  CHECK(est.update(m, 0.002));
  CHECK(est.ok());
  CHECK_FALSE(est.update(m, 0.0));  // non-positive dt
}

TEST_CASE("leg odometry equals FK relative to the base, and the update allocates nothing") {
  using ModelT = Model<4, 3>;
  const ModelT model = quadctl_test::makeRandomLeggedModel<4, 3>(3);
  std::mt19937 rng(4);
  const auto q = quadctl_test::randomConfiguration<ModelT>(rng);
  const auto v = quadctl_test::randomTangent<ModelT>(rng);
  static Data<ModelT> d;
  std::array<Vec3, 4> rp, rv;
  static Estimator est;
  Estimator::Measurement m;
  m.contact = {true, false, true, true};
  {
    quadctl_test::NoHeapScope scope;
    legOdometry(model, d, q, v, rp, rv);
    m.foot_rel_pos = rp;
    m.foot_rel_vel = rv;
    est.update(m, 0.002);
    CHECK(scope.allocations() == 0);
  }
  forwardKinematics(model, d, q, v);
  for (int l = 0; l < 4; ++l) {
    CHECK((rp[l] - (d.foot_pos[l] - q.head<3>())).norm() < 1e-12);
    CHECK((rv[l] - (d.foot_vel[l] - v.head<3>())).norm() < 1e-12);
  }
}

namespace {

// The textbook filter on the full state [p; v; f_1 .. f_4] with every leg's
// rows separately (28 rows, dense A, H, K = P H' S^-1, P = (I - K H) P): what
// update() computes with the velocity rows merged and the axes split.
struct DenseReference {
  static constexpr int nx = 18, ny = 28;
  Eigen::Matrix<double, nx, 1> x;
  Eigen::Matrix<double, nx, nx> P;
  Eigen::Matrix<double, ny, 1> innov;

  void reset(const Vec3& p, const Vec3& v, const std::array<Vec3, 4>& rel) {
    x.setZero();
    x.head<3>() = p;
    x.segment<3>(3) = v;
    for (int l = 0; l < 4; ++l) x.segment<3>(6 + 3 * l) = p + rel[l];
    P = Eigen::Matrix<double, nx, nx>::Identity() * 1e-4;
  }
  void update(const Estimator::Measurement& m, double dt, const Estimator::Settings& s) {
    Eigen::Matrix<double, nx, nx> A = Eigen::Matrix<double, nx, nx>::Identity(), Q = Eigen::Matrix<double, nx, nx>::Zero();
    A.block<3, 3>(0, 3) = dt * Mat3::Identity();
    const double qa = s.accel_noise * s.accel_noise;
    Q.block<3, 3>(0, 0) = 0.25 * std::pow(dt, 4) * qa * Mat3::Identity();
    Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = 0.5 * std::pow(dt, 3) * qa * Mat3::Identity();
    Q.block<3, 3>(3, 3) = dt * dt * qa * Mat3::Identity();
    Eigen::Matrix<double, ny, nx> H = Eigen::Matrix<double, ny, nx>::Zero();
    Eigen::Matrix<double, ny, 1> y, r;
    const double sw = s.swing_noise * s.swing_noise;
    for (int l = 0; l < 4; ++l) {
      const double fs = m.contact[l] ? s.foot_noise_stance : s.foot_noise_swing;
      Q.block<3, 3>(6 + 3 * l, 6 + 3 * l) = dt * fs * fs * Mat3::Identity();
      H.block<3, 3>(3 * l, 0) = -Mat3::Identity();
      H.block<3, 3>(3 * l, 6 + 3 * l) = Mat3::Identity();
      H.block<3, 3>(12 + 3 * l, 3) = Mat3::Identity();
      H(24 + l, 6 + 3 * l + 2) = 1.0;
      y.segment<3>(3 * l) = m.foot_rel_pos[l];
      y.segment<3>(12 + 3 * l) = m.foot_roll_vel[l] - m.foot_rel_vel[l];
      y[24 + l] = s.ground_height;
      r.segment<3>(3 * l).setConstant(m.contact[l] ? s.kin_pos_noise * s.kin_pos_noise : sw);
      r.segment<3>(12 + 3 * l).setConstant(m.contact[l] ? s.kin_vel_noise * s.kin_vel_noise : sw);
      r[24 + l] = m.contact[l] ? s.height_noise * s.height_noise : sw;
    }
    x = (A * x).eval();
    x.head<3>() += 0.5 * dt * dt * m.accel;
    x.segment<3>(3) += dt * m.accel;
    for (int l = 0; l < 4; ++l)  // the rolling input moves a stance foot's centre
      if (m.contact[l]) x.segment<3>(6 + 3 * l) += dt * m.foot_roll_vel[l];
    P = (A * P * A.transpose() + Q).eval();
    innov = y - H * x;
    Eigen::Matrix<double, ny, ny> S = H * P * H.transpose();
    S.diagonal() += r;
    const Eigen::Matrix<double, nx, ny> K = S.llt().solve(H * P).transpose();
    x += K * innov;
    P = ((Eigen::Matrix<double, nx, nx>::Identity() - K * H) * P).eval();
    P = 0.5 * (P + P.transpose()).eval();
  }
};

}  // namespace

TEST_CASE("the axis-split, velocity-merged update equals the dense textbook filter over random steps") {
  std::mt19937 rng(10);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::array<Vec3, 4> hips = {Vec3(0.18, 0.13, -0.3), Vec3(0.18, -0.13, -0.3), Vec3(-0.18, 0.13, -0.3),
                                    Vec3(-0.18, -0.13, -0.3)};
  // State differences in m (m/s); covariance differences relative to
  // sqrt(P_ii P_jj), the p, v block and all of P (swing feet: variances ~1e4
  // against 1e-5 in stance, the least well-conditioned entries).
  double d_pv = 0.0, d_feet = 0.0, d_Ppv = 0.0, d_P = 0.0, d_innov = 0.0, cross = 0.0;
#ifdef NDEBUG
  constexpr int kSteps = 1500;
#else
  constexpr int kSteps = 300;  // the sanitizer build (-O0): the dense filter is slow there
#endif
  for (int run = 0; run < 2; ++run) {
    static Estimator est;
    static DenseReference ref;
    if (run == 1) {  // other noise levels, a raised ground
      est.settings.accel_noise = 2.0;
      est.settings.kin_pos_noise = 0.02;
      est.settings.kin_vel_noise = 0.2;
      est.settings.height_noise = 0.001;
      est.settings.ground_height = 0.02;
    }
    est.settings.slip_gate = 0.0;  // the textbook filter has no slip gate (random innovations here)
    est.reset(Vec3(0, 0, 0.3), Vec3(0.1, 0, 0), hips);
    ref.reset(Vec3(0, 0, 0.3), Vec3(0.1, 0, 0), hips);
    Estimator::Measurement m;
    m.contact = {true, true, true, true};
    for (int k = 0; k < kSteps; ++k) {
      // Contact patterns persist for a while (0 to 4 feet), as in a gait.
      if (u(rng) < 0.05)
        for (auto& c : m.contact) c = u(rng) < 0.5;
      const double dt = 0.001 + 0.003 * u(rng);
      m.accel = Vec3(n(rng), n(rng), n(rng));
      for (int l = 0; l < 4; ++l) {
        m.foot_rel_pos[l] = hips[l] + 0.01 * Vec3(n(rng), n(rng), n(rng));
        m.foot_rel_vel[l] = 0.3 * Vec3(n(rng), n(rng), n(rng));
        m.foot_roll_vel[l] = 0.05 * Vec3(n(rng), n(rng), 0.0);
      }
      REQUIRE(est.update(m, dt));
      ref.update(m, dt, est.settings);
      d_pv = std::max({d_pv, (est.position() - ref.x.head<3>()).cwiseAbs().maxCoeff(),
                       (est.velocity() - ref.x.segment<3>(3)).cwiseAbs().maxCoeff()});
      for (int l = 0; l < 4; ++l)
        d_feet = std::max(d_feet, (est.foot(l) - ref.x.segment<3>(6 + 3 * l)).cwiseAbs().maxCoeff());
      for (int i = 0; i < 18; ++i)
        for (int j = 0; j < 18; ++j) {
          const double d = std::abs(est.covariance()(i, j) - ref.P(i, j)) / std::sqrt(ref.P(i, i) * ref.P(j, j));
          d_P = std::max(d_P, d);
          if (i < 6 && j < 6) d_Ppv = std::max(d_Ppv, d);
          if (i % 3 != j % 3) cross = std::max(cross, std::abs(est.covariance()(i, j)));  // other axis
        }
      d_innov = std::max(d_innov, (est.innovation() - ref.innov).cwiseAbs().maxCoeff());
    }
  }
  MESSAGE("vs the dense filter: p, v " << d_pv << ", feet " << d_feet << ", P_pv " << d_Ppv << ", P " << d_P
          << ", innovation " << d_innov << ", cross-axis covariance " << cross);
  // Round-off only: the previous (28-row) implementation differs from the
  // dense filter by as much (1500 steps: p, v ~1e-9, P of swing feet ~1e-5).
  CHECK(d_pv < 1e-8);
  CHECK(d_feet < 1e-8);
  CHECK(d_Ppv < 1e-6);
  CHECK(d_P < 1e-4);
  CHECK(d_innov < 1e-7);
  CHECK(cross == 0.0);
}

namespace {
/// Four stance feet under a base gliding at 0.5 m/s for 1 s; leg odometry
/// with white noise (kin_vel_noise on the rates); foot 0 slides backwards at
/// `slide` m/s from 0.2 s on. Returns the RMS velocity error after 0.3 s and
/// the largest slipping() count.
std::pair<double, int> glideWithSlidingFoot(double slip_gate, double slide, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::array<Vec3, 4> feet = {Vec3(0.18, 0.13, 0.0), Vec3(0.18, -0.13, 0.0), Vec3(-0.18, 0.13, 0.0),
                                    Vec3(-0.18, -0.13, 0.0)};
  static Estimator est;
  est.settings = Estimator::Settings{};
  est.settings.slip_gate = slip_gate;
  const double dt = 0.002;
  const Vec3 v(0.5, 0.0, 0.0);
  Vec3 p(0, 0, 0.3);
  std::array<Vec3, 4> f = feet, rel;
  for (int l = 0; l < 4; ++l) rel[l] = f[l] - p;
  est.reset(p, v, rel);
  Estimator::Measurement m;
  m.contact = {true, true, true, true};
  double se = 0.0;
  int ns = 0, slipping = 0;
  for (int k = 0; k < 500; ++k) {
    p += dt * v;
    if (k * dt >= 0.2) f[0].x() -= dt * slide;
    for (int l = 0; l < 4; ++l) {
      const Vec3 fv = (l == 0 && k * dt >= 0.2) ? Vec3(-slide, 0, 0) : Vec3::Zero();
      m.foot_rel_pos[l] = f[l] - p + 0.002 * Vec3(n(rng), n(rng), n(rng));
      m.foot_rel_vel[l] = fv - v + est.settings.kin_vel_noise * Vec3(n(rng), n(rng), n(rng));
    }
    m.accel = est.settings.accel_noise * Vec3(n(rng), n(rng), n(rng));
    REQUIRE(est.update(m, dt));
    slipping = std::max(slipping, est.slipping());
    if (k * dt >= 0.3) se += (est.velocity() - v).squaredNorm(), ++ns;
  }
  return {std::sqrt(se / ns), slipping};
}
}  // namespace

TEST_CASE("slip gate: a sliding stance foot is down-weighted, feet at rest are not") {
  // One of four stance feet slides at 0.4 m/s: the plain filter averages it
  // in (a quarter of it, less the position rows' pull); the gate (opt-in,
  // Settings::slip_gate) much less.
  const auto [e_plain, s_plain] = glideWithSlidingFoot(0.0, 0.4, 1);
  const auto [e_gate, s_gate] = glideWithSlidingFoot(2.0, 0.4, 1);
  // No slide, noise only: the gate must cost (almost) nothing.
  const auto [e_rest_plain, s_rest_plain] = glideWithSlidingFoot(0.0, 0.0, 2);
  const auto [e_rest_gate, s_rest_gate] = glideWithSlidingFoot(2.0, 0.0, 2);
  MESSAGE("one foot sliding at 0.4 m/s: velocity RMS error " << e_plain << " m/s plain, " << e_gate
          << " m/s gated (2 sigma); at rest " << e_rest_plain << " / " << e_rest_gate << " m/s");
  CHECK(e_plain > 0.05);
  CHECK(e_gate < 0.5 * e_plain);  // Huber, not rejection: 0.044 against 0.101 when written
  CHECK(s_gate >= 1);
  CHECK(s_plain == 0);  // slip_gate 0: never counted
  CHECK(e_rest_gate < 1.2 * e_rest_plain + 1e-3);
  CHECK(e_rest_gate < 0.02);
}
