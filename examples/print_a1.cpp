// print_a1 [path/to/a1.urdf]: load the A1 and print what quadctl sees.
// Default path: QUADCTL_MODEL_DIR/a1/a1.urdf.
#include <cstdio>
#include <string>

#include "quadctl/io/urdf.hpp"

#include "quadctl/quadctl.hpp"

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf";
  using ModelT = quadctl::Model<4, 3>;
  quadctl::UrdfModel<4, 3> a;
  try {
    a = quadctl::loadUrdf<4, 3>(path);
  } catch (const quadctl::UrdfError& e) {
    std::fprintf(stderr, "print_a1: %s\n", e.what());
    return 1;
  }
  const ModelT& m = a.model;
  std::printf("robot '%s' from %s\nbase link '%s', legs found by %s\n", a.robot_name.c_str(), path.c_str(),
              a.base_link.c_str(), a.legs_from_names ? "name" : "topology");
  std::printf("total mass %.6f kg (base %.6f kg), foot radius %.4f m\n\n", m.totalMass(), m.base_inertia.m,
              m.foot_radius);
  std::printf("%-3s %-16s %9s %9s %7s %7s %7s  %s\n", "i", "joint", "q_min", "q_max", "v_max", "tau_max",
              "mass", "axis");
  for (int i = 0; i < ModelT::nj; ++i) {
    const auto& ax = m.joint_axis[i];
    std::printf("%-3d %-16s %9.4f %9.4f %7.2f %7.2f %7.4f  (%g %g %g)\n", i,
                a.joint_names[static_cast<size_t>(i)].c_str(), m.q_min[i], m.q_max[i], m.v_max[i],
                m.tau_max[i], m.body_inertia[i].m, ax.x(), ax.y(), ax.z());
  }
  std::printf("\n");
  for (int l = 0; l < 4; ++l) {
    const auto& f = m.foot_offset[l];
    const auto h = m.hipPosition(l);
    std::printf("leg %s: hip at (%.4f %.4f %.4f) in the base, foot '%s' at (%.4f %.4f %.4f) in the %s frame\n",
                a.leg_names[static_cast<size_t>(l)].c_str(), h.x(), h.y(), h.z(),
                a.foot_names[static_cast<size_t>(l)].c_str(), f.x(), f.y(), f.z(),
                a.joint_names[static_cast<size_t>(ModelT::footBody(l))].c_str());
  }
  // Standing: thigh 0.8 rad, calf -1.5 rad, base raised until the foot
  // spheres touch the ground z = 0.
  using namespace quadctl;
  Data<ModelT> data;
  ModelT::ConfigVector q = neutralConfiguration(m);
  for (int l = 0; l < 4; ++l) {
    q[7 + ModelT::jointIndex(l, 1)] = 0.8;
    q[7 + ModelT::jointIndex(l, 2)] = -1.5;
  }
  forwardKinematics(m, data, q);
  q[2] = m.foot_radius - data.foot_pos[0].z();
  crba(m, data, q);
  forwardKinematics(m, data, q);
  computeFootJacobians(m, data);
  std::printf("\nstanding q: thigh 0.8 rad, calf -1.5 rad, base z %.4f m\n\nmass matrix M(q) (%dx%d):\n",
              q[2], ModelT::nv, ModelT::nv);
  for (int r = 0; r < ModelT::nv; ++r) {
    for (int c = 0; c < ModelT::nv; ++c) std::printf("%8.4f", data.M(r, c));
    std::printf("\n");
  }
  for (int l = 0; l < 4; ++l) {
    const auto& p = data.foot_pos[l];
    std::printf("\nfoot %s at (%.4f %.4f %.4f), Jacobian (3x%d, world):\n", a.leg_names[static_cast<size_t>(l)].c_str(),
                p.x(), p.y(), p.z(), ModelT::nv);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < ModelT::nv; ++c) std::printf("%8.4f", data.J_foot[l](r, c));
      std::printf("\n");
    }
  }
  return 0;
}
