#include "granum/app/initial_overlaps.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/core/error.hpp"
#include "granum/neighbor/neighbor_list.hpp"

namespace granum::app {

namespace {

constexpr std::size_t kShow = 20;

// per source; a file or dump its overlap_tolerance in use (a granule file's from its header)
std::vector<real_t> tolerances(const CaseConfig& c) {
  std::vector<real_t> out;
  for (const auto& s : c.sources)
    out.push_back(s.kind == SourceKind::file || s.kind == SourceKind::dump ? overlap_tolerance_of(s) : 1e-6);
  return out;
}

std::string describe(const CaseConfig& c, const sim::Simulation& sim, std::size_t slot, std::size_t first_new,
                     const std::vector<GrainOrigin>& origin) {
  const auto& p = sim.particles();
  const std::string grain =
      fmt::format("grain {} at ({:.6g}, {:.6g}, {:.6g}) m", p.id[slot], p.x[slot].x, p.x[slot].y, p.x[slot].z);
  if (slot < first_new) return grain + " (already in the simulation)";
  const GrainOrigin& o = origin[slot - first_new];
  const ParticleSourceSpec& s = c.sources[static_cast<std::size_t>(o.source)];
  if (o.line > 0) return fmt::format("{} ('{}' line {}, [[particles]] at {})", grain, s.path, o.line, s.where);
  return fmt::format("{} ([[particles]] at {})", grain, s.where);
}

}  // namespace

void check_initial_overlaps(const CaseConfig& c, const sim::Simulation& sim, std::size_t first_new,
                            const std::vector<GrainOrigin>& origin, const std::string& stage) {
  const auto& p = sim.particles();
  const std::size_t n = p.n_owned();
  if (n <= first_new) return;
  // one source into an empty simulation: a lattice or random block places no overlaps and an
  // import was checked on its own (io::check_imported), so the cell list is not built again
  const bool one_source = std::all_of(origin.begin(), origin.end(),
                                      [&](const GrainOrigin& o) { return o.source == origin.front().source; });
  if (first_new == 0 && one_source) return;
  auto source_of = [&](std::size_t slot) { return slot < first_new ? -1 : origin[slot - first_new].source; };
  struct Overlap {
    std::size_t a, b;
    real_t delta, ratio;
  };
  std::vector<Overlap> ov;
  neighbor::CellList cells;
  neighbor::PairList pairs;
  cells.build(p, sim.config().domain, 0, pairs);
  const std::vector<real_t> source_tol = tolerances(c);
  auto tolerance_of = [&](int source) { return source < 0 ? 1e-6 : source_tol[static_cast<std::size_t>(source)]; };
  for (std::size_t r = 0; r < pairs.size(); ++r) {
    const auto i = static_cast<std::size_t>(pairs.i[r]), j = static_cast<std::size_t>(pairs.j[r]);
    if (i < first_new && j < first_new) continue;  // both settled already: not an initial overlap
    // two primaries of one granule: the builder relaxed their overlaps (below its overlap_bound on average)
    if (source_of(i) >= 0 && source_of(i) == source_of(j) &&
        c.sources[static_cast<std::size_t>(source_of(i))].kind == SourceKind::granule)
      continue;
    const real_t dist = norm(sim.config().domain.separation(p.x[i], p.x[j]));
    const real_t delta = p.radius[i] + p.radius[j] - dist;
    const real_t rmin = std::min(p.radius[i], p.radius[j]);
    const real_t tol = std::max(tolerance_of(source_of(i)), tolerance_of(source_of(j)));
    if (delta > tol * rmin) ov.push_back({std::min(i, j), std::max(i, j), delta, delta / rmin});
  }
  if (ov.empty()) return;
  std::sort(ov.begin(), ov.end(), [&](const Overlap& a, const Overlap& b) {
    if (a.ratio != b.ratio) return a.ratio > b.ratio;
    return p.id[a.a] != p.id[b.a] ? p.id[a.a] < p.id[b.a] : p.id[a.b] < p.id[b.b];
  });
  std::string rep =
      fmt::format("{}: {} overlapping pair{} of grains {}{}:\n", c.path, ov.size(), ov.size() == 1 ? "" : "s",
                  stage.empty() ? "at the start" : fmt::format("inserted by stage '{}'", stage),
                  ov.size() > kShow ? fmt::format(", the {} largest", kShow) : "");
  for (std::size_t k = 0; k < std::min(kShow, ov.size()); ++k)
    rep += fmt::format("  {}\n    and {}: overlap {:.4g} m = {:.3g}% of the smaller radius\n",
                       describe(c, sim, ov[k].a, first_new, origin), describe(c, sim, ov[k].b, first_new, origin),
                       ov[k].delta, 100 * ov[k].ratio);
  if (ov.size() > kShow) rep += fmt::format("  ... and {} more\n", ov.size() - kShow);
  rep +=
      "a pair counts when the overlap exceeds overlap_tolerance (of a file or dump source; 1e-6 otherwise) of the "
      "smaller radius. Move the sources apart, insert the later one in a later stage with a random region, or raise "
      "overlap_tolerance of the file that is meant to overlap";
  throw InputError(rep);
}

void check_source_bounded(const ParticleSourceSpec& s, double mean_grain_volume) {
  if (s.kind != SourceKind::random) return;
  const double v = mean_grain_volume;
  const double n = s.count > 0 ? static_cast<double>(s.count) : s.volume / v;
  const double want = s.count > 0 ? n * v : s.volume;
  if (!(n <= max_source_grains))
    throw InputError(fmt::format("{}: {} asks for {:.4g} grains ({}), more than {:g}; expected a smaller request",
                                 s.where, s.count > 0 ? "count" : "volume", n,
                                 s.count > 0
                                     ? fmt::format("count = {}", s.count)
                                     : fmt::format("volume {:.4g} m^3 / mean grain volume {:.4g} m^3", s.volume, v),
                                 max_source_grains));
  if (s.pour) return;  // a pour is placed in batches that settle out of its region: no region bound
  const double region = (s.hi.x - s.lo.x) * (s.hi.y - s.lo.y) * (s.hi.z - s.lo.z);
  if (want > max_random_fraction * region)
    throw InputError(fmt::format(
        "{}: the request cannot fit: {:.4g} m^3 of grains ({:.4g} grains of mean volume {:.4g} m^3) in a region of "
        "{:.4g} m^3 is a solid fraction of {:.3g}, and random insertion saturates near 0.38 (at most {:.4g} m^3 here, "
        "at {:g}). Enlarge the region, lower count/volume/mass, or insert in several stages",
        s.where, want, n, v, region, want / region, max_random_fraction * region, max_random_fraction));
}

}  // namespace granum::app
