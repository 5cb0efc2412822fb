// Loads the A1 shipped with quadctl and computes its mass matrix.
#include <quadctl/io/urdf.hpp>
#include <quadctl/quadctl.hpp>
#include <iostream>

int main() {
  const auto a1 = quadctl::loadUrdf<4, 3>(std::string(QUADCTL_MODEL_DIR) + "/a1/a1.urdf");
  quadctl::Data<quadctl::Model<4, 3>> data;
  auto q = quadctl::neutralConfiguration(a1.model);
  const auto& M = quadctl::crba(a1.model, data, q);
  std::cout << "consumer: A1 mass " << M(0, 0) << " kg\n";
  return std::abs(M(0, 0) - a1.model.totalMass()) < 1e-12 ? 0 : 1;
}
