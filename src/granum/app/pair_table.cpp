#include "granum/app/pair_table.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/particle_insertion.hpp"

namespace granum::app {

namespace {

// The mean radius of each material's grains: those in the simulation, else the sources' nominal
// size (lattice radius, the middle of a random range, a distribution's volume-equivalent mean).
std::vector<real_t> mean_radii(const CaseConfig& c, const sim::Simulation& sim) {
  const std::size_t n = c.materials.size();
  std::vector<real_t> sum(n, 0), cnt(n, 0);
  const auto& ps = sim.particles();
  for (std::size_t k = 0; k < ps.n_owned(); ++k) {
    const auto m = static_cast<std::size_t>(ps.material[k]);
    if (m < n) {
      sum[m] += ps.radius[k];
      cnt[m] += 1;
    }
  }
  std::vector<real_t> out(n, 0);
  for (std::size_t m = 0; m < n; ++m) {
    if (cnt[m] > 0) {
      out[m] = sum[m] / cnt[m];
      continue;
    }
    for (const auto& s : c.sources) {
      if (s.material != c.materials[m].m.name) continue;
      if (s.kind == SourceKind::lattice) out[m] = s.r_min;
      if (s.kind == SourceKind::granule)  // equal primaries: D ((1 - phi) / N)^(1/3) / 2
        out[m] = s.granule.count > 0 && s.dist.kind.empty()
                     ? 0.5 * s.granule.diameter * std::cbrt((1 - s.granule.porosity) / s.granule.count)
                     : (!s.dist.kind.empty() ? 0.5 * std::cbrt(make_distribution(s.dist).mean_d3()) : 0);
      if (s.kind == SourceKind::random)
        out[m] =
            !s.dist.kind.empty() ? 0.5 * std::cbrt(make_distribution(s.dist).mean_d3()) : 0.5 * (s.r_min + s.r_max);
      if (out[m] > 0) break;
    }
  }
  return out;
}

bool has_override(const sim::Simulation& sim, const std::string& a, const std::string& b) {
  for (const auto& o : sim.materials().overrides())
    if ((o.a == a && o.b == b) || (o.a == b && o.b == a)) return true;
  return false;
}

}  // namespace

std::vector<PairRow> pair_table(const CaseConfig& c, const sim::Simulation& sim) {
  const auto& mats = sim.materials();
  const std::vector<real_t> radius = mean_radii(c, sim);
  auto mass = [&](int m) {
    const real_t r = radius[static_cast<std::size_t>(m)];
    return mats[m].density * (4.0 / 3.0) * pi * r * r * r;
  };
  std::vector<PairRow> rows;
  for (int i = 0; i < mats.size(); ++i) {
    if (mats[i].rigid) continue;
    for (int j = i; j < mats.size(); ++j) {
      if (mats[j].rigid) continue;
      PairRow r;
      r.a = mats[i].name;
      r.b = mats[j].name;
      r.p = mats.mix(i, j);
      r.overridden = has_override(sim, r.a, r.b);
      const real_t ri = radius[static_cast<std::size_t>(i)], rj = radius[static_cast<std::size_t>(j)];
      if (ri > 0 && rj > 0) {
        r.r_eff = ri * rj / (ri + rj);
        r.m_eff = mass(i) * mass(j) / (mass(i) + mass(j));
      }
      rows.push_back(r);
    }
  }
  for (const auto& w : c.walls) {
    const int wm = mats.index_of(w.material);
    if (wm < 0) continue;
    for (int i = 0; i < mats.size(); ++i) {
      if (mats[i].rigid) continue;
      PairRow r;
      r.a = mats[i].name;
      r.b = mats[wm].name;
      r.wall = w.name;
      r.p = mats.mix(i, wm);
      r.overridden = has_override(sim, r.a, r.b);
      r.r_eff = radius[static_cast<std::size_t>(i)];
      r.m_eff = r.r_eff > 0 ? mass(i) : 0;
      rows.push_back(r);
    }
  }
  return rows;
}

std::vector<std::string> pair_table_text(const std::vector<PairRow>& rows) {
  std::vector<std::string> out;
  out.push_back(fmt::format("{:<28} {:>10} {:>10} {:>6} {:>6} {:>7} {:>10} {:>10}", "pair (grain-grain, grain-wall)",
                            "E* [Pa]", "G* [Pa]", "e [-]", "mu [-]", "mu_r[-]", "r* [m]", "m* [kg]"));
  for (const auto& r : rows) {
    std::string name = r.wall.empty() ? r.a + "-" + r.b : r.a + "-wall " + r.wall + " (" + r.b + ")";
    if (r.overridden) name += " *";
    std::string line = fmt::format("{:<28} {:>10.4g} {:>10.4g} {:>6.4g} {:>6.4g} {:>7.4g} {:>10.4g} {:>10.4g}", name,
                                   r.p.E_eff, r.p.G_eff, r.p.e_n, r.p.mu, r.p.mu_roll, r.r_eff, r.m_eff);
    if (r.p.k_n > 0) line += fmt::format("  k_n {:.4g} N/m", r.p.k_n);
    if (r.p.k_t > 0) line += fmt::format("  k_t {:.4g} N/m", r.p.k_t);
    out.push_back(line);
  }
  bool any = false;
  for (const auto& r : rows) any = any || r.overridden;
  if (any) out.push_back("(* a [[material_pair]] override applies)");
  return out;
}

void pair_table_json(JsonWriter& j, const std::vector<PairRow>& rows) {
  j.begin_array("pairs");
  for (const auto& r : rows) {
    j.begin_object().value("a", r.a).value("b", r.b);
    if (!r.wall.empty()) j.value("wall", r.wall);
    j.value("E_eff", r.p.E_eff).value("G_eff", r.p.G_eff).value("restitution", r.p.e_n).value("friction", r.p.mu);
    j.value("rolling_friction", r.p.mu_roll).value("r_eff", r.r_eff).value("m_eff", r.m_eff);
    if (r.p.k_n > 0) j.value("k_n", r.p.k_n);
    if (r.p.k_t > 0) j.value("k_t", r.p.k_t);
    j.value("override", r.overridden).end_object();
  }
  j.end_array();
}

}  // namespace granum::app
