// ContactGeometry: what every contact sub-model reads about one touching pair (docs/notation.md).
//
//   delta = R_i + R_j - |x_i - x_j|                  overlap [m], > 0 in contact
//   n     = (x_i - x_j) / |x_i - x_j|                unit normal; a repulsive force on i is along +n
//   1/R*  = 1/R_i + 1/R_j,  1/m* = 1/m_i + 1/m_j     (a wall: R* = R_i, m* = m_i)
//   v_rel = (v_i - v_j) - (R_i' omega_i + R_j' omega_j) x n,  lever arms R' = R - delta/2
//   w_rel = omega_i - omega_j                        (rolling)
// A wall is a partner of infinite radius and mass that does not rotate: lever_j = 0.
#pragma once
#include <cstdint>

#include "granum/core/vec3.hpp"

namespace granum::contact {

struct ContactGeometry {
  Vec3 n;                                       // unit normal from j to i
  real_t delta = 0;                             // overlap [m]
  real_t r_eff = 0;                             // R* [m]
  real_t m_eff = 0;                             // m* [kg]
  real_t lever_i = 0;                           // R_i' [m]
  real_t lever_j = 0;                           // R_j' [m]; 0 for a wall
  real_t r_min = 0;                             // min(R_i, R_j) [m], for a linear stiffness derived from E
  real_t length = 0;                            // R_i + R_j (wall: R_i) [m], same use
  real_t inv_inertia_sum = 0;                   // 1/I_i + 1/I_j [1/(kg m^2)]; rolling torque limiter
  real_t m_i = 0, m_j = 0;                      // masses [kg]; m_j = 0 stands for a wall (infinite)
  real_t r_i = 0, r_j = 0;                      // radii [m]
  real_t inv_inertia_i = 0, inv_inertia_j = 0;  // [1/(kg m^2)]
  Vec3 v_rel;                                   // relative velocity of the contact point, i minus j [m/s]
  Vec3 w_rel;                                   // omega_i - omega_j [rad/s]
};

// History a contact keeps between steps, stored in the frame of the lower id (the partner sees
// it negated, which the kernel never needs because it always evaluates with i = lower id).
// The scalars in `t` serve the incremental tangential models (tangential/mindlin_rescale.hpp,
// tangential/thornton_yin.hpp); the total-form models leave them 0.
struct TangentialState {
  real_t a_prev = 0;      // contact radius sqrt(R* delta) at the previous step [m]
  real_t n_prev = 0;      // elastic normal force at the previous step [N] (thornton_yin)
  real_t t_star = 0;      // T*, tangential force at the last loading -> unloading turning point [N]
  real_t t_2star = 0;     // T**, at the last unloading -> reloading turning point [N]
  std::int32_t mode = 0;  // thornton_yin branch: 0 loading, 1 unloading, 2 reloading
  std::int32_t sign = 0;  // thornton_yin: axis u = sign * xi/|xi| (0: no axis yet)
};

struct ContactHistory {
  Vec3 xi;      // tangential history: displacement [m] (linear, mindlin), or elastic force [N] (incremental models)
  Vec3 m_roll;  // elastic rolling torque, epsd [N m]
  TangentialState t;
};

// Result for one pair: the force on i (j receives -f), and the torque on each body.
struct ContactForce {
  Vec3 f;             // [N] on i
  Vec3 t_i, t_j;      // [N m]
  real_t f_n_el = 0;  // elastic part of the normal force [N], >= 0
};

// What a normal model returns.
struct NormalResult {
  real_t f_el;  // elastic normal force [N]
  real_t s_n;   // normal contact stiffness dF/d delta [N/m], read by damping and rolling
  real_t a;     // Hertz contact radius sqrt(R* delta) [m], shared with Mindlin
};

// R* and m* of a pair with one division: 1/((R_i + R_j)(m_i + m_j)) serves both. Formed at each
// evaluation: storing them per contact row (16 bytes) cost more in memory traffic than the
// division saves.
struct EffectiveRadiusMass {
  real_t r_eff, m_eff;
};
GRANUM_INLINE EffectiveRadiusMass effective_radius_mass(real_t r_i, real_t r_j, real_t m_i, real_t m_j) {
  const real_t rs = r_i + r_j, ms = m_i + m_j, inv = 1.0 / (rs * ms);
  return {r_i * r_j * ms * inv, m_i * m_j * rs * inv};
}

// Geometry for particle-particle contact; d = x_i - x_j (minimum image), dist = |d| > 0, and rm
// from effective_radius_mass() of the same pair.
GRANUM_INLINE ContactGeometry pair_geometry(const Vec3& d, real_t dist, real_t r_i, real_t r_j, EffectiveRadiusMass rm,
                                            real_t m_i, real_t m_j, real_t inv_inertia_i, real_t inv_inertia_j,
                                            const Vec3& v_i, const Vec3& v_j, const Vec3& w_i, const Vec3& w_j) {
  ContactGeometry g;
  g.n = d * (1.0 / dist);
  g.delta = r_i + r_j - dist;
  g.r_eff = rm.r_eff;
  g.m_eff = rm.m_eff;
  g.lever_i = r_i - 0.5 * g.delta;
  g.lever_j = r_j - 0.5 * g.delta;
  g.r_min = r_i < r_j ? r_i : r_j;
  g.length = r_i + r_j;
  g.inv_inertia_sum = inv_inertia_i + inv_inertia_j;
  g.m_i = m_i;
  g.m_j = m_j;
  g.r_i = r_i;
  g.r_j = r_j;
  g.inv_inertia_i = inv_inertia_i;
  g.inv_inertia_j = inv_inertia_j;
  g.v_rel = (v_i - v_j) - cross(g.lever_i * w_i + g.lever_j * w_j, g.n);
  g.w_rel = w_i - w_j;
  return g;
}

// The same, forming R* and m* here (tests, benchmarks, one-off evaluations).
GRANUM_INLINE ContactGeometry pair_geometry(const Vec3& d, real_t dist, real_t r_i, real_t r_j, real_t m_i, real_t m_j,
                                            real_t inv_inertia_i, real_t inv_inertia_j, const Vec3& v_i,
                                            const Vec3& v_j, const Vec3& w_i, const Vec3& w_j) {
  return pair_geometry(d, dist, r_i, r_j, effective_radius_mass(r_i, r_j, m_i, m_j), m_i, m_j, inv_inertia_i,
                       inv_inertia_j, v_i, v_j, w_i, w_j);
}

// Geometry for a particle touching a wall; n points from the wall into the particle, delta > 0,
// v_w is the wall's velocity at the contact point.
GRANUM_INLINE ContactGeometry wall_geometry(const Vec3& n, real_t delta, real_t r_i, real_t m_i, real_t inv_inertia_i,
                                            const Vec3& v_i, const Vec3& w_i, const Vec3& v_w) {
  ContactGeometry g;
  g.n = n;
  g.delta = delta;
  g.r_eff = r_i;
  g.m_eff = m_i;
  g.lever_i = r_i - 0.5 * delta;
  g.lever_j = 0;
  g.r_min = r_i;
  g.length = r_i;
  g.inv_inertia_sum = inv_inertia_i;
  g.m_i = m_i;
  g.r_i = r_i;
  g.inv_inertia_i = inv_inertia_i;
  g.v_rel = (v_i - v_w) - cross(g.lever_i * w_i, n);
  g.w_rel = w_i;
  return g;
}

}  // namespace granum::contact
