#include "granum/measure/oedometer.hpp"

#include <cmath>

#include "granum/measure/wall_load.hpp"

namespace granum::measure {

OedometerState measure_oedometer(const sim::Simulation& s, const OedometerCell& c) {
  OedometerState o;
  const auto& w = s.walls();
  const auto& bot = w[static_cast<std::size_t>(c.bottom)];
  const auto& top = w[static_cast<std::size_t>(c.top)];
  o.height = dot(top.point - bot.point, bot.normal);
  const auto& p = s.particles();
  for (index_t k : p.by_id()) {
    const real_t r = p.radius[static_cast<std::size_t>(k)];
    o.grain_volume += (4.0 / 3.0) * pi * r * r * r;
    o.weight += p.mass[static_cast<std::size_t>(k)] * norm(s.config().gravity);
  }
  const real_t v = c.area * o.height;
  o.void_ratio = o.grain_volume > 0 ? (v - o.grain_volume) / o.grain_volume : 0;
  o.porosity = o.void_ratio / (1 + o.void_ratio);
  o.solid_fraction = v > 0 ? o.grain_volume / v : 0;
  o.f_top = wall_load(s, c.top).normal;
  o.f_bottom = wall_load(s, c.bottom).normal;
  o.p_top = o.f_top / c.area;
  o.p_bottom = o.f_bottom / c.area;
  o.sigma_z = 0.5 * (o.p_top + o.p_bottom);
  if (c.side >= 0) {
    const WallLoad side = wall_load(s, c.side);
    o.f_side_normal = side.normal;
    // friction on the side wall along the bottom normal (upward): positive when the grains pull
    // the wall down, i.e. the wall carries part of their weight
    o.f_side_z = -dot(side.total, bot.normal);
    const real_t perim = c.side_radius > 0 ? 2 * pi * c.side_radius : c.side_perimeter;
    o.sigma_r = perim > 0 && o.height > 0 ? side.normal / (perim * o.height) : 0;
  }
  o.k0 = o.sigma_z > 0 ? o.sigma_r / o.sigma_z : 0;
  return o;
}

}  // namespace granum::measure
