// Foothold planner, eq. 10.
#include <doctest/doctest.h>

#include "quadctl/planner/foothold.hpp"

using namespace quadctl;
using namespace quadctl::planner;

TEST_CASE("foothold: eq. 10 term by term, ground projection and reach") {
  FootholdParams<4> p;
  p.predict_touchdown = false;
  p.ground_height = 0.01;
  FootholdPlanner<4> fp(p);
  const Vec3 pc(1.0, 2.0, 0.3), v(0.5, -0.1, 0.2), vd(0.4, 0.0, 0.0);
  const double yaw = 0.3, T_st = 0.2;
  for (int i = 0; i < 4; ++i) {
    const Vec3 l = rotZ(yaw) * p.hip_offset[i];
    Vec3 expect = pc + l + 0.5 * T_st * Vec3(v.x(), v.y(), 0) + p.K * Vec3(v.x() - vd.x(), v.y() - vd.y(), 0);
    expect.z() = 0.01;
    const Vec3 got = fp.plan(i, pc, v, yaw, 0.0, vd, 0.0, T_st, 0.1);
    CHECK((got - expect).norm() < 1e-14);
  }
  // Yaw rate adds the hip's tangential velocity w x l.
  const Vec3 l0 = p.hip_offset[0];
  const Vec3 a = fp.plan(0, Vec3::Zero(), Vec3::Zero(), 0.0, 1.0, Vec3::Zero(), 0.0, T_st, 0.0);
  const Vec3 v_hip = Vec3(0, 0, 1).cross(l0);
  CHECK((a.head<2>() - (l0 + (0.5 * T_st + p.K) * v_hip).head<2>()).norm() < 1e-14);
  // Reach clamp: a huge velocity error stays within max_reach of the hip.
  const Vec3 far = fp.plan(1, pc, Vec3(20.0, 0, 0), 0.0, 0.0, Vec3::Zero(), 0.0, T_st, 0.0);
  const Vec3 hip = pc + p.hip_offset[1];
  CHECK(std::hypot(far.x() - hip.x(), far.y() - hip.y()) == doctest::Approx(p.max_reach));
  CHECK(far.x() > hip.x());
}

TEST_CASE("foothold: touch-down prediction moves the hip along the reference") {
  FootholdPlanner<4> fp;  // predict_touchdown on
  const Vec3 pc(0.0, 0.0, 0.3), vd(0.5, 0.0, 0.0);
  const double t_left = 0.1;
  const Vec3 a = fp.plan(0, pc, vd, 0.0, 0.0, vd, 0.0, 0.2, t_left);
  const Vec3 b = fp.plan(0, pc + vd * 0.05, vd, 0.0, 0.0, vd, 0.0, 0.2, t_left - 0.05);
  CHECK((a - b).norm() < 1e-14);  // steady walking: the target does not slide during the swing
  CHECK(a.x() == doctest::Approx(fp.params().hip_offset[0].x() + vd.x() * t_left + 0.5 * 0.2 * vd.x()));
}
