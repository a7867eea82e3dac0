// Elastic energy stored in one contact: the work its springs give back when unloaded, used by
// the energy balance of the crushing test (docs/crush.md).
//
//   linear normal:  U_n = integral_0^delta k_n x dx                 = (1/2) k_n delta^2
//   Hertz normal:   U_n = integral_0^delta (4/3) E* sqrt(R*) x^1.5 dx = (8/15) E* sqrt(R*) delta^(5/2)
//   tangential, total form (linear, mindlin; xi = spring displacement [m]):
//                   U_t = (1/2) k_t |xi|^2
//   tangential, incremental form (mindlin_rescale, thornton_yin; xi = elastic force T [N]):
//                   U_t = |T|^2 / (2 k_t)
// [J]. The tangential forms are exact for a constant k_t; for the Mindlin stiffness
// k_t = 8 G* sqrt(R* delta), which changes with delta, they are the energy of a spring with
// today's stiffness (for the total form the model itself is not conservative then:
// tangential/mindlin.hpp). The dashpots store nothing. Source: Johnson (1985), Contact Mechanics,
// ch. 4 (Hertz), the models' own pages in docs/models/.
#pragma once
#include <cmath>

#include "granum/core/vec3.hpp"

namespace granum::contact {

inline real_t linear_normal_energy(real_t k_n, real_t delta) { return 0.5 * k_n * delta * delta; }

inline real_t hertz_normal_energy(real_t e_eff, real_t r_eff, real_t delta) {
  return (8.0 / 15.0) * e_eff * std::sqrt(r_eff) * delta * delta * std::sqrt(delta);
}

inline real_t spring_energy_from_displacement(real_t k_t, const Vec3& xi) { return 0.5 * k_t * norm2(xi); }

inline real_t spring_energy_from_force(real_t k_t, const Vec3& t) { return k_t > 0 ? 0.5 * norm2(t) / k_t : 0; }

}  // namespace granum::contact
