// Head-on and oblique impact harness for the verification tests: runs one collision and records
// the peak overlap, peak normal force, contact duration and the velocities after it.
#pragma once
#include <cmath>

#include "helpers.hpp"

namespace granum::test {

struct ImpactResult {
  real_t delta_max = 0, f_max = 0, t_contact = 0;
  Vec3 v_after, omega_after;  // of body 0 (the sphere that hits the wall, or the first sphere)
  Vec3 v_after_1;             // of the second sphere (two-sphere impact)
  real_t ke_before = 0, ke_after = 0;
};

// Runs until the bodies have separated. `sim` holds one or two spheres, ids 0 (and 1), already
// set up with initial velocities; the contact is measured as the sum over all touching rows.
inline ImpactResult run_impact(sim::Simulation& sim, std::int64_t max_steps) {
  ImpactResult r;
  r.ke_before = sim.kinetic_energy() + sim.rotational_energy();
  bool started = false;
  real_t t0 = 0, prev_delta = 0, prev_t = 0;
  for (std::int64_t k = 0; k < max_steps; ++k) {
    sim.step();
    real_t delta = 0, fn = 0;
    const auto& pc = sim.pair_contacts();
    for (std::size_t q = 0; q < pc.size(); ++q)
      if (pc.touching[q]) {
        delta = sim.pair_overlap(q);
        fn = norm(pc.f[q]);
      }
    const auto& wc = sim.wall_contacts();
    for (std::size_t q = 0; q < wc.size(); ++q)
      if (wc.touching[q]) {
        delta = wc.overlap[q];
        fn = std::fabs(dot(wc.f[q], sim.walls()[0].normal));
      }
    const real_t t = sim.time();
    if (delta > 0 && !started) {
      started = true;
      // the overlap grows linearly at first: interpolate the instant it became positive
      const real_t f = delta / (delta - prev_delta);
      t0 = t - f * (t - prev_t);
    }
    if (started) {
      r.delta_max = std::max(r.delta_max, delta);
      r.f_max = std::max(r.f_max, fn);
      if (delta <= 0) {
        // the overlap is not recorded when negative: extrapolate it linearly from the last two
        // touching values via the relative approach speed at the end of the contact
        const auto& p = sim.particles();
        real_t vn;
        if (p.size() == 2) {
          const Vec3 d = p.x[p.slot_of(0)] - p.x[p.slot_of(1)];
          vn = dot(p.v[p.slot_of(0)] - p.v[p.slot_of(1)], d / norm(d));
          const real_t gap = norm(d) - p.radius[0] - p.radius[1];
          r.t_contact = (t - gap / vn) - t0;
        } else {
          const Vec3 nrm = sim.walls()[0].normal;
          vn = dot(p.v[0], nrm);
          const real_t gap = dot(p.x[0] - sim.walls()[0].point, nrm) - p.radius[0];
          r.t_contact = (t - gap / vn) - t0;
        }
        break;
      }
    }
    prev_delta = delta;
    prev_t = t;
  }
  const auto& p = sim.particles();
  r.v_after = p.v[static_cast<std::size_t>(p.slot_of(0))];
  r.omega_after = p.omega[static_cast<std::size_t>(p.slot_of(0))];
  if (p.size() > 1) r.v_after_1 = p.v[static_cast<std::size_t>(p.slot_of(1))];
  r.ke_after = sim.kinetic_energy() + sim.rotational_energy();
  return r;
}

}  // namespace granum::test
