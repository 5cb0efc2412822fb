// Gaits for any even leg count, user-given gait values checked, and a fuzz
// of the scheduler over random (valid and invalid) forced gaits.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "quadctl/planner/gait.hpp"
#include "quadctl/planner/planner.hpp"

using namespace quadctl::planner;

// A named namespace around the file: its helpers do not collide with the
// other files' of this test in a unity build (CMAKE_UNITY_BUILD, CI).
namespace gait_legs_test {
namespace {
constexpr double kDt = 0.002;

template <int Legs>
struct Contacts {
  int min_down = Legs + 1, max_swinging = 0;
  std::array<int, Legs> swings{};
  bool groups_in_sync = true;  // legs of a group (pair + side) % 2 share their contact state
};

template <int Legs>
Contacts<Legs> run(GaitType g, double warmup, double seconds) {
  GaitScheduler<Legs> s;
  for (int k = 0; k < static_cast<int>(warmup / kDt); ++k) s.update(kDt, 0.0, g);
  Contacts<Legs> c;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / kDt)); ++k) {
    s.update(kDt, 0.0, g);
    REQUIRE(s.gait() == g);
    c.min_down = std::min(c.min_down, s.stanceCount());
    c.max_swinging = std::max(c.max_swinging, Legs - s.stanceCount());
    for (int i = 0; i < Legs; ++i) {
      c.swings[i] += s.leg(i).lifted_off;
      const int first_of_group = (i / 2 + i % 2) % 2;  // leg 0 or leg 1 leads each group
      if (s.leg(i).stance != s.leg(first_of_group).stance) c.groups_in_sync = false;
    }
  }
  return c;
}
}  // namespace

TEST_CASE("gait presets for six legs: tripod and wave") {
  SUBCASE("tripod: L1 R2 L3 / R1 L2 R3 alternate, three feet always down") {
    const Gait<6> g = gaits::tripod();
    CHECK(g.offset == std::array<double, 6>{0.0, 0.5, 0.5, 0.0, 0.0, 0.5});
    CHECK(g.min_stance_legs == 3);
    const Contacts<6> c = run<6>(GaitType::Trot, 2 * g.period, 4 * g.period);
    CHECK(c.groups_in_sync);
    CHECK(c.min_down == 3);
    CHECK(c.swings == std::array<int, 6>{4, 4, 4, 4, 4, 4});
  }
  SUBCASE("wave: one leg at a time, each leg once per period, rear to front") {
    const Gait<6> g = gaits::wave<6>();
    // Left side rear to front (L3, L2, L1), then the right side.
    CHECK(g.offset[4] < g.offset[2]);
    CHECK(g.offset[2] < g.offset[0]);
    CHECK(g.offset[0] < g.offset[5]);
    CHECK(g.offset[5] < g.offset[3]);
    CHECK(g.offset[3] < g.offset[1]);
    const Contacts<6> c = run<6>(GaitType::StaticWalk, 2 * g.period, 4 * g.period);
    CHECK(c.max_swinging == 1);
    CHECK(c.min_down == 5);
    CHECK(c.swings == std::array<int, 6>{4, 4, 4, 4, 4, 4});
  }
  SUBCASE("the default scheduler table of a hexapod is the presets, not five stands") {
    const GaitSchedulerParams<6> p;
    CHECK(p.check() == nullptr);
    for (int k = 1; k < kGaitCount; ++k) CHECK(p.gaits[k].moving());
    CHECK(p.gaits[static_cast<int>(GaitType::TrotRun)].min_stance_legs == 0);
  }
  SUBCASE("quadruped presets unchanged by the generalisation") {
    CHECK(gaits::staticWalk<4>().offset == std::array<double, 4>{0.25, 0.75, 0.0, 0.5});
    CHECK(gaits::staticWalk<4>().duty == doctest::Approx(0.8));
    CHECK(gaits::trot<4>().offset == std::array<double, 4>{0.0, 0.5, 0.5, 0.0});
    CHECK(gaits::trotWalk<4>().min_stance_legs == 2);
    CHECK(gaits::trotRun<4>().duty == doctest::Approx(0.4));
  }
}

TEST_CASE("gait scheduler: a forced gait outside the enum is rejected (stand), never indexed") {
  GaitScheduler<4> s;
  for (int k = 0; k < 200; ++k) s.update(kDt, 0.0, GaitType::Trot);
  REQUIRE(s.gait() == GaitType::Trot);
  for (int bad : {-1, kGaitCount, 1000, -2147483647}) {
    s.update(kDt, 0.0, static_cast<GaitType>(bad));
    CHECK(s.forcedRejected());
    for (int k = 0; k < 300; ++k) s.update(kDt, 0.0, static_cast<GaitType>(bad));
    CHECK(s.gait() == GaitType::Stand);
    s.update(kDt, 0.0, GaitType::Trot);
    CHECK_FALSE(s.forcedRejected());
  }
  s.reset(static_cast<GaitType>(77));
  CHECK(s.gait() == GaitType::Stand);
  CHECK_FALSE(isGaitType(static_cast<GaitType>(kGaitCount)));
  CHECK(isGaitType(GaitType::TrotRun));

  // The planner reports it.
  MotionPlanner<4> planner;
  MeasuredState<4> m;
  m.com_pos = quadctl::Vec3(0, 0, 0.3);
  m.R.setIdentity();
  m.omega.setZero();
  m.com_vel.setZero();
  for (int i = 0; i < 4; ++i) m.foot_pos[i] = quadctl::Vec3(i < 2 ? 0.2 : -0.2, i % 2 ? -0.13 : 0.13, 0.02);
  MotionCommand c;
  c.gait = static_cast<GaitType>(9);
  CHECK(planner.update(m, c).status.gait_rejected);
  CHECK(planner.output().gait == GaitType::Stand);
}

TEST_CASE("gait scheduler params: check() names what is wrong") {
  GaitSchedulerParams<4> p;
  CHECK(p.check() == nullptr);
  auto bad = p;
  bad.gaits[3].duty = 0.0;
  CHECK(bad.check() != nullptr);
  bad = p;
  bad.gaits[2].offset[1] = 1.0;
  CHECK(bad.check() != nullptr);
  bad = p;
  bad.gaits[1].type = GaitType::Trot;
  CHECK(bad.check() != nullptr);
  bad = p;
  bad.gaits[4].period = std::nan("");
  CHECK(bad.check() != nullptr);
  bad = p;
  bad.gaits[0] = gaits::trot<4>();
  bad.gaits[0].type = GaitType::Stand;
  CHECK(bad.check() != nullptr);
  // Odd leg counts: a table of your own.
  std::array<Gait<3>, kGaitCount> table;
  for (int k = 0; k < kGaitCount; ++k) {
    table[k] = gaits::stand<3>();
    table[k].type = static_cast<GaitType>(k);
  }
  const GaitSchedulerParams<3> p3(table);
  CHECK(p3.check() == nullptr);
}

// Forced gaits drawn from valid and invalid values, random speeds and the
// occasional non-finite input: every output stays in range.
TEST_CASE("gait scheduler fuzz: random forced gaits, speeds and dt") {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> gait_value(-3, kGaitCount + 3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  GaitScheduler<4> s;
  GaitScheduler<6> s6;
  long bad_ticks = 0;
  std::optional<GaitType> forced;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    // A choice is held for 500 ticks (1 s), long enough to complete swings.
    if (k % 500 == 0)
      forced = u01(rng) < 0.2 ? std::nullopt : std::optional<GaitType>(static_cast<GaitType>(gait_value(rng)));
    double speed = 1.5 * u01(rng);
    if (u01(rng) < 0.001) speed = std::nan("");
    const double dt = u01(rng) < 0.001 ? -1.0 : kDt;
    s.update(dt, speed, forced);
    s6.update(dt, speed, forced);
    bool ok = isGaitType(s.gait()) && isGaitType(s6.gait());
    for (int i = 0; i < 4; ++i) {
      const LegSchedule& l = s.leg(i);
      ok = ok && l.phase >= 0.0 && l.phase < 1.0 && std::isfinite(l.elapsed) && l.time_left >= 0.0;
    }
    for (int i = 0; i < 6; ++i) ok = ok && s6.leg(i).phase >= 0.0 && s6.leg(i).phase < 1.0;
    if (forced && !isGaitType(*forced)) ok = ok && s.forcedRejected();
    bad_ticks += !ok;
  }
  CHECK(bad_ticks == 0);
}

}  // namespace gait_legs_test
