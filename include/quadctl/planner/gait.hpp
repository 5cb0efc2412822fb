#pragma once
// Periodic gaits and the gait scheduler (the paper's Sect. 4.3 gait set,
// Fig. 12; the scheduler itself is not specified in the paper).
//
// Gait<Legs>: period T, duty factor D (stance fraction), per-leg lift-off
// offsets o_i. Leg i's reference cycle s_i = frac(theta - o_i), theta the
// gait clock in [0,1): swing for s_i in [0, 1-D), stance for [1-D, 1).
//
// GaitScheduler<Legs>: per-leg contact state machine driven by that
// reference, with these invariants (the tests check them):
//   * a swing, once started, always starts at phase 0 and runs its full
//     duration T_sw fixed at lift-off; its phase grows by exactly dt/T_sw per
//     tick until touch-down. Gait switches never cut it short or restart it.
//   * a stance leg lifts off only when its reference is in the first
//     `liftoff_window` fraction of a swing (a late lift-off lags the
//     reference a little; it never jumps into mid-swing), it has been down at
//     least `min_stance_time`, and lifting keeps at least
//     Gait::min_stance_legs feet down. Otherwise it waits (its stance is
//     lengthened) for the next reference lift-off.
//   * a switch waits, with no new lift-offs, until at least the new gait's
//     min_stance_legs feet are down (trot -> static-walk waits for the
//     swinging pair to land), so each gait's support guarantee also holds
//     right after a switch;
//   * on a switch the new gait clock is chosen to agree with the legs: if a
//     leg swings, the new reference puts that leg at the same swing phase; if
//     none swings, the leg that has been down longest lifts first.
// Stance phase is elapsed / (elapsed + time to the next reference lift-off),
// so it may be re-timed by a switch (allowed: the foot is on the ground).
//
// Auto selection (GaitSchedulerParams): static-walk below 0.15 m/s,
// trot-walk to 0.45, trot to 0.9, trot-run above, each boundary with a
// +-0.03 m/s hysteresis band and a 0.3 s minimum dwell; stand after 0.5 s
// below 0.02 m/s, start again above 0.05 m/s.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

namespace quadctl::planner {

/// The gait set of the paper's Sect. 4.3: Stand (all feet down), StaticWalk (one
/// leg at a time), TrotWalk (diagonal pairs, D = 0.6), Trot (D = 0.5), TrotRun
/// (D = 0.4, flight phases). Indexes GaitSchedulerParams::gaits.
enum class GaitType : int { Stand = 0, StaticWalk = 1, TrotWalk = 2, Trot = 3, TrotRun = 4 };
inline constexpr int kGaitCount = 5;  ///< number of GaitType enumerators

/// True for the enumerators of GaitType (a value cast from an integer may be none).
constexpr bool isGaitType(GaitType g) {
  return static_cast<int>(g) >= 0 && static_cast<int>(g) < kGaitCount;
}

/// Name of a gait for logs ("unknown" for a value that is no enumerator).
inline const char* gaitName(GaitType g) {
  switch (g) {
    case GaitType::Stand: return "stand";
    case GaitType::StaticWalk: return "static-walk";
    case GaitType::TrotWalk: return "trot-walk";
    case GaitType::Trot: return "trot";
    case GaitType::TrotRun: return "trot-run";
  }
  return "unknown";
}

/// x modulo 1, in [0, 1) (gait clock and phase arithmetic).
inline double wrap01(double x) {
  x -= std::floor(x);
  return x >= 1.0 ? 0.0 : x;  // floor rounding can leave exactly 1
}

/// One periodic gait: period, duty factor and per-leg lift-off phase.
template <int Legs>
struct Gait {
  static_assert(Legs >= 1, "a gait needs legs");
  GaitType type = GaitType::Stand;  ///< which gait this is (its index in GaitSchedulerParams::gaits)
  double period = 0.5;                ///< s
  double duty = 1.0;                  ///< stance fraction of the period, (0, 1]; 1 = never lifts
  std::array<double, Legs> offset{};  ///< lift-off phase of each leg in the gait clock, [0, 1)
  int min_stance_legs = Legs;         ///< lift-off guard (matters during transitions)

  double stanceDuration() const { return duty * period; }  ///< s, T_st = duty * period
  double swingDuration() const { return (1.0 - duty) * period; }  ///< s, T_sw = (1 - duty) * period
  bool moving() const { return duty < 1.0; }  ///< duty < 1: some leg lifts
  /// Reference cycle of `leg` at gait clock theta: [0, 1-D) swing, [1-D, 1) stance.
  double legCycle(int leg, double theta) const { return wrap01(theta - offset[leg]); }
  bool inStance(int leg, double theta) const { return !moving() || legCycle(leg, theta) >= 1.0 - duty; }  ///< leg is in its reference stance at gait clock theta (in [0, 1))
};

// ---- presets for any even leg count (values for the A1) ----
// Legs are numbered in (left, right) pairs from front to rear: leg i is on
// side i % 2 (0 left, 1 right) of pair i / 2, so a quadruped is FL, FR, RL,
// RR and a hexapod L1, R1, L2, R2, L3, R3. With that numbering the trot's
// diagonal pairs generalise to alternating groups (a hexapod's tripod) and
// the static walk to a wave gait. Odd leg counts have no pairs: the presets
// reject them at compile time (fill GaitSchedulerParams::gaits yourself).
namespace gaits {
/// All feet down.
template <int Legs = 4>
Gait<Legs> stand() {
  Gait<Legs> g;
  g.type = GaitType::Stand;
  g.period = 0.5;
  g.duty = 1.0;
  g.min_stance_legs = Legs;
  return g;
}

/// Wave gait: one leg at a time, each side from rear to front, left side
/// first (the quadruped's lateral sequence RL, FL, RR, FR). The swing
/// fraction 0.8 / Legs leaves all-feet-down phases of 0.2 T / Legs between
/// swings, so at least Legs - 1 feet are always down. (The body reference
/// does not shift the CoM over the support polygon -- the paper has no such
/// step; the force QP balances the Legs - 1 foot phases.)
template <int Legs = 4>
Gait<Legs> wave(double period = 1.0) {
  static_assert(Legs >= 2 && Legs % 2 == 0, "the wave preset numbers legs in (left, right) pairs: even leg count");
  constexpr int pairs = Legs / 2;
  Gait<Legs> g;
  g.type = GaitType::StaticWalk;
  g.period = period;
  g.duty = 1.0 - 0.8 / Legs;
  for (int i = 0; i < Legs; ++i) {
    const int pair = i / 2, side = i % 2;
    g.offset[i] = static_cast<double>(side * pairs + (pairs - 1 - pair)) / Legs;
  }
  g.min_stance_legs = Legs - 1;
  return g;
}

/// Two alternating groups (leg i in group (pair + side) % 2): the trot's
/// diagonal pairs on a quadruped, the tripod on a hexapod. Duty > 0.5 has
/// all-feet-down phases, 0.5 exactly half the feet down, < 0.5 flight phases.
template <int Legs = 4>
Gait<Legs> alternating(GaitType type, double period, double duty, int min_stance_legs) {
  static_assert(Legs >= 2 && Legs % 2 == 0, "alternating groups need legs in (left, right) pairs: even leg count");
  Gait<Legs> g;
  g.type = type;
  g.period = period;
  g.duty = duty;
  for (int i = 0; i < Legs; ++i) g.offset[i] = ((i / 2 + i % 2) % 2) * 0.5;
  g.min_stance_legs = min_stance_legs;
  return g;
}

/// Static walk = the wave gait, D = 0.8 on a quadruped (>= 3 feet down).
template <int Legs = 4>
Gait<Legs> staticWalk() { return wave<Legs>(1.0); }
/// Alternating groups, D = 0.6: all-feet phases between group swings.
template <int Legs = 4>
Gait<Legs> trotWalk() { return alternating<Legs>(GaitType::TrotWalk, 0.5, 0.6, Legs / 2); }
/// Alternating groups, D = 0.5: exactly half the feet down at all times.
template <int Legs = 4>
Gait<Legs> trot() { return alternating<Legs>(GaitType::Trot, 0.4, 0.5, Legs / 2); }
/// Alternating groups, D = 0.4: two flight phases of 0.1 T per cycle.
template <int Legs = 4>
Gait<Legs> trotRun() { return alternating<Legs>(GaitType::TrotRun, 0.4, 0.4, 0); }
/// The hexapod's tripod (L1, R2, L3 / R1, L2, R3), D = 0.5.
template <int Legs = 6>
Gait<Legs> tripod() { return trot<Legs>(); }
}  // namespace gaits

/// One leg's schedule after GaitScheduler::update().
struct LegSchedule {
  bool stance = true;  ///< the foot is (planned) down
  double phase = 0.0;           ///< [0, 1) within the current stance or swing
  double elapsed = 0.0;         ///< s since the current stance/swing began
  double time_left = std::numeric_limits<double>::infinity();  ///< s; +inf in a stance that never ends (stand)
  double swing_duration = 0.0;  ///< swing: this swing's T_sw; stance: the next swing's (0 in stand)
  double stance_duration = std::numeric_limits<double>::infinity();  ///< stance: planned total; swing: the gait's T_st
  bool lifted_off = false;      ///< this update started the swing (phase 0)
  bool touched_down = false;    ///< this update ended a swing
};

/// The gait table and the speed-based selection rules of GaitScheduler (file comment).
template <int Legs>
struct GaitSchedulerParams {
  /// Indexed by GaitType (gaits[k].type == GaitType(k)); the defaults are
  /// the presets above for any even leg count.
  std::array<Gait<Legs>, kGaitCount> gaits;
  /// Auto selection on the commanded speed (m/s; the planner passes
  /// |v_xy| + turn_radius |w_z|) between the moving gaits StaticWalk..TrotRun:
  /// go up from gait k to k+1 above up_speed[k], down below down_speed[k].
  /// Boundaries at 0.15 / 0.45 / 0.9 m/s with a +-0.03 m/s hysteresis band.
  std::array<double, 3> up_speed{0.18, 0.48, 0.93};
  std::array<double, 3> down_speed{0.12, 0.42, 0.87};  ///< m/s, go down from gait k+1 to k below down_speed[k]
  double start_speed = 0.05;   ///< stand -> moving above this
  double stop_speed = 0.02;    ///< moving -> stand after `stop_delay` s below this
  double stop_delay = 0.5;     ///< s
  double min_dwell = 0.3;      ///< s in a moving gait before auto selection changes it again
  double liftoff_window = 0.25;  ///< fraction of the reference swing in which a late lift-off is still allowed
  double min_stance_time = 0.04;  ///< s a foot stays down after touch-down before it may lift again

  /// The presets, for an even leg count.
  GaitSchedulerParams() {
    static_assert(Legs % 2 == 0,
                  "the gait presets number legs in (left, right) pairs; for an odd leg count "
                  "define your own gaits (Gait<Legs>) and a GaitSchedulerParams without presets");
    gaits = {gaits::stand<Legs>(), gaits::staticWalk<Legs>(), gaits::trotWalk<Legs>(), gaits::trot<Legs>(),
             gaits::trotRun<Legs>()};
  }
  /// Your own gait table (any leg count), indexed by GaitType.
  explicit GaitSchedulerParams(const std::array<Gait<Legs>, kGaitCount>& table) : gaits(table) {}

  /// nullptr if usable, else what is wrong (checked by the scheduler's users
  /// at configuration time; the scheduler itself never indexes out of range).
  const char* check() const {
    for (int k = 0; k < kGaitCount; ++k) {
      const Gait<Legs>& g = gaits[k];
      if (static_cast<int>(g.type) != k) return "gaits[k].type must be GaitType(k)";
      if (!(g.period > 0.0) || !std::isfinite(g.period)) return "gait period must be finite and > 0";
      if (!(g.duty > 0.0 && g.duty <= 1.0)) return "gait duty factor must be in (0, 1]";
      if (g.min_stance_legs < 0 || g.min_stance_legs > Legs) return "gait min_stance_legs must be in [0, Legs]";
      for (double o : g.offset)
        if (!(o >= 0.0 && o < 1.0)) return "gait offsets must be in [0, 1)";
    }
    if (gaits[0].moving()) return "gaits[Stand] must have duty 1";
    return nullptr;
  }
};

/// Per-leg stance / swing schedule with speed-based gait selection and safe
/// transitions (file comment). Heap-free, never throws.
template <int Legs>
class GaitScheduler {
 public:
  using Params = GaitSchedulerParams<Legs>;  ///< settings

  explicit GaitScheduler(const Params& p = Params()) : p_(p) { reset(); }  ///< All feet down in Stand.

  /// All feet down, gait `g` (its clock set so the first lift-off is due now).
  void reset(GaitType g = GaitType::Stand) {
    if (!isGaitType(g)) g = GaitType::Stand;
    for (auto& l : legs_) {
      l = LegSchedule();
      l.elapsed = p_.min_stance_time;  // feet start settled: free to lift at once
    }
    for (auto& t : swing_T_) t = 0.0;
    gait_ = GaitType::Stand;
    theta_ = 0.0;
    dwell_ = 0.0;
    still_ = 0.0;
    switched_ = false;
    forced_rejected_ = false;
    last_moving_ = GaitType::Trot;
    if (g != GaitType::Stand) switchTo(g);
    refreshOutputs();
  }

  /// Advance by dt. The gait is `forced` if given, else chosen from
  /// commanded_speed (m/s, >= 0) with hysteresis and stop/start logic. A
  /// forced value that is no GaitType enumerator (an integer cast) is
  /// rejected: stand is used and forcedRejected() is set for this update.
  void update(double dt, double commanded_speed, std::optional<GaitType> forced = std::nullopt) noexcept {
    if (!(dt > 0.0) || !std::isfinite(dt)) return;
    if (!std::isfinite(commanded_speed)) commanded_speed = 0.0;
    switched_ = false;
    forced_rejected_ = forced && !isGaitType(*forced);
    for (auto& l : legs_) l.lifted_off = l.touched_down = false;

    const GaitType want = forced_rejected_ ? GaitType::Stand : forced ? *forced : select(dt, commanded_speed);
    dwell_ += dt;
    {
      const Gait<Legs>& G = activeGait();
      if (G.moving()) theta_ = wrap01(theta_ + dt / G.period);
    }
    // Touch-downs first, so feet landing this tick count for the guards below.
    for (int i = 0; i < Legs; ++i) {
      LegSchedule& l = legs_[i];
      l.elapsed += dt;
      if (!l.stance && l.elapsed >= swing_T_[i] - 1e-9) {
        l.stance = true;
        l.elapsed = 0.0;
        l.touched_down = true;
      }
    }
    int down = stanceCount();
    // A switch waits (with no new lift-offs) until enough feet are down for
    // the new gait, e.g. trot -> static-walk waits for the swinging pair.
    if (want != gait_ && down >= p_.gaits[static_cast<int>(want)].min_stance_legs) switchTo(want);
    const Gait<Legs>& G = activeGait();
    if (want == gait_ && G.moving()) {
      const double sw = 1.0 - G.duty;
      for (int i = 0; i < Legs; ++i) {
        LegSchedule& l = legs_[i];
        if (!l.stance || l.touched_down) continue;
        double s = G.legCycle(i, theta_);
        if (s > 1.0 - 1e-9) s = 0.0;  // clock round-off just before the lift-off instant
        if (s < p_.liftoff_window * sw && l.elapsed >= p_.min_stance_time - 1e-12 &&
            down - 1 >= G.min_stance_legs) {
          l.stance = false;
          l.elapsed = 0.0;
          l.lifted_off = true;
          swing_T_[i] = G.swingDuration();
          --down;
        }
      }
    }
    refreshOutputs();
  }

  const LegSchedule& leg(int i) const { return legs_[i]; }  ///< schedule of leg i after the last update()
  const std::array<LegSchedule, Legs>& legs() const { return legs_; }  ///< every leg's schedule
  GaitType gait() const { return gait_; }  ///< the gait in effect (a requested switch may still wait for feet to land)
  const Gait<Legs>& activeGait() const { return p_.gaits[static_cast<int>(gait_)]; }  ///< parameters of gait()
  double gaitClock() const { return theta_; }  ///< gait clock theta in [0, 1), advanced by dt / period in a moving gait
  bool switched() const { return switched_; }  ///< the gait changed in the last update
  bool forcedRejected() const { return forced_rejected_; }  ///< the last update's forced gait was invalid
  /// Legs currently in stance.
  int stanceCount() const {
    int n = 0;
    for (const auto& l : legs_) n += l.stance ? 1 : 0;
    return n;
  }
  /// T_st for the foothold planner (eq. 10): the active gait's, or in stand
  /// the last moving gait's (legs still finishing a swing).
  double nominalStanceDuration() const {
    const Gait<Legs>& G = activeGait();
    return G.moving() ? G.stanceDuration() : p_.gaits[static_cast<int>(last_moving_)].stanceDuration();
  }
  const Params& params() const { return p_; }  ///< settings

 private:
  GaitType select(double dt, double v) {
    if (gait_ == GaitType::Stand) {
      if (v <= p_.start_speed) return GaitType::Stand;
      int k = 0;
      while (k < 3 && v > p_.up_speed[k]) ++k;
      return static_cast<GaitType>(1 + k);
    }
    still_ = v < p_.stop_speed ? still_ + dt : 0.0;
    if (still_ >= p_.stop_delay) return GaitType::Stand;
    if (dwell_ < p_.min_dwell) return gait_;
    int k = static_cast<int>(gait_) - 1;
    while (k < 3 && v > p_.up_speed[k]) ++k;
    while (k > 0 && v < p_.down_speed[k - 1]) --k;
    return static_cast<GaitType>(1 + k);
  }

  void switchTo(GaitType g) {
    gait_ = g;
    switched_ = true;
    dwell_ = 0.0;
    still_ = 0.0;
    const Gait<Legs>& G = activeGait();
    if (!G.moving()) return;
    last_moving_ = g;
    // Re-time the clock to agree with the legs (see the header comment).
    int swing_leg = -1, longest = -1;
    double best_phase = -1.0;
    for (int i = 0; i < Legs; ++i) {
      const LegSchedule& l = legs_[i];
      if (!l.stance) {
        const double ph = l.elapsed / swing_T_[i];
        if (ph > best_phase) {
          best_phase = ph;
          swing_leg = i;
        }
      } else if (longest < 0 || l.elapsed > legs_[longest].elapsed + 1e-12) {
        longest = i;
      }
    }
    if (swing_leg >= 0) {
      theta_ = wrap01(G.offset[swing_leg] + std::min(best_phase, 1.0) * (1.0 - G.duty));
    } else if (longest >= 0) {
      theta_ = wrap01(G.offset[longest]);
    }
  }

  void refreshOutputs() {
    const Gait<Legs>& G = activeGait();
    const double inf = std::numeric_limits<double>::infinity();
    for (int i = 0; i < Legs; ++i) {
      LegSchedule& l = legs_[i];
      if (!l.stance) {
        l.swing_duration = swing_T_[i];
        l.phase = std::min(l.elapsed / swing_T_[i], std::nextafter(1.0, 0.0));
        l.time_left = std::max(0.0, swing_T_[i] - l.elapsed);
        l.stance_duration = nominalStanceDuration();
        continue;
      }
      l.swing_duration = G.swingDuration();
      if (!G.moving()) {
        l.time_left = inf;
        l.stance_duration = inf;
        l.phase = 0.0;
        continue;
      }
      // Time to the next reference lift-off (s = 0 of the leg cycle).
      const double s = G.legCycle(i, theta_);
      l.time_left = (s == 0.0 ? 0.0 : 1.0 - s) * G.period;
      l.stance_duration = l.elapsed + l.time_left;
      l.phase = l.stance_duration > 0.0 ? std::min(l.elapsed / l.stance_duration, std::nextafter(1.0, 0.0)) : 0.0;
    }
  }

  Params p_;
  std::array<LegSchedule, Legs> legs_{};
  std::array<double, Legs> swing_T_{};
  GaitType gait_ = GaitType::Stand;
  GaitType last_moving_ = GaitType::Trot;
  double theta_ = 0.0;
  double dwell_ = 0.0;
  double still_ = 0.0;
  bool switched_ = false;
  bool forced_rejected_ = false;
};

}  // namespace quadctl::planner
