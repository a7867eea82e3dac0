#include "granum/protocol/pressure_servo.hpp"

#include <algorithm>
#include <cmath>

#include "granum/measure/wall_load.hpp"

namespace granum::protocol {

WallStiffness wall_contact_stiffness(const sim::Simulation& s, int wall) {
  const auto& w = s.walls()[static_cast<std::size_t>(wall)];
  WallStiffness out;
  // One touching row: its grain's overlap, radius, mass and material.
  auto add = [&](real_t overlap, real_t radius, real_t mass, int material) {
    const auto& pp = s.pair(w.material, material);
    contact::ContactGeometry g;
    g.delta = overlap;
    g.r_eff = radius;
    g.r_min = radius;
    g.length = radius;
    const contact::NormalResult nr = s.config().law.normal == contact::NormalKind::hertz
                                         ? contact::Hertz::evaluate(g, pp)
                                         : contact::LinearSpring::evaluate(g, pp);
    out.k += nr.s_n;
    out.c += pp.gamma * std::sqrt(mass * nr.s_n);
  };
  if (s.decomposed()) {  // every rank's rows, in (wall, id) order
    for (const sim::WallRow& r : s.all_wall_rows())
      if (r.w == wall) add(r.overlap, r.radius, r.mass, r.material);
    return out;
  }
  const auto& wc = s.wall_contacts();
  const auto& p = s.particles();
  for (std::int32_t ref : wc.by_wall_id) {
    const auto r = static_cast<std::size_t>(ref);
    if (wc.w[r] != wall || !wc.touching[r]) continue;
    const auto slot = static_cast<std::size_t>(wc.p[r]);
    add(wc.overlap[r], p.radius[slot], p.mass[slot], p.material[slot]);
  }
  return out;
}

real_t PressureServo::update(sim::Simulation& s, real_t sigma_target) {
  auto& w = s.walls()[static_cast<std::size_t>(c_.wall)];
  const real_t sigma = measure::wall_load(s, c_.wall).normal / c_.area;
  const WallStiffness ks = wall_contact_stiffness(s, c_.wall);
  real_t v = c_.v_max;
  if (ks.k > 0) v = c_.alpha * c_.area / (ks.k * s.dt() + ks.c) * (sigma_target - sigma);
  v = std::clamp(v, -c_.v_max, c_.v_max);
  if (c_.accel_time > 0) {
    const real_t before = w.motion.kind == walls::MotionKind::controlled ? dot(w.motion.velocity, w.normal) : 0;
    const real_t grow = c_.v_max * s.dt() / c_.accel_time;
    const real_t limit = (v > 0) == (before > 0) && before != 0 ? std::fabs(before) + grow : grow;
    if (std::fabs(v) > limit) v = std::copysign(limit, v);
  }
  w.motion.kind = walls::MotionKind::controlled;
  w.motion.velocity = w.normal * v;
  return sigma;
}

}  // namespace granum::protocol
