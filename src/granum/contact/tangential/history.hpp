// Shared step of every tangential model with history: keep the accumulated displacement xi in
// the current tangent plane, then add this step's sliding (physics.md 2.2).
//
//   xi <- |xi| (xi - (xi.n) n) / |xi - (xi.n) n|   rotate into the tangent plane, length kept
//   xi <- xi + v_t dt
// and the Coulomb cap shared by all tangential models:
//   F_t = -k_t xi - c_t v_t; if |k_t xi| > mu |F_n|: xi is shortened so that k_t |xi| = mu |F_n|
//   and F_t = -k_t xi (gross sliding, the dashpot is off), as in LIGGGHTS and PFC.
#pragma once
#include <cmath>

#include "granum/contact/geometry.hpp"

namespace granum::contact {

GRANUM_INLINE void rotate_into_plane(Vec3& xi, const Vec3& n) {
  const real_t len2 = norm2(xi);
  if (len2 == 0) return;
  Vec3 t = xi - dot(xi, n) * n;
  const real_t t2 = norm2(t);
  xi = t2 > 0 ? t * std::sqrt(len2 / t2) : Vec3{};
}

// Returns the tangential force on i; updates xi.
GRANUM_INLINE Vec3 coulomb_spring_dashpot(Vec3& xi, const Vec3& v_t, real_t k_t, real_t c_t, real_t f_n_abs,
                                   real_t mu, real_t dt) {
  xi += v_t * dt;
  const Vec3 f_spring = -k_t * xi;
  const real_t f_max = mu * f_n_abs;
  const real_t fs2 = norm2(f_spring);
  if (fs2 > f_max * f_max) {
    const real_t scale = f_max / std::sqrt(fs2);
    xi *= scale;
    return f_spring * scale;
  }
  return f_spring - c_t * v_t;
}

}  // namespace granum::contact
