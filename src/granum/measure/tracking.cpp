#include "granum/measure/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granum::measure {

std::vector<ident_t> pick_nearest(const state::ParticleStore& p, const Vec3& point, int n_neighbours) {
  std::vector<ident_t> out;
  if (p.n_owned() == 0) return out;
  auto nearest_to = [&](const Vec3& x, std::size_t count, const std::vector<ident_t>& skip) {
    std::vector<std::pair<real_t, ident_t>> d;
    d.reserve(p.n_owned());
    for (std::size_t k = 0; k < p.n_owned(); ++k)
      if (std::find(skip.begin(), skip.end(), p.id[k]) == skip.end()) d.emplace_back(norm2(p.x[k] - x), p.id[k]);
    count = std::min(count, d.size());
    std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(count), d.end());
    std::vector<ident_t> ids;
    for (std::size_t k = 0; k < count; ++k) ids.push_back(d[k].second);
    return ids;
  };
  out = nearest_to(point, 1, {});
  const Vec3 xc = p.x[static_cast<std::size_t>(p.slot_of(out[0]))];
  const auto nb = nearest_to(xc, static_cast<std::size_t>(std::max(0, n_neighbours)), out);
  out.insert(out.end(), nb.begin(), nb.end());
  return out;
}

TrackSample sample_tracked(const state::ParticleStore& p, const std::vector<ident_t>& ids) {
  TrackSample s;
  for (ident_t id : ids) {
    const index_t k = p.slot_of(id);
    s.speed.push_back(k >= 0 ? norm(p.v[static_cast<std::size_t>(k)]) : std::numeric_limits<real_t>::quiet_NaN());
  }
  for (real_t v : s.speed) s.difference.push_back(s.speed.empty() ? 0 : v - s.speed[0]);
  return s;
}

}  // namespace granum::measure
