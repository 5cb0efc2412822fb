// ContactEstimator: fusion of gait phase, foot force, height and speed
// (Cheetah 3 style), early and late touch-down, missed touch-down, and the
// joint-torque foot force estimate.
#include <doctest/doctest.h>

#include "quadctl/estimation/contact_estimator.hpp"
#include "quadctl/io/urdf.hpp"
#include "quadctl/control/controller.hpp"
#include "a1_stack.hpp"

using namespace quadctl;
using namespace quadctl::estimation;
using CE = ContactEstimator<1>;

namespace {
ContactLegInput leg(bool stance, double phase, double force, double height, double speed = 0.0) {
  ContactLegInput x;
  x.planned_stance = stance;
  x.phase = phase;
  x.scheduled = true;
  x.force = force;
  x.height = height;
  x.speed = speed;
  return x;
}
}  // namespace

TEST_CASE("contact fusion: agreeing sources, and each source outvoted by the others") {
  CE ce;
  // Mid-stance, loaded, on the ground, at rest: certain contact.
  auto e = ce.update({leg(true, 0.5, 60.0, 0.0)}, 0.002)[0];
  CHECK(e.contact);
  CHECK(e.probability > 0.95);
  CHECK(e.p_phase > 0.99);
  CHECK((e.event == ContactEvent::None));
  // Mid-swing, unloaded, 6 cm up, moving: certain swing.
  ce.reset();
  e = ce.update({leg(false, 0.5, 0.0, 0.06, 1.0)}, 0.002)[0];
  CHECK_FALSE(e.contact);
  CHECK(e.probability < 0.05);
  // Phase says stance, but no force, foot high: not in contact (late touch-down).
  ce.reset();
  ce.update({leg(false, 0.9, 0.0, 0.05)}, 0.002);
  e = ce.update({leg(true, 0.05, 0.0, 0.05, 0.5)}, 0.002)[0];
  CHECK_FALSE(e.contact);
  CHECK(e.probability < 0.4);
  // A force sensor reading alone (foot high, swing phase early) does not make a contact.
  ce.reset();
  e = ce.update({leg(false, 0.2, 80.0, 0.05, 0.8)}, 0.002)[0];
  CHECK_FALSE(e.contact);
  // Standing (no schedule): loaded feet are in contact.
  ce.reset();
  ContactLegInput st = leg(true, 0.0, 30.0, 0.0);
  st.scheduled = false;
  e = ce.update({st}, 0.002)[0];
  CHECK(e.contact);
  CHECK(e.p_phase == doctest::Approx(ce.params.p_stand));
  // Non-finite inputs fall back to the schedule.
  ce.reset();
  e = ce.update({leg(false, 0.6, std::nan(""), 0.0)}, 0.002)[0];
  CHECK_FALSE(e.contact);
}

TEST_CASE("contact: hysteresis keeps the decision through a marginal probability") {
  CE ce;
  ContactLegInput x = leg(true, 0.5, 60.0, 0.0);
  CHECK(ce.update({x}, 0.002)[0].contact);
  // Force at the 50 % point: p drops but stays above threshold - hysteresis.
  x.force = ce.params.force_mu - 0.5 * ce.params.force_sigma;
  x.height = ce.params.height_mu;
  const auto e = ce.update({x}, 0.002)[0];
  CHECK(e.probability < ce.params.threshold + ce.params.hysteresis);
  CHECK(e.probability > ce.params.threshold - ce.params.hysteresis);
  CHECK(e.contact);
  // The same probability does not make a swing foot touch down.
  CE fresh;
  fresh.update({leg(false, 0.6, 0.0, 0.05, 1.0)}, 0.002);
  x.planned_stance = false;
  x.phase = 0.7;
  CHECK_FALSE(fresh.update({x}, 0.002)[0].contact);
}

TEST_CASE("early touch-down switches a swing foot to stance, latched for the rest of the swing") {
  CE ce;
  ce.update({leg(true, 0.9, 60.0, 0.0)}, 0.002);
  // Lift-off: force still there at swing phase 0.05 -- not a touch-down.
  auto e = ce.update({leg(false, 0.05, 40.0, 0.0, 0.1)}, 0.002)[0];
  CHECK_FALSE(e.contact);
  CHECK((e.event == ContactEvent::None));
  e = ce.update({leg(false, 0.3, 0.0, 0.06, 1.0)}, 0.002)[0];
  CHECK_FALSE(e.contact);
  // The foot hits an obstacle at swing phase 0.7: stance.
  e = ce.update({leg(false, 0.7, 70.0, 0.0, 0.05)}, 0.002)[0];
  CHECK(e.contact);
  CHECK((e.event == ContactEvent::EarlyTouchDown));
  // Latched: a dip of the force later in the same swing does not lift it.
  e = ce.update({leg(false, 0.8, 5.0, 0.03, 0.2)}, 0.002)[0];
  CHECK(e.contact);
  // The planned stance begins: already down, no late-touch-down extension.
  e = ce.update({leg(true, 0.0, 60.0, 0.0)}, 0.002)[0];
  CHECK(e.contact);
  CHECK((e.event == ContactEvent::None));
  CHECK(e.extension == 0.0);
}

TEST_CASE("late touch-down extends the swing downward at the stated rate, then flags a missed contact") {
  CE ce;
  const double dt = 0.002;
  ce.update({leg(false, 0.9, 0.0, 0.03, 0.5)}, dt);
  // Planned stance starts, the ground is 3 cm lower than planned.
  double prev = 0.0;
  for (int k = 1; k <= 10; ++k) {
    const auto e = ce.update({leg(true, 0.01 * k, 0.0, 0.03, 0.5)}, dt)[0];
    CHECK_FALSE(e.contact);
    CHECK((e.event == ContactEvent::LateTouchDown));
    CHECK(e.extension == doctest::Approx(std::min(ce.params.extension_speed * k * dt, ce.params.extension_max)));
    CHECK(e.extension > prev);
    prev = e.extension;
  }
  // Missed after missed_time, the extension capped at extension_max.
  ContactLegEstimate e;
  int k = 11;
  for (; k * dt < ce.params.missed_time - 1e-9; ++k) e = ce.update({leg(true, 0.1, 0.0, 0.03, 0.5)}, dt)[0];
  CHECK((e.event == ContactEvent::LateTouchDown));
  e = ce.update({leg(true, 0.1, 0.0, 0.03, 0.5)}, dt)[0];
  CHECK((e.event == ContactEvent::Missed));
  for (; k * dt < 0.3; ++k) e = ce.update({leg(true, 0.2, 0.0, 0.03, 0.5)}, dt)[0];
  CHECK((e.event == ContactEvent::Missed));
  CHECK(e.extension == doctest::Approx(ce.params.extension_max));
  // It finally lands: stance, no extension.
  e = ce.update({leg(true, 0.3, 50.0, 0.0, 0.0)}, dt)[0];
  CHECK(e.contact);
  CHECK((e.event == ContactEvent::None));
  CHECK(e.extension == 0.0);
}

TEST_CASE("foot force from joint torques recovers the ground force of a static stance") {
  using A1 = Model<4, 3>;
  const A1 m = loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf").model;
  A1::ConfigVector q = control::nominalConfiguration(m, 0.30, control::nominalPosture<A1>());
  q.segment<4>(3) = Quat(Eigen::AngleAxisd(0.1, Vec3(1, 1, 0).normalized())).coeffs();
  A1::TangentVector v = A1::TangentVector::Zero();
  Data<A1> d;
  // Joint torques balancing gravity and known foot forces: tau = g - J' F.
  gravityTerm(m, d, q);
  computeFootJacobians(m, d);
  const std::array<double, 4> fz{40.0, 0.0, 25.0, 60.0};
  A1::JointVector tau = d.g.tail<12>();
  for (int l = 0; l < 4; ++l) tau -= (d.J_foot[l].transpose() * Vec3(3.0, -2.0, fz[l])).tail<12>();
  std::array<double, 4> est{};
  footForcesFromTorque(m, d, q, v, tau, est);
  for (int l = 0; l < 4; ++l) CHECK(est[l] == doctest::Approx(fz[l]).epsilon(1e-4));
}
