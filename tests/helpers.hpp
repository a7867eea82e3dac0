// Small builders shared by the tests: one material, one simulation, a sphere or two.
#pragma once
#include "granum/sim/simulation.hpp"

namespace granum::test {

inline state::Material material(real_t E, real_t nu, real_t rho, real_t e_n = 1, real_t mu = 0, real_t mu_roll = 0) {
  state::Material m;
  m.name = "m";
  m.E = E;
  m.nu = nu;
  m.density = rho;
  m.e_n = e_n;
  m.mu = mu;
  m.mu_roll = mu_roll;
  return m;
}

inline state::Material rigid(real_t e_n = 1, real_t mu = 0, real_t mu_roll = 0) {
  state::Material m = material(1, 0, 1, e_n, mu, mu_roll);
  m.name = "rigid";
  m.rigid = true;
  return m;
}

inline walls::Wall plane(Vec3 point, Vec3 normal, int material = 1) {
  walls::Wall w;
  w.name = "plane";
  w.kind = walls::WallKind::plane;
  w.point = point;
  w.normal = normal / norm(normal);
  w.material = material;
  return w;
}

}  // namespace granum::test
