#include "granum/measure/wall_load.hpp"

namespace granum::measure {

WallLoad wall_load(const sim::Simulation& s, int wall) {
  WallLoad out;
  const auto& wc = s.wall_contacts();
  const auto& p = s.particles();
  const auto& w = s.walls()[static_cast<std::size_t>(wall)];
  for (std::int32_t ref : wc.by_wall_id) {
    const auto r = static_cast<std::size_t>(ref);
    if (wc.w[r] != wall || !wc.touching[r]) continue;
    const auto k = static_cast<std::size_t>(wc.p[r]);
    Vec3 n;
    w.gap(p.x[k], p.radius[k], n);
    out.normal += dot(wc.f[r], n);
    out.total -= wc.f[r];
    ++out.contacts;
  }
  return out;
}

}  // namespace granum::measure
