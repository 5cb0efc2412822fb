// Swing reference, eqs. 11-16 as corrected in NOTES.md.
#include <doctest/doctest.h>

#include "quadctl/planner/swing.hpp"

using namespace quadctl;
using namespace quadctl::planner;

namespace {
const Vec3 kStart(0.10, -0.05, 0.00);
const Vec3 kEnd(0.25, 0.02, 0.03);  // lands 3 cm higher: exercises both height halves
constexpr double kH = 0.08, kT = 0.2;

SwingSample at(double t) { return swingReference(kStart, kEnd, kH, t / kT, kT); }
}  // namespace

TEST_CASE("swing: velocity and acceleration are the time derivatives of position") {
  const double h = 1e-6;
  double worst_v = 0.0, worst_a = 0.0;
  for (int k = 1; k < 200; ++k) {
    const double t = kT * k / 200.0;
    if (std::abs(t - 0.5 * kT) < 2 * h) continue;  // acceleration jumps at the apex when z_e != z_s
    const SwingSample s = at(t), sp = at(t + h), sm = at(t - h);
    const Vec3 v_num = (sp.pos - sm.pos) / (2 * h);
    const Vec3 a_num = (sp.vel - sm.vel) / (2 * h);
    worst_v = std::max(worst_v, (v_num - s.vel).cwiseAbs().maxCoeff());
    worst_a = std::max(worst_a, (a_num - s.acc).cwiseAbs().maxCoeff() / std::max(1.0, s.acc.norm()));
  }
  CHECK(worst_v < 1e-6);
  CHECK(worst_a < 1e-6);
}

TEST_CASE("swing: continuity at phi = 0.5, zero velocity at lift-off and touch-down, apex") {
  const double e = 1e-9;
  const SwingSample lo = swingReference(kStart, kEnd, kH, 0.5 - e, kT);
  const SwingSample hi = swingReference(kStart, kEnd, kH, 0.5 + e, kT);
  const SwingSample mid = swingReference(kStart, kEnd, kH, 0.5, kT);
  CHECK((lo.pos - hi.pos).norm() < 1e-8);
  CHECK((lo.vel - hi.vel).norm() < 1e-6);
  CHECK(mid.pos.z() == doctest::Approx(kStart.z() + kH).epsilon(1e-12));  // apex at z_s + h_f
  CHECK(std::abs(mid.vel.z()) < 1e-12);
  // Apex is the maximum height over the swing.
  double zmax = -1.0;
  for (int k = 0; k <= 1000; ++k) zmax = std::max(zmax, swingReference(kStart, kEnd, kH, k / 1000.0, kT).pos.z());
  CHECK(zmax == doctest::Approx(kStart.z() + kH).epsilon(1e-12));

  const SwingSample s0 = swingReference(kStart, kEnd, kH, 0.0, kT);
  const SwingSample s1 = swingReference(kStart, kEnd, kH, 1.0, kT);
  CHECK((s0.pos - kStart).norm() < 1e-15);
  CHECK((s1.pos - kEnd).norm() < 1e-15);
  CHECK(s0.vel.norm() < 1e-15);
  CHECK(s1.vel.norm() < 1e-15);
  // Horizontal midpoint of the Bezier is the midpoint of start and end.
  CHECK((mid.pos.head<2>() - 0.5 * (kStart + kEnd).head<2>()).norm() < 1e-15);
  // Peak horizontal speed: B'(0.5) = 1.5 -> 1.5 |d| / T (catches a T_sw^2 as printed in eq. 14).
  CHECK(mid.vel.head<2>().norm() == doctest::Approx(1.5 * (kEnd - kStart).head<2>().norm() / kT));
}
