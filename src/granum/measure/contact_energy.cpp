// Elastic energy stored in the contacts (contact_energy.hpp).
#include "granum/measure/contact_energy.hpp"

#include <algorithm>
#include <tuple>
#include <vector>

#include "granum/contact/energy.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::measure {

namespace {

// Normal and tangential energy of one touching row, for the configured sub-models.
std::pair<double, double> row_energy(const contact::ContactLawConfig& law, const contact::ContactGeometry& g,
                                     const state::PairParams& p, const contact::ContactHistory& h) {
  const contact::NormalResult nr =
      law.normal == contact::NormalKind::hertz ? contact::Hertz::evaluate(g, p) : contact::LinearSpring::evaluate(g, p);
  const double u_n = law.normal == contact::NormalKind::hertz ? contact::hertz_normal_energy(p.E_eff, g.r_eff, g.delta)
                                                              : contact::linear_normal_energy(nr.s_n, g.delta);
  double u_t = 0;
  switch (law.tangential) {
    case contact::TangentialKind::linear:
      u_t = contact::spring_energy_from_displacement(contact::LinearTangential::stiffness(nr, g, p), h.xi);
      break;
    case contact::TangentialKind::mindlin:
      u_t = contact::spring_energy_from_displacement(contact::MindlinTangential::stiffness(nr, g, p), h.xi);
      break;
    case contact::TangentialKind::mindlin_rescale:
    case contact::TangentialKind::thornton_yin:
      // xi is the elastic force; the no-slip stiffness 8 G* a (thornton_yin's is lower near sliding)
      u_t = contact::spring_energy_from_force(8.0 * p.G_eff * nr.a, h.xi);
      break;
  }
  return {u_n, u_t};
}

}  // namespace

ContactEnergy contact_energy(const sim::Simulation& sim) {
  const auto& p = sim.particles();
  const auto& law = sim.config().law;
  const auto& pc = sim.pair_contacts();
  const auto& wc = sim.wall_contacts();
  // (key, key, normal, tangential), summed in key order
  std::vector<std::tuple<ident_t, ident_t, double, double>> rows;
  const std::vector<index_t> row_i = pc.first_grains();
  for (std::size_t r = 0; r < pc.size(); ++r) {
    if (!pc.touching[r]) continue;
    const auto i = static_cast<std::size_t>(row_i[r]), j = static_cast<std::size_t>(pc.j[r]);
    contact::ContactGeometry g;
    g.delta = sim.pair_overlap(r, row_i[r]);
    const auto rm = contact::effective_radius_mass(p.radius[i], p.radius[j], p.mass[i], p.mass[j]);
    g.r_eff = rm.r_eff;
    g.m_eff = rm.m_eff;
    g.r_min = std::min(p.radius[i], p.radius[j]);
    g.length = p.radius[i] + p.radius[j];
    const auto [u_n, u_t] = row_energy(law, g, sim.pair(p.material[i], p.material[j]), pc.hist.get(r));
    rows.emplace_back(p.id[i], p.id[j], u_n, u_t);
  }
  const std::size_t n_pairs = rows.size();
  for (std::size_t r = 0; r < wc.size(); ++r) {
    if (!wc.touching[r]) continue;
    const auto k = static_cast<std::size_t>(wc.p[r]);
    contact::ContactGeometry g;
    g.delta = wc.overlap[r];
    g.r_eff = p.radius[k];
    g.m_eff = p.mass[k];
    g.r_min = p.radius[k];
    g.length = p.radius[k];
    const auto [u_n, u_t] = row_energy(law, g, sim.wall_pair(wc.w[r], p.material[k]), wc.hist.get(r));
    rows.emplace_back(wc.id[r], static_cast<ident_t>(wc.w[r]), u_n, u_t);
  }
  std::sort(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(n_pairs));
  std::sort(rows.begin() + static_cast<std::ptrdiff_t>(n_pairs), rows.end());
  ContactEnergy e;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double u = std::get<2>(rows[r]) + std::get<3>(rows[r]);
    e.normal += std::get<2>(rows[r]);
    e.tangential += std::get<3>(rows[r]);
    (r < n_pairs ? e.pairs : e.walls) += u;
  }
  return e;
}

}  // namespace granum::measure
