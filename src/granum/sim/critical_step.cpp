// Critical time step of the current packing from the stiffness each grain feels: every touching
// contact and every intact parallel bond in parallel (PFC's time-step rule, Itasca Consulting
// Group, PFC manual, "Time step determination"; O'Sullivan & Bray (2004), "Selecting a suitable
// time step for discrete element simulations that use the central difference time integration
// scheme", Engineering Computations 21:278-303; docs/references.md).
//
//   k_tran,i = sum_contacts (S_n + S_t) + sum_bonds (kb_n + kb_s) A          [N/m]
//   k_rot,i  = sum_contacts S_t R_i^2 + sum_bonds (kb_s A R_i^2 + kb_n I)     [N m]
//   dt_crit  = min_i min( sqrt(m_i / k_tran,i), sqrt(I_i / k_rot,i) )         [s]
//
// with S_n the normal model's stiffness at the current overlap, S_t = max(S_n, k_t) an upper
// bound of any tangential model's initial stiffness (k_t of the pair, or S_n / kappa), A = pi Rb^2
// and I = pi Rb^4 / 4 the bond section (contact/bond/parallel_bond.hpp), I_i = 0.4 m_i R_i^2. A
// single mass on one spring is stable for dt < 2 sqrt(m/k); a grain held by n springs against
// moving neighbours is not, for dt near sqrt(m / k_tran), which is why the rule sums the springs
// and PFC multiplies the result by a safety factor of 0.8. The Rayleigh step, the rule for
// unbonded Hertzian packings, knows neither the bond stiffness nor how many springs hold a grain.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "granum/contact/bond/parallel_bond.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::sim {

CriticalStep Simulation::critical_step() {
  if (!prepared_) prepare();
  if (!forces_valid_) compute_forces();  // what the next step would do first: the run is unchanged
  // on several ranks, over every grain with its rows and bonds (collective)
  return decomposed() ? replica()->rows_critical_step() : rows_critical_step();
}

CriticalStep Simulation::rows_critical_step() const {
  if (!prepared_) return {std::numeric_limits<real_t>::infinity(), -1, 0, false, 0};
  const std::size_t n = p_.n_owned();
  // Each grain's springs summed by (kind, partner id): the same bits whatever the row order (a
  // replica's rows are in id order, the run's in cell order).
  struct Spring {
    std::size_t k;
    int kind;  // 0 contact, 1 wall, 2 bond
    ident_t partner;
    real_t kt, kr;
  };
  std::vector<Spring> sp;
  const int nm = materials_.size();
  auto tangential = [](real_t s_n, const state::PairParams& pp) {
    const real_t k_t = pp.k_t > 0 ? pp.k_t : (pp.kappa > 0 ? s_n / pp.kappa : s_n);
    return std::max(s_n, k_t);
  };
  contact::dispatch(cfg_.law, [&]<class Law>() {
    using Normal = typename Law::normal_model;
    const std::vector<index_t> row_i = pc_.first_grains();
    for (std::size_t r = 0; r < pc_.size(); ++r) {
      if (!pc_.touching[r] || !(pair_overlap(r, row_i[r]) > 0)) continue;
      const auto i = static_cast<std::size_t>(row_i[r]), j = static_cast<std::size_t>(pc_.j[r]);
      const Vec3 d = cfg_.domain.separation(p_.x[j], p_.x[i]);
      const real_t dist = norm(d);
      if (dist == 0) continue;
      const contact::ContactGeometry g =
          contact::pair_geometry(d, dist, p_.radius[i], p_.radius[j], p_.mass[i], p_.mass[j], p_.inv_inertia[i],
                                 p_.inv_inertia[j], p_.v[i], p_.v[j], p_.omega[i], p_.omega[j]);
      const auto& pp = pairs_[static_cast<std::size_t>(p_.material[i] * nm + p_.material[j])];
      const real_t s_n = Normal::evaluate(g, pp).s_n, s_t = tangential(s_n, pp);
      for (auto [k, o] : {std::pair{i, j}, std::pair{j, i}})
        if (k < n) sp.push_back({k, 0, p_.id[o], s_n + s_t, s_t * p_.radius[k] * p_.radius[k]});
    }
    for (std::size_t r = 0; r < wc_.size(); ++r) {
      if (!wc_.touching[r] || !(wc_.overlap[r] > 0)) continue;
      const auto k = static_cast<std::size_t>(wc_.p[r]);
      if (k >= n) continue;
      const auto& wall = walls_[static_cast<std::size_t>(wc_.w[r])];
      Vec3 nrm;
      const real_t gap = wall.gap(p_.x[k], p_.radius[k], nrm);
      if (gap >= 0 || norm2(nrm) == 0) continue;
      const contact::ContactGeometry g = contact::wall_geometry(nrm, -gap, p_.radius[k], p_.mass[k], p_.inv_inertia[k],
                                                                p_.v[k], p_.omega[k], wall.velocity);
      const auto& pp = wall_pairs_[static_cast<std::size_t>(wc_.w[r]) * static_cast<std::size_t>(nm) +
                                   static_cast<std::size_t>(p_.material[k])];
      const real_t s_n = Normal::evaluate(g, pp).s_n, s_t = tangential(s_n, pp);
      sp.push_back({k, 1, static_cast<ident_t>(wc_.w[r]), s_n + s_t, s_t * p_.radius[k] * p_.radius[k]});
    }
    return 0;
  });
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!bonds_.intact[b] || bonds_.i[b] < 0 || bonds_.j[b] < 0) continue;
    const contact::bond::Section s = contact::bond::section_of(bonds_.rb[b]);
    for (auto [slot, other] : {std::pair{bonds_.i[b], bonds_.id_j[b]}, std::pair{bonds_.j[b], bonds_.id_i[b]}}) {
      const auto k = static_cast<std::size_t>(slot);
      if (k >= n) continue;
      sp.push_back({k, 2, other, (bonds_.kn[b] + bonds_.ks[b]) * s.area,
                    bonds_.ks[b] * s.area * p_.radius[k] * p_.radius[k] + bonds_.kn[b] * s.i});
    }
  }
  std::sort(sp.begin(), sp.end(), [](const Spring& a, const Spring& b) {
    return a.k != b.k ? a.k < b.k : a.kind != b.kind ? a.kind < b.kind : a.partner < b.partner;
  });
  constexpr real_t none = std::numeric_limits<real_t>::infinity();
  CriticalStep out;
  out.dt = none;
  for (std::size_t a = 0; a < sp.size();) {
    const std::size_t k = sp[a].k;
    real_t kt = 0, kr = 0;
    int springs = 0;
    for (; a < sp.size() && sp[a].k == k; ++a, ++springs) {
      kt += sp[a].kt;
      kr += sp[a].kr;
    }
    if (!(p_.inv_mass[k] > 0)) continue;
    const real_t t_tran = kt > 0 ? std::sqrt(1 / (p_.inv_mass[k] * kt)) : none;
    const real_t t_rot = kr > 0 && p_.inv_inertia[k] > 0 ? std::sqrt(1 / (p_.inv_inertia[k] * kr)) : none;
    const real_t t = std::min(t_tran, t_rot);
    if (t < out.dt || (t == out.dt && p_.id[k] < out.id)) {
      out.dt = t;
      out.id = p_.id[k];
      out.springs = springs;
      out.rotational = t_rot < t_tran;
    }
  }
  const auto total = static_cast<std::int64_t>(sp.size());
  const auto grains = static_cast<std::int64_t>(n);
  out.mean_springs = grains ? static_cast<real_t>(total) / static_cast<real_t>(grains) : 0;
  return out;
}

}  // namespace granum::sim
