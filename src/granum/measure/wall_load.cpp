#include "granum/measure/wall_load.hpp"

namespace granum::measure {

WallLoad wall_load(const sim::Simulation& s, int wall) {
  WallLoad out;
  if (s.decomposed()) {  // every rank's rows, in the same (wall, id) order and with the same terms
    for (const sim::WallRow& r : s.all_wall_rows()) {
      if (r.w != wall) continue;
      out.normal += r.normal;
      out.total -= r.f;
      ++out.contacts;
    }
    return out;
  }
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
