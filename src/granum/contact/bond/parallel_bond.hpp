// Parallel bond: Potyondy, D.O. & Cundall, P.A. (2004), "A bonded-particle model for rock",
// International Journal of Rock Mechanics and Mining Sciences 41:1329-1364 (docs/models/parallel_bond.md).
//
// A bond is a short elastic cylinder of radius Rb between two spheres, acting in parallel with
// the contact law. Geometry (SI units throughout):
//   Rb = lambda min(R_i, R_j) [m],  A = pi Rb^2 [m^2],  I = pi Rb^4 / 4,  J = pi Rb^4 / 2 [m^4]
//   kb_n, kb_s: normal and shear stiffness per unit area [Pa/m]
// Carried quantities (the force and moments on grain i; j receives the opposite), created zero
// at bonding time and updated incrementally from the motion over one step dt:
//   n = (x_i - x_j) / |x_i - x_j|, bond centre c midway in the gap, lever arms r_i = c - x_i,
//   r_j = c - x_j; v_c = (v_i + w_i x r_i) - (v_j + w_j x r_j), w_rel = w_i - w_j, with the
//   mid-step velocities and the mid-step geometry (see bond_kinematics)
//   du_n = (v_c . n) dt (> 0 separating),  du_s = (v_c - (v_c . n) n) dt
//   dtheta_n = (w_rel . n) dt,  dtheta_s = (w_rel - (w_rel . n) n) dt
//   dF_n = -kb_n A du_n   (F_n > 0 in compression, P&C Eq. 8)
//   dF_s = -kb_s A du_s   (P&C Eq. 9)
//   dM_n = -kb_s J dtheta_n  (twist),  dM_s = -kb_n I dtheta_s  (bending; P&C Eq. 10)
// Before the increment the shear force and bending moment are rotated with the pair (P&C
// section 3.2, "rotate with the contact plane"): by the smallest rotation taking the previous
// normal to the current one, then about the current normal by the mean spin
// ((w_i + w_j)/2 . n) dt. Both are exact rotations (Rodrigues), so the magnitudes are kept and a
// rigidly moved and rotated pair keeps its loads (objectivity); a pair with no relative motion
// gets no increment.
// Force on i: F = F_n n + F_s; torques: T_i = r_i x F + M_n n + M_s, T_j = -r_j x F - M_n n - M_s
// (about any common point the torques balance, since r_i - r_j = -|x_i - x_j| n).
// Peak stresses at the bond periphery (P&C Eq. 11):
//   sigma = -F_n / A + |M_s| Rb / I  (tension positive) [Pa],  tau = |F_s| / A + |M_n| Rb / J [Pa]
// Breakage, per bond strengths sigma_c (tensile) and tau_c (shear) [Pa]:
//   tension_shear (P&C): sigma >= sigma_c -> tension, else tau >= tau_c -> shear
//   combined (option):   sigma+/sigma_c + tau/tau_c >= 1, with sigma+ = max(sigma, 0); the mode is
//                        the larger of the two ratios (tension on a tie)
// Elastic energy stored in a bond [J]:
//   U = F_n^2 / (2 kb_n A) + |F_s|^2 / (2 kb_s A) + M_n^2 / (2 kb_s J) + |M_s|^2 / (2 kb_n I)
// No bond damping (P&C have none; quasi-static runs use local damping, integrate/velocity_verlet.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "granum/core/vec3.hpp"

namespace granum::contact::bond {

enum class Criterion : std::uint8_t { tension_shear = 0, combined = 1 };
enum class BreakMode : std::uint8_t { none = 0, tension = 1, shear = 2, removed = 3 };

// Section of a bond from its radius Rb [m].
struct Section {
  real_t rb = 0, area = 0, i = 0, j = 0;  // [m], [m^2], [m^4], [m^4]
};
GRANUM_INLINE Section section_of(real_t rb) {
  const real_t r2 = rb * rb;
  return {rb, pi * r2, 0.25 * pi * r2 * r2, 0.5 * pi * r2 * r2};
}

// What one bond carries between steps (the force and moments on i, in the world frame).
struct BondLoad {
  real_t fn = 0;  // normal force [N], > 0 compression
  Vec3 fs;        // shear force on i [N], perpendicular to n
  real_t mn = 0;  // twisting moment on i about n [N m]
  Vec3 ms;        // bending moment on i [N m], perpendicular to n
  Vec3 n;         // normal at the last evaluation (zero before the first)
};

// A rotation in Rodrigues form, v' = c v + a x v + g (u . v) u, built once and applied to both
// carried vectors (one division, one sine and cosine per bond and step).
struct Rotation {
  Vec3 a, u;
  real_t c = 1, g = 0;
  GRANUM_INLINE Vec3 apply(const Vec3& v) const { return c * v + cross(a, v) + (g * dot(u, v)) * u; }
};

// The smallest rotation taking unit a to unit b (axis a x b); the identity, exactly, for a == b.
GRANUM_INLINE Rotation rotation_from_to(const Vec3& a, const Vec3& b) {
  const Vec3 k = cross(a, b);  // sin(angle) * axis
  const real_t s2 = norm2(k);
  if (s2 == 0) return {};
  const real_t c = dot(a, b);  // cos(angle)
  return {k, k, c, (1 - c) / s2};
}

// The rotation about unit axis n by angle phi [rad].
GRANUM_INLINE Rotation rotation_about(const Vec3& n, real_t phi) {
  if (phi == 0) return {};
  const real_t c = std::cos(phi), s = std::sin(phi);
  return {s * n, n, c, 1 - c};
}

GRANUM_INLINE Vec3 rotate_about(const Vec3& v, const Vec3& n, real_t phi) { return rotation_about(n, phi).apply(v); }

// Kinematics of one bonded pair at one evaluation. The velocities are those of the middle of the
// step (velocity Verlet: x_new = x_old + dt v), so the increments are taken in the mid-step
// configuration d_mid = d - (dt/2)(v_i - v_j): with it a rigid rotation by theta per step leaves a
// residual of O(theta^3) per step in the shear increment and O(theta^4) in the normal one,
// against O(theta^2) with the end-of-step normal (docs/models/parallel_bond.md, "Objectivity").
struct BondKinematics {
  Vec3 n;         // unit normal from j to i at the end of the step
  Vec3 n_mid;     // the same at the middle of the step
  Vec3 r_i, r_j;  // lever arms from the centres to the bond centre, end of step [m]
  Vec3 v_c;       // relative velocity of the bond centre, i minus j, mid-step [m/s]
  Vec3 w_i, w_j;  // angular velocities [rad/s]
};

// d = x_i - x_j at the end of the step, dist = |d| > 0.
GRANUM_INLINE BondKinematics bond_kinematics(const Vec3& d, real_t dist, real_t r_i, real_t r_j, const Vec3& v_i,
                                             const Vec3& v_j, const Vec3& w_i, const Vec3& w_j, real_t dt) {
  BondKinematics k;
  k.n = (1.0 / dist) * d;
  const real_t half_gap = 0.5 * (dist - r_i - r_j);
  k.r_i = (-(r_i + half_gap)) * k.n;
  k.r_j = (r_j + half_gap) * k.n;
  const Vec3 dv = v_i - v_j;
  const Vec3 d_mid = d - (0.5 * dt) * dv;
  const real_t dist_mid = norm(d_mid);
  k.n_mid = dist_mid > 0 ? (1.0 / dist_mid) * d_mid : k.n;
  const real_t half_gap_mid = 0.5 * (dist_mid - r_i - r_j);
  const Vec3 ri_mid = (-(r_i + half_gap_mid)) * k.n_mid, rj_mid = (r_j + half_gap_mid) * k.n_mid;
  k.v_c = dv + cross(w_i, ri_mid) - cross(w_j, rj_mid);
  k.w_i = w_i;
  k.w_j = w_j;
  return k;
}

// One incremental update over dt (dt = 0: only rotate to the current normal, no increment).
GRANUM_INLINE void update(BondLoad& b, const BondKinematics& k, const Section& s, real_t kn, real_t ks, real_t dt) {
  const Vec3& n = k.n;
  if (norm2(b.n) != 0) {
    const Rotation tilt = rotation_from_to(b.n, n);
    b.fs = tilt.apply(b.fs);
    b.ms = tilt.apply(b.ms);
  }
  const Rotation spin = rotation_about(n, 0.5 * dot(k.w_i + k.w_j, k.n_mid) * dt);
  b.fs = spin.apply(b.fs);
  b.ms = spin.apply(b.ms);
  // keep both exactly in the shear plane (round-off of the rotations)
  b.fs -= dot(b.fs, n) * n;
  b.ms -= dot(b.ms, n) * n;
  b.n = n;
  if (dt == 0) return;
  const Vec3& nm = k.n_mid;
  const real_t du_n = dot(k.v_c, nm) * dt;
  Vec3 du_s = dt * (k.v_c - dot(k.v_c, nm) * nm);
  du_s -= dot(du_s, n) * n;  // into the end-of-step shear plane
  const Vec3 w_rel = k.w_i - k.w_j;
  const real_t dth_n = dot(w_rel, nm) * dt;
  Vec3 dth_s = dt * (w_rel - dot(w_rel, nm) * nm);
  dth_s -= dot(dth_s, n) * n;
  b.fn -= kn * s.area * du_n;
  b.fs -= (ks * s.area) * du_s;
  b.mn -= ks * s.j * dth_n;
  b.ms -= (kn * s.i) * dth_s;
}

// Peak normal (tension positive) and shear stress at the bond periphery [Pa].
struct BondStress {
  real_t sigma = 0, tau = 0;
};
GRANUM_INLINE BondStress stress(const BondLoad& b, const Section& s) {
  return {-b.fn / s.area + norm(b.ms) * s.rb / s.i, norm(b.fs) / s.area + std::fabs(b.mn) * s.rb / s.j};
}

// The mode in which a bond with these stresses breaks, or none.
GRANUM_INLINE BreakMode breakage(const BondStress& st, real_t sigma_c, real_t tau_c, Criterion c) {
  if (c == Criterion::combined) {
    const real_t rt = std::max(st.sigma, real_t{0}) / sigma_c, rs = st.tau / tau_c;
    if (rt + rs < 1) return BreakMode::none;
    return rt >= rs ? BreakMode::tension : BreakMode::shear;
  }
  if (st.sigma >= sigma_c) return BreakMode::tension;
  if (st.tau >= tau_c) return BreakMode::shear;
  return BreakMode::none;
}

// Force on i and torques on i and j from the carried loads.
struct BondForce {
  Vec3 f, t_i, t_j;
};
GRANUM_INLINE BondForce forces(const BondLoad& b, const BondKinematics& k) {
  BondForce out;
  out.f = b.fn * k.n + b.fs;
  const Vec3 m = b.mn * k.n + b.ms;
  out.t_i = cross(k.r_i, out.f) + m;
  out.t_j = cross(k.r_j, -out.f) - m;
  return out;
}

// Elastic energy stored in a bond [J].
GRANUM_INLINE real_t elastic_energy(const BondLoad& b, const Section& s, real_t kn, real_t ks) {
  return b.fn * b.fn / (2 * kn * s.area) + norm2(b.fs) / (2 * ks * s.area) + b.mn * b.mn / (2 * ks * s.j) +
         norm2(b.ms) / (2 * kn * s.i);
}

}  // namespace granum::contact::bond
