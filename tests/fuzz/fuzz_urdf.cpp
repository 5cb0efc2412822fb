// libFuzzer target for the URDF loader.
// Contract under test: loadUrdfFromString<4, 3> either returns a usable model
// (every number finite, unit axes, positive masses, a finite mass matrix) or
// throws quadctl::UrdfError.  Any other exception, crash, sanitizer report or
// a loaded model that breaks those invariants is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadctl/dynamics/crba.hpp"
#include "quadctl/io/urdf.hpp"

namespace {

using ModelT = quadctl::Model<4, 3>;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_urdf: loaded model violates an invariant: %s\n", what);
  std::abort();
}

void checkModel(const ModelT& m) {
  auto finiteInertia = [](const quadctl::Inertia& I) {
    return std::isfinite(I.m) && I.m > 0.0 && I.c.allFinite() && I.Ic.allFinite();
  };
  if (!finiteInertia(m.base_inertia)) fail("base inertia");
  for (int i = 0; i < ModelT::nj; ++i) {
    if (!finiteInertia(m.body_inertia[i])) fail("body inertia");
    if (!m.joint_placement[i].R.allFinite() || !m.joint_placement[i].p.allFinite()) fail("placement");
    if (!(std::abs(m.joint_axis[i].norm() - 1.0) < 1e-9)) fail("axis not unit");
  }
  for (int l = 0; l < ModelT::kLegs; ++l)
    if (!m.foot_offset[l].allFinite()) fail("foot offset");
  if (!(std::isfinite(m.foot_radius) && m.foot_radius >= 0.0)) fail("foot radius");
  if (!m.q_min.allFinite() || !m.q_max.allFinite() || !m.v_max.allFinite() || !m.tau_max.allFinite())
    fail("limits");
  if ((m.q_min.array() > m.q_max.array()).any()) fail("q_min > q_max");
  if (!((m.v_max.array() > 0.0).all() && (m.tau_max.array() > 0.0).all())) fail("v/tau limits");
  quadctl::Data<ModelT> data;
  ModelT::ConfigVector q = quadctl::neutralConfiguration(m);
  for (int i = 0; i < ModelT::nj; ++i) q[7 + i] = 0.1 * (i + 1);
  quadctl::crba(m, data, q);
  if (!data.M.allFinite()) fail("mass matrix not finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const auto loaded = quadctl::loadUrdfFromString<4, 3>(xml);
    checkModel(loaded.model);
    // Accepted: also exercise discovery by topology and an explicit base.
    quadctl::UrdfOptions opt;
    opt.leg_prefixes.clear();
    checkModel(quadctl::loadUrdfFromString<4, 3>(xml, opt).model);
    opt.base_link = loaded.base_link;
    checkModel(quadctl::loadUrdfFromString<4, 3>(xml, opt).model);
  } catch (const quadctl::UrdfError&) {
    // rejected: fine
  }
  return 0;
}
