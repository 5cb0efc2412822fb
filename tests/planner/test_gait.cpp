// Gait presets and the scheduler's transition invariants.
#include <doctest/doctest.h>

#include <random>

#include "quadctl/planner/gait.hpp"

using namespace quadctl::planner;

namespace {
constexpr double kDt = 0.002;
constexpr int FL = 0, FR = 1, RL = 2, RR = 3;

struct Pattern {
  int ticks = 0, min_down = 99, max_down = -1, ticks_4 = 0, ticks_0 = 0;
  bool pairs_in_sync = true;      // FL == RR and FR == RL every tick
  bool pairs_alternate = true;    // never both pairs in swing at once
  std::array<int, 4> swings{};    // lift-offs per leg
  int max_swinging = 0;
};

Pattern runForced(GaitType g, double seconds_warmup, double seconds) {
  GaitScheduler<4> s;
  s.reset(GaitType::Stand);
  for (int k = 0; k < static_cast<int>(seconds_warmup / kDt); ++k) s.update(kDt, 0.0, g);
  Pattern p;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / kDt)); ++k) {
    s.update(kDt, 0.0, g);
    REQUIRE(s.gait() == g);
    const int down = s.stanceCount();
    p.ticks++;
    p.min_down = std::min(p.min_down, down);
    p.max_down = std::max(p.max_down, down);
    p.ticks_4 += down == 4;
    p.ticks_0 += down == 0;
    p.max_swinging = std::max(p.max_swinging, 4 - down);
    const auto st = [&](int i) { return s.leg(i).stance; };
    if (st(FL) != st(RR) || st(FR) != st(RL)) p.pairs_in_sync = false;
    if (!st(FL) && !st(FR)) p.pairs_alternate = false;
    for (int i = 0; i < 4; ++i) p.swings[i] += s.leg(i).lifted_off;
  }
  return p;
}
}  // namespace

TEST_CASE("gait presets: contact pattern over a period") {
  SUBCASE("stand: all four feet down") {
    const Pattern p = runForced(GaitType::Stand, 0.5, 2.0);
    CHECK(p.min_down == 4);
    CHECK(p.swings == std::array<int, 4>{0, 0, 0, 0});
  }
  SUBCASE("static-walk: one swing leg at a time, >= 3 feet down, each leg once per period") {
    const Gait<4> g = gaits::staticWalk();
    const Pattern p = runForced(GaitType::StaticWalk, 2 * g.period, 4 * g.period);
    CHECK(p.min_down == 3);
    CHECK(p.max_swinging == 1);
    CHECK(p.ticks_4 > 0);  // four-foot phases between swings
    CHECK(p.swings == std::array<int, 4>{4, 4, 4, 4});
  }
  SUBCASE("trot-walk: diagonal pairs with four-foot phases") {
    const Gait<4> g = gaits::trotWalk();
    const Pattern p = runForced(GaitType::TrotWalk, 2 * g.period, 4 * g.period);
    CHECK(p.pairs_in_sync);
    CHECK(p.pairs_alternate);
    CHECK(p.min_down == 2);
    CHECK(p.ticks_4 > 0);
    CHECK(p.ticks_0 == 0);
    CHECK(p.swings == std::array<int, 4>{4, 4, 4, 4});
  }
  SUBCASE("trot: diagonal pairs, exactly two feet down at all times") {
    const Gait<4> g = gaits::trot();
    CHECK(g.duty == 0.5);
    const Pattern p = runForced(GaitType::Trot, 2 * g.period, 4 * g.period);
    CHECK(p.pairs_in_sync);
    CHECK(p.pairs_alternate);
    CHECK(p.min_down == 2);
    CHECK(p.max_down == 2);
    CHECK(p.swings == std::array<int, 4>{4, 4, 4, 4});
  }
  SUBCASE("trot-run: diagonal pairs with a flight phase, duty < 0.5") {
    const Gait<4> g = gaits::trotRun();
    CHECK(g.duty < 0.5);
    const Pattern p = runForced(GaitType::TrotRun, 2 * g.period, 4 * g.period);
    CHECK(p.pairs_in_sync);
    CHECK(p.max_down == 2);
    CHECK(p.ticks_0 > 0);
    // Two flights per period of (0.5 - D) T each.
    CHECK(p.ticks_0 * kDt == doctest::Approx(4 * 2 * (0.5 - g.duty) * g.period).epsilon(0.05));
    CHECK(p.swings == std::array<int, 4>{4, 4, 4, 4});
  }
  SUBCASE("only trot-run has flight") {
    for (GaitType g : {GaitType::Stand, GaitType::StaticWalk, GaitType::TrotWalk, GaitType::Trot})
      CHECK(runForced(g, 1.0, 2.0).ticks_0 == 0);
  }
}

TEST_CASE("gait scheduler: phase, time left and durations are consistent") {
  GaitScheduler<4> s;
  const Gait<4> g = gaits::trot();
  for (int k = 0; k < 500; ++k) {
    s.update(kDt, 0.0, GaitType::Trot);
    for (int i = 0; i < 4; ++i) {
      const LegSchedule& l = s.leg(i);
      CHECK(l.phase >= 0.0);
      CHECK(l.phase < 1.0);
      if (!l.stance) {
        CHECK(l.swing_duration == doctest::Approx(g.swingDuration()));
        CHECK(l.time_left == doctest::Approx(l.swing_duration * (1.0 - l.phase)).epsilon(1e-9));
      } else if (k > 200) {
        CHECK(l.stance_duration == doctest::Approx(g.stanceDuration()).epsilon(0.02));
        CHECK(l.time_left == doctest::Approx(l.stance_duration * (1.0 - l.phase)).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("gait selection by speed, hysteresis and stop/start") {
  GaitScheduler<4> s;
  auto settle = [&](double v, double t) {
    for (int k = 0; k < static_cast<int>(t / kDt); ++k) s.update(kDt, v);
  };
  settle(0.0, 0.5);
  CHECK(s.gait() == GaitType::Stand);
  settle(0.10, 1.0);
  CHECK(s.gait() == GaitType::StaticWalk);
  settle(0.30, 1.0);
  CHECK(s.gait() == GaitType::TrotWalk);
  settle(0.46, 1.0);  // inside the band above the 0.45 boundary: stays
  CHECK(s.gait() == GaitType::TrotWalk);
  settle(0.60, 1.0);
  CHECK(s.gait() == GaitType::Trot);
  settle(0.44, 1.0);  // inside the band below the boundary: stays trot
  CHECK(s.gait() == GaitType::Trot);
  settle(1.20, 1.0);
  CHECK(s.gait() == GaitType::TrotRun);
  settle(0.89, 1.0);
  CHECK(s.gait() == GaitType::TrotRun);
  settle(0.80, 1.0);
  CHECK(s.gait() == GaitType::Trot);
  settle(0.0, 0.3);  // not yet stopped: needs stop_delay of ~zero command
  CHECK(s.gait() != GaitType::Stand);
  settle(0.0, 1.0);
  CHECK(s.gait() == GaitType::Stand);
  CHECK(s.stanceCount() == 4);
  settle(0.6, 0.01);  // start again straight into the gait for the speed
  CHECK(s.gait() == GaitType::Trot);
}

namespace {
// Checks every tick: a swing starts at phase 0, advances by dt/T_sw, keeps its
// duration and only ends once complete; gaits' support guarantees hold.
struct TransitionChecker {
  std::array<LegSchedule, 4> prev{};
  bool first = true;
  int violations = 0, switches = 0, swings_completed = 0;
  std::array<int, kGaitCount> visited{};
  GaitType last = GaitType::Stand;

  void check(const GaitScheduler<4>& s) {
    const GaitType g = s.gait();
    visited[static_cast<int>(g)]++;
    if (!first && g != last) switches++;
    last = g;
    const int down = s.stanceCount();
    if (down < s.activeGait().min_stance_legs) {
      violations++;
      { INFO("fewer feet down than " << gaitName(g) << " allows: " << down); CHECK(false); }
    }
    for (int i = 0; i < 4; ++i) {
      const LegSchedule& l = s.leg(i);
      if (first) continue;
      const LegSchedule& p = prev[i];
      if (!p.stance && !l.stance) {  // inside a swing
        const double step = kDt / p.swing_duration;
        if (std::abs(l.phase - p.phase - step) > 1e-9 || l.swing_duration != p.swing_duration) {
          violations++;
          { INFO("swing phase jumped, leg " << i << ": " << p.phase << " -> " << l.phase); CHECK(false); }
        }
      } else if (p.stance && !l.stance) {  // lift-off
        if (l.phase != 0.0 || !l.lifted_off) {
          violations++;
          { INFO("stance went into mid-swing, leg " << i << " phase " << l.phase); CHECK(false); }
        }
      } else if (!p.stance && l.stance) {  // touch-down: only a completed swing
        if (p.phase + kDt / p.swing_duration < 1.0 - 1e-9 || !l.touched_down) {
          violations++;
          { INFO("swing cut short, leg " << i << " at phase " << p.phase); CHECK(false); }
        }
        swings_completed++;
      }
    }
    prev = s.legs();
    first = false;
  }
};
}  // namespace

TEST_CASE("gait transitions: speed sweeps up and down never break a swing") {
  GaitScheduler<4> s;
  TransitionChecker c;
  const double T = 20.0;
  const int n = static_cast<int>(T / kDt);
  for (int k = 0; k <= n; ++k) {  // 0 -> 1.3 m/s
    s.update(kDt, 1.3 * k / n);
    c.check(s);
  }
  for (int k = n; k >= 0; --k) {  // and back to 0
    s.update(kDt, 1.3 * k / n);
    c.check(s);
  }
  for (int k = 0; k < 1000; ++k) {
    s.update(kDt, 0.0);
    c.check(s);
  }
  CHECK(c.violations == 0);
  for (int g = 0; g < kGaitCount; ++g) CHECK(c.visited[g] > 0);
  CHECK(c.switches >= 8);  // stand -> 4 gaits up, 3 down, -> stand
  CHECK(s.gait() == GaitType::Stand);
  CHECK(s.stanceCount() == 4);
  CHECK(c.swings_completed > 50);
}

TEST_CASE("gait transitions: random speed sequences and forced gaits") {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> speed(0.0, 1.4), hold(0.02, 0.8), u(0.0, 1.0);
  std::uniform_int_distribution<int> gait(0, kGaitCount - 1);
  GaitScheduler<4> s;
  TransitionChecker c;
  for (int seg = 0; seg < 600; ++seg) {
    const double v = u(rng) < 0.1 ? 0.0 : speed(rng);
    std::optional<GaitType> forced;
    if (u(rng) < 0.25) forced = static_cast<GaitType>(gait(rng));  // abrupt override switches
    const int ticks = static_cast<int>(hold(rng) / kDt);
    for (int k = 0; k < ticks; ++k) {
      s.update(kDt, v, forced);
      c.check(s);
    }
  }
  CHECK(c.violations == 0);
  CHECK(c.switches > 100);
  for (int g = 0; g < kGaitCount; ++g) CHECK(c.visited[g] > 0);
}
