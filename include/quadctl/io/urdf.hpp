#pragma once
// URDF -> quadctl::Model<Legs, JointsPerLeg>, via urdfdom.
//
// This is the only header of quadctl that touches XML, strings or the heap,
// and it only does so at load time: the Model it returns is a plain
// fixed-size struct.  Link against quadctl::urdf (quadctl + urdfdom_model).
//
// What is accepted
//   * A tree whose base is a rigid cluster of links joined by fixed joints,
//     with Legs serial chains of revolute/continuous joints hanging off it.
//     Fixed joints anywhere are merged into their parent body (inertias
//     combined with the parallel-axis theorem, frames composed).
//   * The base link: UrdfOptions::base_link, or (empty) the URDF root; a
//     massless root whose only child is joined by a fixed joint (the A1's
//     "base" -> "trunk") is skipped, repeatedly.  When base_link is not the
//     root, the links above it must hang on fixed joints only: they are
//     merged into the base (expressed in the base_link frame).
//   * Body i (moved by joint i) uses the URDF joint frame (= the child link
//     frame): joint_placement[i] is that frame in the previous body's frame
//     (the base for k = 0) at q = 0, including any fixed-joint transforms
//     crossed on the way; joint_axis[i] is the URDF axis normalised (it is
//     given in the joint frame); body_inertia[i] is the link <inertial>
//     (origin xyz and rpy applied, tensor rotated) plus every fixed child.
//   * Limits: revolute lower/upper -> q_min/q_max; velocity -> v_max;
//     effort -> tau_max; <dynamics damping friction> -> damping / friction.  Continuous joints keep q_min/q_max = -/+1e10
//     (Model's "unbounded"), and v_max/tau_max too when they have no <limit>.
//
// Leg discovery
//   The moving joints leaving the base cluster are the leg roots; there
//   must be exactly Legs of them.  If UrdfOptions::leg_prefixes has Legs
//   entries and each prefix is the start of the joint name or the child
//   link name of exactly one root (distinct roots), legs follow the prefix
//   order and leg_names are the prefixes (default FL, FR, RL, RR, the
//   paper's order).  Otherwise legs are ordered by topology, from the hip
//   position (first joint origin in the base frame):
//     Legs even: sort by x descending, take consecutive pairs (front to
//       rear), left (larger y) first within a pair.  For Legs = 4 that is
//       FL, FR, RL, RR and leg_names are those; otherwise "L1", "R1", "L2",
//       "R2", ...
//     Legs odd: x descending, then y descending; leg_names "leg0", ...
//   Exact ties are broken by the root joint name, so the order is
//   deterministic.
//
// Foot discovery
//   The foot is at the end of each chain: among the links fixed (directly
//   or through other fixed joints) to the last moving body, the one whose
//   name contains UrdfOptions::foot_keyword (case-insensitive, "foot"),
//   or failing that the single leaf link.  None -> "no foot link" error;
//   several -> "ambiguous foot" error.  foot_offset is the foot link origin
//   in the last body's frame; if the foot has a sphere <collision>, the
//   first one gives foot_radius and its centre (normally the foot origin)
//   is used as the foot point.  All feet must then agree on the radius.
//
// Validation (every failure throws UrdfError naming the link/joint):
//   Before urdfdom sees the text: XML nested deeper than 128 levels (TinyXML
//   recurses per level and overflows the stack on ~1e5 levels), XML that
//   TinyXML cannot parse (message with line/column), no <robot>, and joint
//   graphs that are not trees (a joint whose parent is its child, a link
//   with two parent joints, a loop of joints): urdfdom accepts some of those
//   and builds shared_ptr cycles that leak.  Then:
//   missing file, unreadable XML, any error reported by urdfdom (urdfdom
//   keeps going after some, e.g. "mass value='nan'" silently becomes 0, so
//   every error it logs is fatal here), prismatic/floating/planar joints,
//   wrong leg count, wrong joint count in a leg, branching leg, missing or
//   ambiguous foot, negative mass, zero mass with non-zero rotational
//   inertia, zero mass on a moving body or on the base (massless fixed
//   links are fine), a link inertia that is not positive semi-definite or
//   violates the triangle inequality (relative tolerance 1e-6), a moving
//   body (or base) whose merged inertia is not positive definite,
//   non-finite numbers, lengths/masses/inertias above 1e9 in magnitude (so
//   that nothing overflows in the dynamics), an axis shorter than 1e-12,
//   lower > upper, effort or velocity limit <= 0, a link not connected to
//   the base.
//
// Thread-safety: urdfdom reports errors through console_bridge's global
// output handler; loading swaps it for a capturing one under a mutex, so
// concurrent loads are serialised and other console_bridge output emitted
// by other threads during a load is swallowed.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <locale>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "quadctl/model/model.hpp"

namespace quadctl {

/// Thrown by loadUrdf / loadUrdfFromString: what() says what is wrong and, where it
/// applies, in which link or joint (loadUrdf prefixes the path).
struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// How to read a URDF that does not follow the defaults (base link, leg names, foot links).
struct UrdfOptions {
  /// Link used as the floating base; empty: the root (massless fixed root skipped).
  std::string base_link = "";
  /// Leg name prefixes in model order; used only if there are Legs of them
  /// and each matches exactly one leg root, otherwise legs go by topology.
  std::vector<std::string> leg_prefixes = {"FL", "FR", "RL", "RR"};
  /// Preferred substring (case-insensitive) of the foot link names.
  std::string foot_keyword = "foot";
};

/// What loadUrdf returns: the Model and the URDF names behind its indices.
template <int Legs, int JointsPerLeg>
struct UrdfModel {
  Model<Legs, JointsPerLeg> model;  ///< the robot, in the conventions of model.hpp
  std::string robot_name;  ///< the URDF's robot name
  std::string base_link;                                ///< link whose frame is the base frame
  std::array<std::string, Legs * JointsPerLeg> joint_names;  ///< URDF joint name of each joint index
  std::array<std::string, Legs> foot_names;             ///< foot link names
  std::array<std::string, Legs> leg_names;              ///< prefixes, or topology names
  bool legs_from_names = false;                         ///< true: prefixes matched
};

namespace urdf_detail {

// ---- console_bridge capture -------------------------------------------------

class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

inline std::mutex& parseMutex() {
  static std::mutex m;
  return m;
}

inline std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

// ---- guards run before urdfdom ----------------------------------------------

/// Maximum element nesting accepted.  TinyXML (urdfdom's parser) recurses
/// once per nesting level and overflows the stack on ~100k levels; URDFs
/// need fewer than ten.
constexpr int kMaxXmlDepth = 128;

/// An upper estimate of TinyXML's recursion depth from a lexical scan that
/// follows its rules (comments, CDATA, <? ?> and <! > skipped, quoted
/// attribute values, "/>" and "</" closing).  Where the scan and TinyXML
/// could disagree (stray quotes), TinyXML stops with an error anyway.
inline void checkXmlDepth(const std::string& xml) {
  const size_t n = xml.size();
  int depth = 0;
  size_t i = 0;
  auto skipTo = [&](const char* end, size_t from) {
    const size_t k = xml.find(end, from);
    return k == std::string::npos ? n : k + std::char_traits<char>::length(end);
  };
  while (i < n) {
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skipTo("-->", i + 4);
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skipTo("]]>", i + 9);
    } else if (i + 1 < n && (xml[i + 1] == '?' || xml[i + 1] == '!')) {
      i = skipTo(">", i + 2);
    } else if (i + 1 < n && xml[i + 1] == '/') {
      if (depth > 0) --depth;
      i = skipTo(">", i + 2);
    } else {
      if (++depth > kMaxXmlDepth)
        throw UrdfError("unreadable URDF: XML nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
      size_t j = i + 1;
      char quote = 0;
      for (; j < n; ++j) {
        const char c = xml[j];
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>' || c == '<') {
          break;
        }
      }
      if (j < n && xml[j] == '>' && xml[j - 1] == '/') --depth;
      i = (j < n && xml[j] == '>') ? j + 1 : j;
    }
  }
}

/// urdfdom accepts joint graphs that are not trees (a link that is its own
/// parent, a loop of joints, a link with two parent joints) and builds
/// shared_ptr cycles for them, which leak.  Check the <joint> parent/child
/// names the way urdfdom reads them (first <parent>/<child> element) first.
inline void checkJointGraph(const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw UrdfError(std::string("unreadable URDF (not XML): ") + doc.ErrorDesc() +
                    (doc.ErrorRow() > 0 ? " at line " + std::to_string(doc.ErrorRow()) + ", column " +
                                              std::to_string(doc.ErrorCol())
                                        : std::string()));
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw UrdfError("unreadable URDF: no <robot> element");
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> (joint, parent)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* pe = j->FirstChildElement("parent");
    const TiXmlElement* ce = j->FirstChildElement("child");
    const char* jn = j->Attribute("name");
    const char* pn = pe ? pe->Attribute("link") : nullptr;
    const char* cn = ce ? ce->Attribute("link") : nullptr;
    if (!pn || !cn) continue;  // urdfdom reports those
    const std::string joint = jn ? jn : "", parent = pn, child = cn;
    if (parent == child)
      throw UrdfError("joint " + inQuotes(joint) + " has link " + inQuotes(child) + " as both parent and child");
    auto ins = parent_of.emplace(child, std::make_pair(joint, parent));
    if (!ins.second)
      throw UrdfError("link " + inQuotes(child) + " is the child of two joints, " +
                      inQuotes(ins.first->second.first) + " and " + inQuotes(joint) + " (not a tree)");
  }
  // Every link has at most one parent: follow parents, a repeat is a loop.
  std::map<std::string, int> state;  // 1: on the current path, 2: done
  for (const auto& kv : parent_of) {
    std::vector<std::string> path;
    std::string cur = kv.first;
    while (true) {
      int& st = state[cur];
      if (st == 2) break;
      if (st == 1) throw UrdfError("joints form a loop through link " + inQuotes(cur) + " (not a tree)");
      st = 1;
      path.push_back(cur);
      auto it = parent_of.find(cur);
      if (it == parent_of.end()) break;
      cur = it->second.second;
    }
    for (const auto& l : path) state[l] = 2;
  }
}

/// urdf::parseURDF with urdfdom's error messages captured; throws on failure.
inline urdf::ModelInterfaceSharedPtr parse(const std::string& xml) {
  checkXmlDepth(xml);
  checkJointGraph(xml);
  std::lock_guard<std::mutex> lock(parseMutex());
  CaptureHandler handler;
  struct Restore {
    ~Restore() { console_bridge::restorePreviousOutputHandler(); }
  };
  urdf::ModelInterfaceSharedPtr model;
  {
    console_bridge::useOutputHandler(&handler);
    Restore restore;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw UrdfError(std::string("unreadable URDF: ") + e.what());
    }
  }
  if (!model) {
    throw UrdfError(handler.errors.empty() ? std::string("unreadable URDF (not XML or no valid <robot>)")
                                           : "unreadable URDF: " + handler.errors);
  }
  if (!handler.errors.empty()) throw UrdfError("URDF error reported by urdfdom: " + handler.errors);
  return model;
}

// ---- numbers ------------------------------------------------------------------

inline bool finite(double x) { return std::isfinite(x); }

inline std::string fmt(double x) {
  std::ostringstream ss;
  ss.imbue(std::locale::classic());
  ss.precision(9);
  ss << x;
  return ss.str();
}

/// Lengths, masses and inertias beyond this are rejected as implausible: it
/// keeps every product the dynamics forms (m d^2, ...) far from overflow.
constexpr double kMaxMagnitude = 1e9;

inline SE3 toSE3(const urdf::Pose& P, const std::string& what) {
  const auto& t = P.position;
  const auto& r = P.rotation;
  if (!(finite(t.x) && finite(t.y) && finite(t.z) && finite(r.x) && finite(r.y) && finite(r.z) &&
        finite(r.w)))
    throw UrdfError(what + ": non-finite number in <origin>");
  if (std::abs(t.x) > kMaxMagnitude || std::abs(t.y) > kMaxMagnitude || std::abs(t.z) > kMaxMagnitude)
    throw UrdfError(what + ": implausibly large number (> 1e9) in <origin>");
  Quat q(r.w, r.x, r.y, r.z);
  const double n = q.norm();
  if (!(n > 0.5 && n < 2.0)) throw UrdfError(what + ": invalid rotation in <origin>");
  q.coeffs() /= n;
  return SE3(q.toRotationMatrix(), Vec3(t.x, t.y, t.z));
}

inline bool allFinite(const SE3& X) { return X.R.allFinite() && X.p.allFinite(); }
inline bool allFinite(const Inertia& I) {
  return std::isfinite(I.m) && I.c.allFinite() && I.Ic.allFinite();
}

/// Principal moments of a symmetric 3x3 (ascending).
inline Vec3 principalMoments(const Mat3& I) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(I, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

/// The link's own inertia in the link frame, validated; zero if no <inertial>.
inline Inertia linkInertia(const urdf::Link& link) {
  if (!link.inertial) return Inertia();
  const urdf::Inertial& in = *link.inertial;
  const std::string who = "link " + inQuotes(link.name);
  const double vals[7] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  for (double v : vals)
    if (!finite(v)) throw UrdfError(who + ": non-finite number in <inertial>");
  for (double v : vals)
    if (std::abs(v) > kMaxMagnitude)
      throw UrdfError(who + ": implausibly large number (> 1e9) in <inertial>");
  if (in.mass < 0.0) throw UrdfError(who + ": negative mass " + fmt(in.mass));
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const double scale = I.cwiseAbs().maxCoeff();
  if (in.mass == 0.0) {
    if (scale != 0.0) throw UrdfError(who + ": zero mass with non-zero rotational inertia");
    return Inertia();
  }
  const Vec3 lam = principalMoments(I);
  const double tol = 1e-6 * std::max(lam.cwiseAbs().sum(), 1e-300);
  if (lam[0] < -tol)
    throw UrdfError(who + ": inertia tensor is not positive definite (principal moment " +
                    fmt(lam[0]) + ")");
  if (lam[0] + lam[1] < lam[2] - tol)
    throw UrdfError(who + ": inertia violates the triangle inequality (principal moments " +
                    fmt(lam[0]) + ", " + fmt(lam[1]) + ", " +
                    fmt(lam[2]) + ")");
  const SE3 X = toSE3(in.origin, who + " <inertial>");
  return actInertia(X, Inertia(in.mass, Vec3::Zero(), I));
}

/// A merged body (base or moving) must have positive mass and a positive
/// definite rotational inertia about its centre of mass.
inline void checkBody(const Inertia& I, const std::string& who) {
  if (!allFinite(I)) throw UrdfError(who + ": non-finite inertia after merging fixed links");
  if (!(I.m > 0.0)) throw UrdfError(who + ": zero mass (a moving body needs mass)");
  const Vec3 lam = principalMoments(0.5 * (I.Ic + I.Ic.transpose()));
  if (!(lam[0] > 1e-12 * std::max(lam[2], 0.0)) || !(lam[0] > 0.0))
    throw UrdfError(who + ": rotational inertia is not positive definite (principal moment " +
                    fmt(lam[0]) + ")");
}

inline std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

inline bool startsWith(const std::string& s, const std::string& p) {
  return !p.empty() && s.size() >= p.size() && s.compare(0, p.size(), p) == 0;
}

inline const char* typeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

inline bool isMoving(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS;
}

// ---- intermediate, size-free description ------------------------------------

struct JointInfo {
  std::string name;
  SE3 placement;  ///< joint frame in the previous body's (or base) frame
  Vec3 axis = Vec3::UnitZ();
  Inertia body;   ///< body moved by the joint, in the joint frame
  double q_min = -1e10, q_max = 1e10, v_max = 1e10, tau_max = 1e10;
  double damping = 0.0, friction = 0.0;  // <dynamics>
};

struct LegInfo {
  std::string root_joint, root_link;
  std::vector<JointInfo> joints;
  std::string foot;
  Vec3 foot_offset = Vec3::Zero();
  bool has_sphere = false;
  double radius = 0.0;
  std::string name;
  Vec3 hip() const { return joints.front().placement.p; }
};

struct RobotInfo {
  std::string name, base_link;
  Inertia base;
  std::vector<LegInfo> legs;
  bool legs_from_names = false;
};

/// Per-joint checks independent of where the joint sits in the tree.
inline void checkJoint(const urdf::Joint& j) {
  const std::string who = "joint " + inQuotes(j.name);
  if (j.type == urdf::Joint::FIXED) {
    toSE3(j.parent_to_joint_origin_transform, who);
    return;
  }
  if (!isMoving(j))
    throw UrdfError(who + " has unsupported type " + typeName(j.type) +
                    " (only revolute, continuous and fixed joints are supported)");
  toSE3(j.parent_to_joint_origin_transform, who);
  const Vec3 a(j.axis.x, j.axis.y, j.axis.z);
  if (!a.allFinite()) throw UrdfError(who + ": non-finite number in <axis>");
  if (!(a.cwiseAbs().maxCoeff() >= 1e-12)) throw UrdfError(who + ": zero-length <axis>");
  if (j.type == urdf::Joint::REVOLUTE && !j.limits)
    throw UrdfError(who + ": revolute joint without <limit>");
  if (j.limits) {
    const auto& L = *j.limits;
    if (!(finite(L.lower) && finite(L.upper) && finite(L.effort) && finite(L.velocity)))
      throw UrdfError(who + ": non-finite number in <limit>");
    if (!(L.effort > 0.0))
      throw UrdfError(who + ": effort limit must be positive (got " + fmt(L.effort) + ")");
    if (!(L.velocity > 0.0))
      throw UrdfError(who + ": velocity limit must be positive (got " +
                      fmt(L.velocity) + ")");
    if (j.type == urdf::Joint::REVOLUTE && L.lower > L.upper)
      throw UrdfError(who + ": lower limit " + fmt(L.lower) + " above upper limit " +
                      fmt(L.upper));
  }
}

inline const urdf::Link& childOf(const urdf::ModelInterface& m, const urdf::Joint& j) {
  auto it = m.links_.find(j.child_link_name);
  if (it == m.links_.end() || !it->second)
    throw UrdfError("joint " + inQuotes(j.name) + ": child link " + inQuotes(j.child_link_name) +
                    " not found");
  return *it->second;
}

struct ClusterLink {
  const urdf::Link* link;
  SE3 pose;  ///< link frame in the cluster frame
};

struct Cluster {
  std::vector<ClusterLink> links;
  std::vector<std::pair<const urdf::Joint*, SE3>> moving;  ///< joint, parent link pose
};

/// Links rigidly attached to `start` (downwards through fixed joints, and
/// upwards too when `up`), with their poses in start's frame.
inline Cluster rigidCluster(const urdf::ModelInterface& m, const urdf::Link& start, bool up,
                            std::set<const urdf::Link*>& visited) {
  Cluster C;
  std::set<const urdf::Joint*> crossed;  // fixed joints already crossed (either way)
  std::vector<ClusterLink> stack{{&start, SE3::Identity()}};
  visited.insert(&start);
  while (!stack.empty()) {
    const ClusterLink cur = stack.back();
    stack.pop_back();
    C.links.push_back(cur);
    const urdf::Link& L = *cur.link;
    for (const auto& jp : L.child_joints) {
      if (!jp) continue;
      const urdf::Joint& j = *jp;
      if (j.type != urdf::Joint::FIXED) {
        C.moving.emplace_back(&j, cur.pose);
        continue;
      }
      if (!crossed.insert(&j).second) continue;
      const urdf::Link& c = childOf(m, j);
      if (!visited.insert(&c).second)
        throw UrdfError("link " + inQuotes(c.name) + " is reached twice (not a tree)");
      stack.push_back({&c, cur.pose * toSE3(j.parent_to_joint_origin_transform, "joint " + inQuotes(j.name))});
    }
    if (up && L.parent_joint) {
      const urdf::Joint& pj = *L.parent_joint;
      if (!crossed.insert(&pj).second) continue;
      if (pj.type != urdf::Joint::FIXED)
        throw UrdfError("base link " + inQuotes(start.name) + " hangs below the moving joint " +
                        inQuotes(pj.name) + "; choose a base above it");
      auto it = m.links_.find(pj.parent_link_name);
      if (it == m.links_.end() || !it->second)
        throw UrdfError("joint " + inQuotes(pj.name) + ": parent link " + inQuotes(pj.parent_link_name) +
                        " not found");
      const urdf::Link& p = *it->second;
      if (!visited.insert(&p).second)
        throw UrdfError("link " + inQuotes(p.name) + " is reached twice (not a tree)");
      stack.push_back(
          {&p, cur.pose * toSE3(pj.parent_to_joint_origin_transform, "joint " + inQuotes(pj.name)).inverse()});
    }
  }
  return C;
}

inline bool hasMass(const urdf::Link& l) { return l.inertial && l.inertial->mass > 0.0; }

/// Follow one leg from its root joint down to the foot.
inline LegInfo followLeg(const urdf::ModelInterface& m, const urdf::Joint& root, const SE3& parent_pose,
                         const UrdfOptions& opt, std::set<const urdf::Link*>& visited) {
  LegInfo leg;
  leg.root_joint = root.name;
  const urdf::Joint* j = &root;
  SE3 ppose = parent_pose;
  const std::string keyword = lower(opt.foot_keyword);
  while (true) {
    const urdf::Link& body = childOf(m, *j);
    if (leg.joints.empty()) leg.root_link = body.name;
    if (visited.count(&body))
      throw UrdfError("link " + inQuotes(body.name) + " is reached twice (not a tree)");
    JointInfo ji;
    ji.name = j->name;
    ji.placement = ppose * toSE3(j->parent_to_joint_origin_transform, "joint " + inQuotes(j->name));
    if (!allFinite(ji.placement))
      throw UrdfError("joint " + inQuotes(j->name) + ": non-finite placement");
    Vec3 axis(j->axis.x, j->axis.y, j->axis.z);
    axis /= axis.cwiseAbs().maxCoeff();  // checked >= 1e-12; scaling first avoids overflow
    ji.axis = axis.normalized();
    if (j->limits) {
      if (j->type == urdf::Joint::REVOLUTE) {
        ji.q_min = j->limits->lower;
        ji.q_max = j->limits->upper;
      }
      ji.v_max = j->limits->velocity;
      ji.tau_max = j->limits->effort;
    }
    if (j->dynamics) {
      ji.damping = j->dynamics->damping;
      ji.friction = j->dynamics->friction;
      if (!(std::isfinite(ji.damping) && ji.damping >= 0.0 && std::isfinite(ji.friction) && ji.friction >= 0.0))
        throw UrdfError("joint " + inQuotes(j->name) + ": <dynamics> damping and friction must be finite and >= 0");
    }
    const Cluster C = rigidCluster(m, body, false, visited);
    Inertia I;
    for (const auto& cl : C.links) I += actInertia(cl.pose, linkInertia(*cl.link));
    checkBody(I, "link " + inQuotes(body.name) + " (moved by joint " + inQuotes(j->name) + ")");
    ji.body = I;
    leg.joints.push_back(ji);
    if (C.moving.size() > 1)
      throw UrdfError("leg from joint " + inQuotes(root.name) + " branches at link " +
                      inQuotes(body.name) + " (moving joints " + inQuotes(C.moving[0].first->name) +
                      " and " + inQuotes(C.moving[1].first->name) + ")");
    if (C.moving.size() == 1) {
      j = C.moving[0].first;
      ppose = C.moving[0].second;
      continue;
    }
    // End of the chain: find the foot among the fixed links.
    std::vector<const ClusterLink*> named, leaves;
    for (const auto& cl : C.links) {
      if (cl.link == &body) continue;
      if (!keyword.empty() && lower(cl.link->name).find(keyword) != std::string::npos)
        named.push_back(&cl);
      if (cl.link->child_joints.empty()) leaves.push_back(&cl);
    }
    std::vector<const ClusterLink*> cand = named.empty() ? leaves : named;
    if (cand.size() > 1 && !named.empty()) {  // several "foot" links: prefer leaves
      std::vector<const ClusterLink*> nl;
      for (auto* c : named)
        if (c->link->child_joints.empty()) nl.push_back(c);
      if (!nl.empty()) cand = nl;
    }
    if (cand.empty())
      throw UrdfError("leg from joint " + inQuotes(root.name) + " ends at link " + inQuotes(body.name) +
                      " with no foot link (expected a link fixed to it, named *" + opt.foot_keyword +
                      "*)");
    if (cand.size() > 1)
      throw UrdfError("leg from joint " + inQuotes(root.name) + ": ambiguous foot at link " +
                      inQuotes(body.name) + " (" + inQuotes(cand[0]->link->name) + " and " +
                      inQuotes(cand[1]->link->name) + ")");
    const ClusterLink& foot = *cand[0];
    leg.foot = foot.link->name;
    leg.foot_offset = foot.pose.p;
    for (const auto& col : foot.link->collision_array) {
      if (col && col->geometry && col->geometry->type == urdf::Geometry::SPHERE) {
        const auto* s = dynamic_cast<const urdf::Sphere*>(col->geometry.get());
        if (!s) continue;
        if (!(finite(s->radius) && s->radius >= 0.0))
          throw UrdfError("link " + inQuotes(foot.link->name) + ": invalid sphere radius");
        leg.has_sphere = true;
        leg.radius = s->radius;
        leg.foot_offset = (foot.pose * toSE3(col->origin, "link " + inQuotes(foot.link->name) +
                                                              " <collision>")).p;
        break;
      }
    }
    if (!leg.foot_offset.allFinite())
      throw UrdfError("link " + inQuotes(foot.link->name) + ": non-finite foot position");
    return leg;
  }
}

/// Order legs by topology (see the header comment) and name them.
inline void orderByTopology(std::vector<LegInfo>& legs) {
  const int n = static_cast<int>(legs.size());
  auto byX = [](const LegInfo& a, const LegInfo& b) {
    const Vec3 pa = a.hip(), pb = b.hip();
    if (pa.x() != pb.x()) return pa.x() > pb.x();
    if (pa.y() != pb.y()) return pa.y() > pb.y();
    return a.root_joint < b.root_joint;
  };
  std::sort(legs.begin(), legs.end(), byX);
  if (n % 2 == 0) {
    for (int i = 0; i < n; i += 2) {
      LegInfo& a = legs[static_cast<size_t>(i)];
      LegInfo& b = legs[static_cast<size_t>(i + 1)];
      const bool swap = b.hip().y() > a.hip().y() ||
                        (b.hip().y() == a.hip().y() && b.root_joint < a.root_joint);
      if (swap) std::swap(a, b);
    }
    if (n == 4) {
      const char* names[4] = {"FL", "FR", "RL", "RR"};
      for (int i = 0; i < 4; ++i) legs[static_cast<size_t>(i)].name = names[i];
    } else {
      for (int i = 0; i < n; ++i)
        legs[static_cast<size_t>(i)].name = (i % 2 == 0 ? "L" : "R") + std::to_string(i / 2 + 1);
    }
  } else {
    for (int i = 0; i < n; ++i) legs[static_cast<size_t>(i)].name = "leg" + std::to_string(i);
  }
}

inline RobotInfo analyse(const urdf::ModelInterface& m, const UrdfOptions& opt, int n_legs,
                         int joints_per_leg) {
  RobotInfo R;
  R.name = m.getName();
  // Whole-file checks first, so the message names the faulty element wherever it is.
  for (const auto& kv : m.joints_)
    if (kv.second) checkJoint(*kv.second);
  for (const auto& kv : m.links_)
    if (kv.second) linkInertia(*kv.second);

  const urdf::Link* base = nullptr;
  if (!opt.base_link.empty()) {
    auto it = m.links_.find(opt.base_link);
    if (it == m.links_.end() || !it->second)
      throw UrdfError("base_link " + inQuotes(opt.base_link) + " not found in the URDF");
    base = it->second.get();
  } else {
    base = m.getRoot().get();
    if (!base) throw UrdfError("URDF has no root link");
    std::set<const urdf::Link*> seen{base};
    while (!hasMass(*base) && base->child_joints.size() == 1 && base->child_joints[0] &&
           base->child_joints[0]->type == urdf::Joint::FIXED) {
      const urdf::Link* next = &childOf(m, *base->child_joints[0]);
      if (!seen.insert(next).second) break;
      base = next;
    }
  }
  R.base_link = base->name;

  std::set<const urdf::Link*> visited;
  const Cluster B = rigidCluster(m, *base, true, visited);
  for (const auto& cl : B.links) R.base += actInertia(cl.pose, linkInertia(*cl.link));
  checkBody(R.base, "base link " + inQuotes(base->name));

  if (static_cast<int>(B.moving.size()) != n_legs) {
    std::string list;
    for (const auto& mv : B.moving) list += (list.empty() ? "" : ", ") + inQuotes(mv.first->name);
    throw UrdfError("wrong leg count: " + std::to_string(B.moving.size()) +
                    " chains hang off base link " + inQuotes(base->name) +
                    (list.empty() ? std::string() : " (" + list + ")") + ", the model expects " +
                    std::to_string(n_legs));
  }
  for (const auto& mv : B.moving) R.legs.push_back(followLeg(m, *mv.first, mv.second, opt, visited));
  // Everything must hang off the base: a link outside the tree would lose its mass.
  for (const auto& kv : m.links_)
    if (kv.second && !visited.count(kv.second.get()))
      throw UrdfError("link " + inQuotes(kv.first) + " is not connected to the base link " +
                      inQuotes(base->name));

  // Name discovery.
  bool by_name = static_cast<int>(opt.leg_prefixes.size()) == n_legs;
  std::vector<LegInfo> ordered;
  if (by_name) {
    std::vector<bool> used(R.legs.size(), false);
    for (const auto& p : opt.leg_prefixes) {
      int hit = -1, hits = 0;
      for (size_t i = 0; i < R.legs.size(); ++i) {
        if (startsWith(R.legs[i].root_joint, p) || startsWith(R.legs[i].root_link, p)) {
          hit = static_cast<int>(i);
          ++hits;
        }
      }
      if (hits != 1 || used[static_cast<size_t>(hit)]) {
        by_name = false;
        break;
      }
      used[static_cast<size_t>(hit)] = true;
      ordered.push_back(R.legs[static_cast<size_t>(hit)]);
      ordered.back().name = p;
    }
  }
  if (by_name) {
    R.legs = std::move(ordered);
  } else {
    orderByTopology(R.legs);
  }
  R.legs_from_names = by_name;

  for (const auto& leg : R.legs) {
    if (static_cast<int>(leg.joints.size()) != joints_per_leg) {
      std::string list;
      for (const auto& ji : leg.joints) list += (list.empty() ? "" : ", ") + inQuotes(ji.name);
      throw UrdfError("leg " + leg.name + " (from joint " + inQuotes(leg.root_joint) + ") has " +
                      std::to_string(leg.joints.size()) + " moving joints (" + list +
                      "), the model expects " + std::to_string(joints_per_leg));
    }
  }
  // One contact radius for the model.
  for (const auto& leg : R.legs) {
    if (leg.has_sphere != R.legs.front().has_sphere ||
        std::abs(leg.radius - R.legs.front().radius) > 1e-12)
      throw UrdfError("foot links " + inQuotes(R.legs.front().foot) + " and " + inQuotes(leg.foot) +
                      " have different contact spheres (the model has one foot radius)");
  }
  return R;
}

template <int Legs, int JointsPerLeg>
UrdfModel<Legs, JointsPerLeg> build(const urdf::ModelInterface& m, const UrdfOptions& opt) {
  const RobotInfo R = analyse(m, opt, Legs, JointsPerLeg);
  UrdfModel<Legs, JointsPerLeg> out;
  out.robot_name = R.name;
  out.base_link = R.base_link;
  out.legs_from_names = R.legs_from_names;
  auto& M = out.model;
  M.base_inertia = R.base;
  for (int l = 0; l < Legs; ++l) {
    const LegInfo& leg = R.legs[static_cast<size_t>(l)];
    out.leg_names[static_cast<size_t>(l)] = leg.name;
    out.foot_names[static_cast<size_t>(l)] = leg.foot;
    M.foot_offset[static_cast<size_t>(l)] = leg.foot_offset;
    for (int k = 0; k < JointsPerLeg; ++k) {
      const JointInfo& ji = leg.joints[static_cast<size_t>(k)];
      const int i = Model<Legs, JointsPerLeg>::jointIndex(l, k);
      const size_t si = static_cast<size_t>(i);
      out.joint_names[si] = ji.name;
      M.joint_placement[si] = ji.placement;
      M.joint_axis[si] = ji.axis;
      M.body_inertia[si] = ji.body;
      M.q_min[i] = ji.q_min;
      M.q_max[i] = ji.q_max;
      M.v_max[i] = ji.v_max;
      M.tau_max[i] = ji.tau_max;
      M.damping[i] = ji.damping;
      M.friction[i] = ji.friction;
    }
  }
  M.foot_radius = R.legs.front().radius;
  return out;
}

}  // namespace urdf_detail

/// Load a URDF document given as a string (see the header comment).
template <int Legs, int JointsPerLeg>
UrdfModel<Legs, JointsPerLeg> loadUrdfFromString(const std::string& xml, const UrdfOptions& opt = {}) {
  const urdf::ModelInterfaceSharedPtr m = urdf_detail::parse(xml);
  // Belt and braces: drop urdfdom's link <-> link shared_ptrs so that no
  // cycle can outlive the model (the joint-graph check should prevent any).
  struct Unlink {
    const urdf::ModelInterface& model;
    ~Unlink() {
      for (const auto& kv : model.links_) {
        if (!kv.second) continue;
        kv.second->child_links.clear();
        kv.second->child_joints.clear();
        kv.second->parent_joint.reset();
      }
    }
  } unlink{*m};
  return urdf_detail::build<Legs, JointsPerLeg>(*m, opt);
}

/// Load a URDF file; errors are prefixed with the path.
template <int Legs, int JointsPerLeg>
UrdfModel<Legs, JointsPerLeg> loadUrdf(const std::string& path, const UrdfOptions& opt = {}) {
  std::ifstream f(path, std::ios::in | std::ios::binary);
  if (!f) throw UrdfError("cannot open URDF file '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw UrdfError("cannot read URDF file '" + path + "'");
  try {
    return loadUrdfFromString<Legs, JointsPerLeg>(ss.str(), opt);
  } catch (const UrdfError& e) {
    throw UrdfError(path + ": " + e.what());
  }
}

}  // namespace quadctl
