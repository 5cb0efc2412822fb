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
