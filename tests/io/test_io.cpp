// URDF loader tests: the project A1, the Unitree A1, template generality,
// rejection of bad files, and the fixed-joint merge.
#include <doctest/doctest.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "quadctl/io/urdf.hpp"

#include "quadctl/quadctl.hpp"

using namespace quadctl;

namespace {

using A1 = UrdfModel<4, 3>;

const std::string kProjectA1 = std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf";
const std::string kSharedA1 = std::string(QUADCTL_SHARED_DIR) + "/models/unitree_a1/a1.urdf";

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  REQUIRE_MESSAGE(f.good(), "cannot read " << path);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Replace the first `from` found after `anchor` (both must exist).
std::string replaceAfter(std::string xml, const std::string& anchor, const std::string& from,
                         const std::string& to) {
  const size_t a = xml.find(anchor);
  REQUIRE_MESSAGE(a != std::string::npos, "anchor not found: " << anchor);
  const size_t p = xml.find(from, a);
  REQUIRE_MESSAGE(p != std::string::npos, "text not found after anchor: " << from);
  return xml.replace(p, from.size(), to);
}

/// Remove the text from `begin` up to and including `end` (first after begin).
std::string cut(std::string xml, const std::string& begin, const std::string& end) {
  const size_t a = xml.find(begin);
  REQUIRE_MESSAGE(a != std::string::npos, "not found: " << begin);
  const size_t b = xml.find(end, a);
  REQUIRE(b != std::string::npos);
  return xml.erase(a, b + end.size() - a);
}

std::string insertBefore(std::string xml, const std::string& anchor, const std::string& text) {
  const size_t a = xml.find(anchor);
  REQUIRE_MESSAGE(a != std::string::npos, "anchor not found: " << anchor);
  return xml.insert(a, text);
}

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
std::string vec(double a, double b, double c) { return num(a) + " " + num(b) + " " + num(c); }

std::string inertialXml(double m, const Vec3& com, const Vec3& rpy, const Mat3& I) {
  return "<inertial><origin xyz='" + vec(com.x(), com.y(), com.z()) + "' rpy='" +
         vec(rpy.x(), rpy.y(), rpy.z()) + "'/><mass value='" + num(m) + "'/><inertia ixx='" +
         num(I(0, 0)) + "' ixy='" + num(I(0, 1)) + "' ixz='" + num(I(0, 2)) + "' iyy='" +
         num(I(1, 1)) + "' iyz='" + num(I(1, 2)) + "' izz='" + num(I(2, 2)) + "'/></inertial>";
}
std::string boxInertial(double m, const Vec3& com = Vec3::Zero(), const Vec3& rpy = Vec3::Zero(),
                        double a = 0.1, double b = 0.05, double c = 0.03) {
  Mat3 I = Mat3::Zero();
  I(0, 0) = m * (b * b + c * c) / 12.0;
  I(1, 1) = m * (a * a + c * c) / 12.0;
  I(2, 2) = m * (a * a + b * b) / 12.0;
  return inertialXml(m, com, rpy, I);
}

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const Vec3& xyz, const std::string& axis, const std::string& type = "revolute",
                     const std::string& rpy = "0 0 0") {
  std::string s = "<joint name='" + name + "' type='" + type + "'><origin xyz='" +
                  vec(xyz.x(), xyz.y(), xyz.z()) + "' rpy='" + rpy + "'/><parent link='" + parent +
                  "'/><child link='" + child + "'/><axis xyz='" + axis + "'/>";
  if (type == "revolute") s += "<limit lower='-1.5' upper='1.5' effort='20' velocity='10'/>";
  return s + "</joint>";
}
std::string fixedJoint(const std::string& name, const std::string& parent, const std::string& child,
                       const Vec3& xyz, const std::string& rpy = "0 0 0") {
  return "<joint name='" + name + "' type='fixed'><origin xyz='" + vec(xyz.x(), xyz.y(), xyz.z()) +
         "' rpy='" + rpy + "'/><parent link='" + parent + "'/><child link='" + child + "'/></joint>";
}
std::string footLink(const std::string& name, double r = 0.015) {
  return "<link name='" + name + "'><collision><geometry><sphere radius='" + num(r) +
         "'/></geometry></collision></link>";
}

// ---- generated robots ---------------------------------------------------------

struct HexLeg {
  std::string name;
  double x, y;
  double coxa_mass;
};
// Deliberately listed out of order in the XML.
const HexLeg kHexLegs[6] = {{"R2", 0.0, -0.12, 0.15}, {"L1", 0.25, 0.1, 0.11},
                            {"L3", -0.25, 0.1, 0.13}, {"R1", 0.25, -0.1, 0.14},
                            {"L2", 0.0, 0.12, 0.12},  {"R3", -0.25, -0.1, 0.16}};

/// A hexapod: body + 6 legs of 3 joints (coxa continuous about z, femur and
/// tibia revolute about x), each ending in a fixed foot with a sphere.
std::string hexapodXml() {
  std::string s = "<robot name='hexapod'><link name='body'>" + boxInertial(2.0, Vec3(0.01, 0, 0)) +
                  "</link>";
  for (const auto& L : kHexLegs) {
    const double side = L.y > 0 ? 1.0 : -1.0;
    s += revolute(L.name + "_coxa_joint", "body", L.name + "_coxa", Vec3(L.x, L.y, 0), "0 0 1",
                  "continuous");
    s += "<link name='" + L.name + "_coxa'>" + boxInertial(L.coxa_mass, Vec3(0, side * 0.02, 0)) + "</link>";
    s += revolute(L.name + "_femur_joint", L.name + "_coxa", L.name + "_femur", Vec3(0, side * 0.04, 0),
                  "1 0 0");
    s += "<link name='" + L.name + "_femur'>" + boxInertial(0.2, Vec3(0, side * 0.05, 0)) + "</link>";
    s += revolute(L.name + "_tibia_joint", L.name + "_femur", L.name + "_tibia", Vec3(0, side * 0.1, 0),
                  "1 0 0");
    s += "<link name='" + L.name + "_tibia'>" + boxInertial(0.1, Vec3(0, 0, -0.06)) + "</link>";
    s += fixedJoint(L.name + "_foot_joint", L.name + "_tibia", L.name + "_foot", Vec3(0, 0, -0.12));
    s += footLink(L.name + "_foot");
  }
  return s + "</robot>";
}

/// A small quadruped (legs named A..D, not FL/FR/...), 3 joints per leg.
/// With split = true the thigh is two links joined by a fixed joint; with
/// split = false it is one link carrying the merged inertial given.
struct ThighParts {
  double m1 = 0.7, m2 = 0.4;
  Vec3 c1 = Vec3(0.01, -0.02, -0.05), rpy1 = Vec3(0.3, -0.2, 0.5);
  Mat3 I1 = (Mat3() << 0.004, 0.0002, -0.0001, 0.0002, 0.0035, 0.0003, -0.0001, 0.0003, 0.0012).finished();
  Vec3 fixed_xyz = Vec3(0.02, 0.01, -0.11), fixed_rpy = Vec3(-0.4, 0.7, 1.1);
  Vec3 c2 = Vec3(-0.01, 0.005, -0.03), rpy2 = Vec3(1.0, 0.1, -0.6);
  Mat3 I2 = (Mat3() << 0.002, -0.0001, 0.0, -0.0001, 0.0018, 0.0001, 0.0, 0.0001, 0.0009).finished();
};

std::string quadXml(bool split, const ThighParts& P, const std::string& merged_inertial = "") {
  std::string s = "<robot name='quad'><link name='torso'>" + boxInertial(5.0, Vec3(0.0, 0.0, 0.01)) + "</link>";
  const char* names[4] = {"A", "B", "C", "D"};
  const double xs[4] = {-0.2, 0.2, -0.2, 0.2}, ys[4] = {-0.1, -0.1, 0.1, 0.1};  // RR, FR, RL, FL
  for (int l = 0; l < 4; ++l) {
    const std::string n = names[l];
    s += revolute(n + "_j1", "torso", n + "_hip", Vec3(xs[l], ys[l], 0), "1 0 0");
    s += "<link name='" + n + "_hip'>" + boxInertial(0.5) + "</link>";
    s += revolute(n + "_j2", n + "_hip", n + "_thigh", Vec3(0, ys[l] > 0 ? 0.08 : -0.08, 0), "0 1 0",
                  "revolute", "0.1 0.2 0.3");
    if (split) {
      s += "<link name='" + n + "_thigh'>" +
           inertialXml(P.m1, P.c1, P.rpy1, P.I1) + "</link>";
      s += fixedJoint(n + "_thigh_split", n + "_thigh", n + "_thigh_lower", P.fixed_xyz,
                      vec(P.fixed_rpy.x(), P.fixed_rpy.y(), P.fixed_rpy.z()));
      s += "<link name='" + n + "_thigh_lower'>" + inertialXml(P.m2, P.c2, P.rpy2, P.I2) + "</link>";
    } else {
      s += "<link name='" + n + "_thigh'>" + merged_inertial + "</link>";
    }
    s += revolute(n + "_j3", n + "_thigh", n + "_shank", Vec3(0, 0, -0.2), "0 1 0");
    s += "<link name='" + n + "_shank'>" + boxInertial(0.2, Vec3(0, 0, -0.1)) + "</link>";
    s += fixedJoint(n + "_tip", n + "_shank", n + "_foot", Vec3(0, 0, -0.2));
    s += footLink(n + "_foot", 0.02);
  }
  return s + "</robot>";
}

void requireThrowsWith(const std::function<void()>& f, const std::vector<std::string>& needles,
                       const std::string& what) {
  INFO("case: " << what);
  bool thrown = false;
  try {
    f();
  } catch (const UrdfError& e) {
    thrown = true;
    const std::string msg = e.what();
    INFO("message: " << msg);
    for (const auto& n : needles) CHECK_MESSAGE(msg.find(n) != std::string::npos, "missing '" << n << "'");
    MESSAGE(what << " -> " << msg);
  }
  CHECK_MESSAGE(thrown, "no UrdfError");
}

double sumOfLinkMasses(const std::string& path) {
  const auto m = urdf::parseURDFFile(path);
  REQUIRE(m);
  double s = 0.0;
  for (const auto& kv : m->links_)
    if (kv.second->inertial) s += kv.second->inertial->mass;
  return s;
}

void checkSameModel(const A1& a, const A1& b, double tol) {
  CHECK(a.joint_names == b.joint_names);
  CHECK(a.foot_names == b.foot_names);
  CHECK(a.leg_names == b.leg_names);
  const auto &A = a.model, &B = b.model;
  auto sameInertia = [tol](const Inertia& x, const Inertia& y) {
    CHECK(std::abs(x.m - y.m) <= tol);
    CHECK((x.c - y.c).norm() <= tol);
    CHECK((x.Ic - y.Ic).norm() <= tol);
  };
  sameInertia(A.base_inertia, B.base_inertia);
  for (int i = 0; i < 12; ++i) {
    INFO("joint " << a.joint_names[static_cast<size_t>(i)]);
    CHECK((A.joint_placement[i].R - B.joint_placement[i].R).norm() <= tol);
    CHECK((A.joint_placement[i].p - B.joint_placement[i].p).norm() <= tol);
    CHECK((A.joint_axis[i] - B.joint_axis[i]).norm() <= tol);
    sameInertia(A.body_inertia[i], B.body_inertia[i]);
  }
  for (int l = 0; l < 4; ++l) CHECK((A.foot_offset[l] - B.foot_offset[l]).norm() <= tol);
  CHECK(std::abs(A.foot_radius - B.foot_radius) <= tol);
  CHECK((A.q_min - B.q_min).norm() <= tol);
  CHECK((A.q_max - B.q_max).norm() <= tol);
  CHECK((A.v_max - B.v_max).norm() <= tol);
  CHECK((A.tau_max - B.tau_max).norm() <= tol);
}

}  // namespace

TEST_CASE("project A1 loads into Model<4,3>") {
  const A1 a = loadUrdf<4, 3>(kProjectA1);
  const auto& M = a.model;
  CHECK(a.robot_name == "a1");
  CHECK(a.base_link == "trunk");
  CHECK(a.legs_from_names);
  CHECK(a.leg_names == std::array<std::string, 4>{"FL", "FR", "RL", "RR"});
  CHECK(a.foot_names == std::array<std::string, 4>{"FL_foot", "FR_foot", "RL_foot", "RR_foot"});
  const char* legs[4] = {"FL", "FR", "RL", "RR"};
  const char* parts[3] = {"hip", "thigh", "calf"};
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 3; ++k)
      CHECK(a.joint_names[static_cast<size_t>(3 * l + k)] == std::string(legs[l]) + "_" + parts[k] + "_joint");

  CHECK(M.totalMass() == doctest::Approx(sumOfLinkMasses(kProjectA1)).epsilon(1e-14));
  CHECK(M.totalMass() == doctest::Approx(13.741).epsilon(1e-14));
  CHECK(M.base_inertia.m == doctest::Approx(6.001));
  for (int l = 0; l < 4; ++l) {
    CHECK((M.foot_offset[l] - Vec3(0, 0, -0.2)).norm() < 1e-15);
    CHECK(M.body_inertia[3 * l + 0].m == doctest::Approx(0.696));
    CHECK(M.body_inertia[3 * l + 1].m == doctest::Approx(1.013));
    CHECK(M.body_inertia[3 * l + 2].m == doctest::Approx(0.226));  // calf + foot
    const double sx = l < 2 ? 1 : -1, sy = l % 2 == 0 ? 1 : -1;
    CHECK((M.hipPosition(l) - Vec3(sx * 0.1805, sy * 0.047, 0)).norm() < 1e-15);
    CHECK((M.joint_placement[3 * l + 1].p - Vec3(0, sy * 0.0838, 0)).norm() < 1e-15);
    CHECK((M.joint_placement[3 * l + 2].p - Vec3(0, 0, -0.2)).norm() < 1e-15);
    CHECK((M.joint_axis[3 * l + 0] - Vec3::UnitX()).norm() < 1e-15);
    CHECK((M.joint_axis[3 * l + 1] - Vec3::UnitY()).norm() < 1e-15);
    CHECK((M.joint_axis[3 * l + 2] - Vec3::UnitY()).norm() < 1e-15);
    CHECK(M.q_min[3 * l + 0] == doctest::Approx(-0.802851455917));
    CHECK(M.q_max[3 * l + 0] == doctest::Approx(0.802851455917));
    CHECK(M.q_min[3 * l + 1] == doctest::Approx(-1.0471975512));
    CHECK(M.q_max[3 * l + 1] == doctest::Approx(4.18879020479));
    CHECK(M.q_min[3 * l + 2] == doctest::Approx(-2.69653369433));
    CHECK(M.q_max[3 * l + 2] == doctest::Approx(-0.916297857297));
  }
  for (int i = 0; i < 12; ++i) {
    CHECK(M.tau_max[i] == 33.5);
    CHECK(M.v_max[i] == 21.0);
  }
  CHECK(M.foot_radius == 0.02);

  // Calf body = calf link (+) foot point mass at 0.2 below, by hand.
  const Inertia& calf = M.body_inertia[2];
  const Vec3 cc(0.006435, 0.0, -0.107388), cf(0, 0, -0.2);
  const double mc = 0.166, mf = 0.06, mt = mc + mf;
  const Vec3 c = (mc * cc + mf * cf) / mt;
  Mat3 Icc;
  Icc << 0.002997972, 0.0, -0.000141163, 0.0, 0.003014022, 0.0, -0.000141163, 0.0, 3.2426e-05;
  const Mat3 If = 9.6e-06 * Mat3::Identity();
  auto pa = [](double m, const Vec3& d) { return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
  const Mat3 I = Icc + If + pa(mc, cc - c) + pa(mf, cf - c);
  CHECK((calf.c - c).norm() < 1e-15);
  CHECK((calf.Ic - I).norm() < 1e-15);
}

TEST_CASE("project and Unitree A1 files give identical models and dynamics") {
  if (!fileExists(kSharedA1)) {
    MESSAGE("SKIPPED: shared Unitree A1 not found at " << kSharedA1);
    return;
  }
  const A1 a = loadUrdf<4, 3>(kProjectA1);
  const A1 b = loadUrdf<4, 3>(kSharedA1);
  CHECK(b.legs_from_names);
  CHECK(b.base_link == "trunk");
  CHECK(b.model.totalMass() == doctest::Approx(sumOfLinkMasses(kSharedA1)).epsilon(1e-14));
  checkSameModel(a, b, 1e-12);

  using ModelT = Model<4, 3>;
  Data<ModelT> da, db;
  ModelT::ConfigVector q = neutralConfiguration(a.model);
  q.head<3>() = Vec3(0.1, -0.2, 0.3);
  setBaseQuaternion<ModelT>(q, quatFromRotation(rotationFromRpy(Vec3(0.1, -0.2, 0.3))));
  ModelT::TangentVector v, acc;
  for (int i = 0; i < ModelT::nj; ++i) q[7 + i] = 0.3 * std::sin(1.0 + i);
  for (int i = 0; i < ModelT::nv; ++i) {
    v[i] = std::cos(0.7 * i);
    acc[i] = std::sin(0.3 * i + 0.2);
  }
  crba(a.model, da, q);
  crba(b.model, db, q);
  CHECK((da.M - db.M).norm() <= 1e-9);
  nonLinearEffects(a.model, da, q, v);
  nonLinearEffects(b.model, db, q, v);
  CHECK((da.h - db.h).norm() <= 1e-9);
  const ModelT::TangentVector ta = rnea(a.model, da, q, v, acc);
  const ModelT::TangentVector tb = rnea(b.model, db, q, v, acc);
  CHECK((ta - tb).norm() <= 1e-9);
  forwardKinematics(a.model, da, q, v);
  forwardKinematics(b.model, db, q, v);
  for (int l = 0; l < 4; ++l) CHECK((da.foot_pos[l] - db.foot_pos[l]).norm() <= 1e-9);
  // The mass matrix sees the whole robot: its base block is the total mass.
  CHECK(da.M(0, 0) == doctest::Approx(13.741));
}

TEST_CASE("leg discovery by topology matches discovery by name") {
  const std::string xml = readFile(kProjectA1);
  const A1 named = loadUrdfFromString<4, 3>(xml);
  UrdfOptions topo;
  topo.leg_prefixes.clear();
  const A1 t = loadUrdfFromString<4, 3>(xml, topo);
  CHECK_FALSE(t.legs_from_names);
  checkSameModel(named, t, 0.0);

  // Legs whose names carry no FL/FR/... and are listed in another order.
  const A1 q = loadUrdfFromString<4, 3>(quadXml(true, ThighParts()));
  CHECK_FALSE(q.legs_from_names);
  CHECK(q.leg_names == std::array<std::string, 4>{"FL", "FR", "RL", "RR"});
  CHECK(q.joint_names[0] == "D_j1");
  CHECK(q.joint_names[3] == "B_j1");
  CHECK(q.joint_names[6] == "C_j1");
  CHECK(q.joint_names[9] == "A_j1");

  // Explicit prefixes in a custom order are honoured.
  UrdfOptions custom;
  custom.leg_prefixes = {"A", "B", "C", "D"};
  const A1 c = loadUrdfFromString<4, 3>(quadXml(true, ThighParts()), custom);
  CHECK(c.legs_from_names);
  CHECK(c.joint_names[0] == "A_j1");
  CHECK(c.leg_names[3] == "D");

  // Explicit base link: same model; the massless root as base too.
  UrdfOptions trunk;
  trunk.base_link = "trunk";
  checkSameModel(named, loadUrdfFromString<4, 3>(xml, trunk), 0.0);
  UrdfOptions root;
  root.base_link = "base";
  const A1 r = loadUrdfFromString<4, 3>(xml, root);
  CHECK(r.base_link == "base");
  checkSameModel(named, r, 1e-15);
  // A base above a fixed joint with an offset: the trunk mass moves into the base frame.
  UrdfOptions imu;
  imu.base_link = "imu_link";
  const A1 i = loadUrdfFromString<4, 3>(
      replaceAfter(xml, "<joint name=\"imu_joint\"", "xyz=\"0 0 0\"", "xyz=\"0.01 0 0.02\""), imu);
  CHECK(i.model.base_inertia.m == doctest::Approx(6.001));
  CHECK((i.model.hipPosition(0) - Vec3(0.1805 - 0.01, 0.047, -0.02)).norm() < 1e-15);
}

TEST_CASE("a generated hexapod loads into Model<6,3>") {
  const std::string xml = hexapodXml();
  const auto h = loadUrdfFromString<6, 3>(xml);  // 4 default prefixes != 6 legs: topology
  CHECK(h.robot_name == "hexapod");
  CHECK_FALSE(h.legs_from_names);
  const std::array<std::string, 6> order{"L1", "R1", "L2", "R2", "L3", "R3"};
  CHECK(h.leg_names == order);
  double total = 2.0;
  for (int l = 0; l < 6; ++l) {
    const std::string& n = order[static_cast<size_t>(l)];
    CHECK(h.joint_names[static_cast<size_t>(3 * l)] == n + "_coxa_joint");
    CHECK(h.joint_names[static_cast<size_t>(3 * l + 2)] == n + "_tibia_joint");
    CHECK(h.foot_names[static_cast<size_t>(l)] == n + "_foot");
    double mc = 0.0;
    for (const auto& L : kHexLegs)
      if (L.name == n) mc = L.coxa_mass;
    CHECK(h.model.body_inertia[3 * l].m == mc);
    CHECK(h.model.body_inertia[3 * l + 1].m == 0.2);
    CHECK(h.model.body_inertia[3 * l + 2].m == 0.1);
    total += mc + 0.3;
    // Continuous coxa: no position limits, no <limit>: unbounded.
    CHECK(h.model.q_min[3 * l] == -1e10);
    CHECK(h.model.q_max[3 * l] == 1e10);
    CHECK(h.model.tau_max[3 * l] == 1e10);
    CHECK(h.model.tau_max[3 * l + 1] == 20.0);
    CHECK((h.model.foot_offset[l] - Vec3(0, 0, -0.12)).norm() < 1e-15);
  }
  CHECK(h.model.totalMass() == doctest::Approx(total).epsilon(1e-14));
  CHECK(h.model.foot_radius == 0.015);

  UrdfOptions byname;
  byname.leg_prefixes = {"L1", "L2", "L3", "R1", "R2", "R3"};
  const auto n = loadUrdfFromString<6, 3>(xml, byname);
  CHECK(n.legs_from_names);
  CHECK(n.joint_names[3] == "L2_coxa_joint");
  CHECK(n.joint_names[9] == "R1_coxa_joint");
}

TEST_CASE("loading into the wrong Model shape fails clearly") {
  requireThrowsWith([] { loadUrdf<6, 3>(kProjectA1); }, {"wrong leg count", "4 chains", "expects 6", "trunk"},
                    "A1 into Model<6,3>");
  requireThrowsWith([] { loadUrdf<4, 2>(kProjectA1); },
                    {"leg FL", "FL_hip_joint", "3 moving joints", "expects 2"}, "A1 into Model<4,2>");
  requireThrowsWith([] { loadUrdf<4, 4>(kProjectA1); }, {"leg FL", "3 moving joints", "expects 4"},
                    "A1 into Model<4,4>");
  requireThrowsWith([] { loadUrdfFromString<4, 3>(hexapodXml()); }, {"wrong leg count", "6 chains"},
                    "hexapod into Model<4,3>");
}

TEST_CASE("bad URDFs are rejected with a message naming the fault") {
  const std::string a1 = readFile(kProjectA1);
  auto load = [](const std::string& xml, UrdfOptions opt = {}) {
    return [xml, opt] { loadUrdfFromString<4, 3>(xml, opt); };
  };
  requireThrowsWith([] { loadUrdf<4, 3>("/nonexistent/robot.urdf"); }, {"cannot open", "/nonexistent/robot.urdf"},
                    "missing file");
  requireThrowsWith(load("this is not xml <<<"), {"unreadable URDF"}, "not XML");
  requireThrowsWith(load(""), {"unreadable URDF"}, "empty string");
  requireThrowsWith(load("<robot name='x'><link name='a'/><link name='a'/></robot>"), {"unreadable URDF"},
                    "duplicate link");
  requireThrowsWith(load(replaceAfter(a1, "name=\"FL_calf_joint\"", "type=\"revolute\"", "type=\"prismatic\"")),
                    {"FL_calf_joint", "prismatic"}, "prismatic joint");
  requireThrowsWith(load(replaceAfter(a1, "name=\"RL_thigh_joint\"", "type=\"revolute\"", "type=\"planar\"")),
                    {"RL_thigh_joint", "planar"}, "planar joint");
  requireThrowsWith(
      load(insertBefore(a1, "<link name=\"base\"/>",
                        "<link name=\"world\"/><joint name=\"world_to_base\" type=\"floating\">"
                        "<parent link=\"world\"/><child link=\"base\"/></joint>")),
      {"world_to_base", "floating"}, "floating joint");
  requireThrowsWith(load(cut(cut(a1, "<joint name=\"FR_foot_fixed\"", "</joint>"), "<link name=\"FR_foot\">", "</link>")),
                    {"FR_calf", "no foot link", "FR_hip_joint"}, "missing foot");
  requireThrowsWith(load(insertBefore(a1, "</robot>",
                                      "<joint name=\"FL_foot2_fixed\" type=\"fixed\"><parent link=\"FL_calf\"/>"
                                      "<child link=\"FL_foot2\"/></joint><link name=\"FL_foot2\"/>")),
                    {"ambiguous foot", "FL_calf"}, "two feet");
  requireThrowsWith(
      load(replaceAfter(replaceAfter(a1, "<link name=\"FL_thigh\">", "<mass value=\"1.013\"/>", "<mass value=\"0\"/>"),
                        "<link name=\"FL_thigh\">",
                        "<inertia ixx=\"0.005529065\" ixy=\"4.825e-06\" ixz=\"0.000343869\" iyy=\"0.005139339\" "
                        "iyz=\"2.2448e-05\" izz=\"0.001367788\"/>",
                        "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>")),
      {"FL_thigh", "zero mass", "FL_thigh_joint"}, "zero mass on a moving body");
  requireThrowsWith(load(replaceAfter(a1, "<link name=\"FL_thigh\">", "<mass value=\"1.013\"/>", "<mass value=\"0\"/>")),
                    {"FL_thigh", "zero mass with non-zero rotational inertia"}, "zero mass, non-zero inertia");
  requireThrowsWith(load(replaceAfter(a1, "<link name=\"RL_calf\">", "<mass value=\"0.166\"/>", "<mass value=\"-0.166\"/>")),
                    {"RL_calf", "negative mass"}, "negative mass");
  requireThrowsWith(load(replaceAfter(a1, "<link name=\"RL_calf\">", "<mass value=\"0.166\"/>", "<mass value=\"nan\"/>")),
                    {"RL_calf", "nan"}, "NaN mass (urdfdom would silently make it 0)");
  requireThrowsWith(load(replaceAfter(a1, "<link name=\"FR_hip\">", "ixx=\"0.000469246\"", "ixx=\"-0.000469246\"")),
                    {"FR_hip", "not positive definite"}, "non-PD inertia");
  requireThrowsWith(load(replaceAfter(a1, "<link name=\"FR_thigh\">", "izz=\"0.001367788\"", "izz=\"0.02\"")),
                    {"FR_thigh", "triangle inequality"}, "triangle inequality");
  requireThrowsWith(load(replaceAfter(a1, "name=\"FL_hip_joint\"", "xyz=\"0.1805 0.047 0\"", "xyz=\"nan 0.047 0\"")),
                    {"FL_hip_joint", "nan"}, "NaN in origin");
  requireThrowsWith(load(replaceAfter(a1, "name=\"RR_thigh_joint\"", "xyz=\"0 -0.0838 0\"", "xyz=\"0 1e999 0\"")),
                    {"RR_thigh_joint", "1e999"}, "infinite origin");
  requireThrowsWith(load(replaceAfter(a1, "name=\"FL_hip_joint\"", "xyz=\"0.1805 0.047 0\"", "xyz=\"1e300 0.047 0\"")),
                    {"FL_hip_joint", "implausibly large"}, "huge origin (finite text, would overflow in the dynamics)");
  requireThrowsWith(load(replaceAfter(a1, "name=\"FL_thigh_joint\"", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>")),
                    {"FL_thigh_joint", "zero-length <axis>"}, "zero axis");
  requireThrowsWith(load(replaceAfter(a1, "name=\"RR_calf_joint\"", "effort=\"33.5\"", "effort=\"-33.5\"")),
                    {"RR_calf_joint", "effort limit must be positive"}, "negative effort");
  requireThrowsWith(load(replaceAfter(a1, "name=\"FR_calf_joint\"", "effort=\"33.5\"", "effort=\"0\"")),
                    {"FR_calf_joint", "effort limit must be positive"}, "zero effort");
  requireThrowsWith(load(replaceAfter(a1, "name=\"FR_hip_joint\"", "velocity=\"21\"", "velocity=\"-1\"")),
                    {"FR_hip_joint", "velocity limit must be positive"}, "negative velocity");
  requireThrowsWith(load(replaceAfter(a1, "name=\"RL_hip_joint\"", "upper=\"0.802851455917\"", "upper=\"-0.9\"")),
                    {"RL_hip_joint", "above upper limit"}, "lower > upper");
  requireThrowsWith(load(cut(a1, "<limit effort=\"33.5\" lower=\"-1.0471975512\"", "/>")),
                    {"FL_thigh_joint", "does not specify limits"}, "revolute without limits");
  requireThrowsWith(load(insertBefore(a1, "</robot>",
                                      "<joint name=\"FL_extra_joint\" type=\"revolute\"><parent link=\"FL_thigh\"/>"
                                      "<child link=\"FL_extra\"/><axis xyz=\"0 1 0\"/>"
                                      "<limit effort=\"1\" velocity=\"1\" lower=\"0\" upper=\"1\"/></joint>"
                                      "<link name=\"FL_extra\">" + boxInertial(0.1) + "</link>")),
                    {"branches at link 'FL_thigh'", "FL_calf_joint", "FL_extra_joint"}, "branching leg");
  requireThrowsWith(load(replaceAfter(a1, "<link name=\"RR_foot\">", "<sphere radius=\"0.02\"/>", "<sphere radius=\"0.03\"/>")),
                    {"different contact spheres", "RR_foot"}, "different foot radii");
  {
    UrdfOptions o;
    o.base_link = "FL_calf";
    requireThrowsWith(load(a1, o), {"FL_calf", "hangs below the moving joint", "FL_calf_joint"}, "base below a joint");
    o.base_link = "no_such_link";
    requireThrowsWith(load(a1, o), {"no_such_link", "not found"}, "base link not found");
  }
  // Joint graphs that are not trees (urdfdom accepts some and leaks them).
  const std::string a1_body = a1.substr(0, a1.rfind("</robot>"));
  requireThrowsWith(load(a1_body + fixedJoint("self", "RL_calf", "RL_calf", Vec3::Zero()) + "</robot>"),
                    {"joint 'self'", "both parent and child"}, "self-loop joint");
  requireThrowsWith(load(a1_body + "<link name='x'/><link name='y'/>" + fixedJoint("xy", "x", "y", Vec3::Zero()) +
                         fixedJoint("yx", "y", "x", Vec3::Zero()) + "</robot>"),
                    {"loop through link"}, "detached loop of joints");
  requireThrowsWith(load(a1_body + fixedJoint("second_parent", "FR_calf", "FL_foot", Vec3::Zero()) + "</robot>"),
                    {"FL_foot", "child of two joints", "second_parent"}, "link with two parents");
  requireThrowsWith(load(replaceAfter(a1, "<parent link=\"base\"/>", "<parent link=\"base\"/>", "<parent link=\"FL_foot\"/>")),
                    {"loop through link"}, "loop through the whole robot (no root)");
  {
    std::string deep = "<robot name='deep'>";
    for (int i = 0; i < 200000; ++i) deep += "<a>";
    requireThrowsWith(load(deep), {"nested deeper than"}, "200000 nested elements (TinyXML would overflow the stack)");
    std::string ok = "<robot name='r'>";
    for (int i = 0; i < 100; ++i) ok += "<a x='>' y=\"</\"><!-- <b> --><![CDATA[<c>]]><d/>";
    for (int i = 0; i < 100; ++i) ok += "</a>";
    try {
      loadUrdfFromString<4, 3>(ok + "</robot>");
      FAIL("a robot without links loaded");
    } catch (const UrdfError& e) {
      MESSAGE("100 nested elements, tricky quotes/comments/CDATA -> " << std::string(e.what()));
      CHECK(std::string(e.what()).find("nested") == std::string::npos);  // passed the depth guard
    }
  }
  requireThrowsWith(load("<robot name='x'><link name='a'></robot>"), {"not XML", "line 1"}, "malformed XML");
  requireThrowsWith(load("<robt name='x'/>"), {"no <robot>"}, "no robot element");
  requireThrowsWith(
      load("<robot name='massless'><link name='b'/>" + revolute("j", "b", "c", Vec3::Zero(), "1 0 0") +
           "<link name='c'>" + boxInertial(1.0) + "</link></robot>"),
      {"base link 'b'", "zero mass"}, "massless base");
  requireThrowsWith(
      load(replaceAfter(a1, "<link name=\"RL_hip\">",
                        "<inertia ixx=\"0.000469246\" ixy=\"9.409e-06\" ixz=\"3.42e-07\" iyy=\"0.00080749\" "
                        "iyz=\"-4.66e-07\" izz=\"0.000552929\"/>",
                        "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>")),
      {"RL_hip", "not positive definite"}, "point-mass moving body");
}

TEST_CASE("fixed-joint merge round trip: a split link equals its merged version") {
  const ThighParts P;
  // Independent merge (not quadctl::Inertia): both parts in the thigh frame.
  const Mat3 R1 = rotationFromRpy(P.rpy1);
  const Mat3 Rf = rotationFromRpy(P.fixed_rpy);
  const Mat3 R2 = Rf * rotationFromRpy(P.rpy2);
  const Vec3 c1 = P.c1, c2 = Rf * P.c2 + P.fixed_xyz;
  const Mat3 J1 = R1 * P.I1 * R1.transpose(), J2 = R2 * P.I2 * R2.transpose();
  const double m = P.m1 + P.m2;
  const Vec3 c = (P.m1 * c1 + P.m2 * c2) / m;
  Mat3 I = J1 + J2;
  for (const auto& [mk, ck] : {std::pair<double, Vec3>{P.m1, c1}, std::pair<double, Vec3>{P.m2, c2}}) {
    const Vec3 d = ck - c;
    I += mk * (d.dot(d) * Mat3::Identity() - d * d.transpose());
  }
  const A1 split = loadUrdfFromString<4, 3>(quadXml(true, P));
  const A1 merged = loadUrdfFromString<4, 3>(quadXml(false, P, inertialXml(m, c, Vec3::Zero(), I)));
  for (int l = 0; l < 4; ++l) {
    const Inertia& a = split.model.body_inertia[3 * l + 1];
    const Inertia& b = merged.model.body_inertia[3 * l + 1];
    CHECK(std::abs(a.m - b.m) <= 1e-12);
    CHECK((a.c - b.c).norm() <= 1e-12);
    CHECK((a.Ic - b.Ic).norm() <= 1e-12);
    CHECK((a.c - c).norm() <= 1e-12);
  }
  CHECK(split.model.totalMass() == doctest::Approx(merged.model.totalMass()).epsilon(1e-15));
  // The joint after the split link is still placed in the thigh frame.
  for (int l = 0; l < 4; ++l) {
    CHECK((split.model.joint_placement[3 * l + 2].p - Vec3(0, 0, -0.2)).norm() < 1e-15);
    // The thigh joint origin has rpy = (0.1, 0.2, 0.3).
    CHECK((split.model.joint_placement[3 * l + 1].R - rotationFromRpy(Vec3(0.1, 0.2, 0.3))).norm() < 1e-12);
  }
}

TEST_CASE("a fixed chain before the foot and a non-normalised axis") {
  // Foot two fixed joints below the last body, axis given as (0, 2, 0).
  std::string xml = quadXml(true, ThighParts());
  for (const char* n : {"A", "B", "C", "D"}) {
    const std::string L = n;
    xml = replaceAfter(xml, "<joint name='" + L + "_tip'", "<child link='" + L + "_foot'/>",
                       "<child link='" + L + "_ankle'/>");
    xml = insertBefore(xml, "</robot>",
                       "<link name='" + L + "_ankle'>" + boxInertial(0.05) + "</link>" +
                           fixedJoint(L + "_ankle_to_foot", L + "_ankle", L + "_foot", Vec3(0.01, 0, -0.03), "0 0.5 0"));
    xml = replaceAfter(xml, "<joint name='" + L + "_j3'", "<axis xyz='0 1 0'/>", "<axis xyz='0 2 0'/>");
  }
  const A1 a = loadUrdfFromString<4, 3>(xml);
  for (int l = 0; l < 4; ++l) {
    CHECK((a.model.foot_offset[l] - Vec3(0.01, 0, -0.23)).norm() < 1e-15);
    CHECK((a.model.joint_axis[3 * l + 2] - Vec3::UnitY()).norm() < 1e-15);
    CHECK(a.model.body_inertia[3 * l + 2].m == doctest::Approx(0.25));
  }
}

TEST_CASE("concurrent loads are safe") {
  const std::string xml = readFile(kProjectA1);
  const A1 ref = loadUrdfFromString<4, 3>(xml);
  std::vector<std::thread> threads;
  std::array<int, 4> ok{};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) {
        const A1 a = loadUrdfFromString<4, 3>(xml);
        if (a.model.totalMass() == ref.model.totalMass() && a.joint_names == ref.joint_names) ++ok[static_cast<size_t>(t)];
        try {
          loadUrdfFromString<4, 3>("<robot name='x'><link name='a'/></robot>");
        } catch (const UrdfError&) {
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int n : ok) CHECK(n == 5);
}
