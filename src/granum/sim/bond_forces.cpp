// Parallel bonds in the simulation: creation from a cell list, slot resolution after a rebuild,
// and the loop over bond rows (one row per bond, force computed once, gathered per grain in
// partner-id order by gather(), as the contact rows are; ARCHITECTURE.md). The bond rows do not
// come from the Verlet list: a bonded pair farther apart than the skin still interacts.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "granum/sim/simulation.hpp"

namespace granum::sim {

namespace bb = contact::bond;

std::int64_t Simulation::create_bonds(const BondParams& params, real_t gap_tolerance) {
  validate(params);
  if (!(gap_tolerance >= 0) || !std::isfinite(gap_tolerance))
    throw std::invalid_argument("bond gap_tolerance = " + std::to_string(gap_tolerance) +
                                ": expected a finite value >= 0 [m]");
  if (decomposed()) return create_bonds_on_ranks(params, gap_tolerance);
  if (!prepared_) prepare();
  // Candidates within R_i + R_j + range, from a cell list of its own (the contact one keeps its
  // skin and its rows).
  const real_t range = std::max(gap_tolerance, real_t{1e-12} * std::max(r_min_, real_t{1e-30}));
  neighbor::CellList cl;
  cl.set_parallel_min(cfg_.parallel_min);
  cl.set_team(team_.get());
  neighbor::PairList cand;
  cl.build(p_, cfg_.domain, range, cand);

  std::vector<std::pair<ident_t, ident_t>> have;
  have.reserve(bonds_.size());
  for (std::size_t r = 0; r < bonds_.size(); ++r) have.emplace_back(bonds_.id_i[r], bonds_.id_j[r]);
  std::sort(have.begin(), have.end());

  std::vector<std::pair<ident_t, ident_t>> add;
  for (std::size_t c = 0; c < cand.size(); ++c) {
    const auto i = static_cast<std::size_t>(cand.i[c]), j = static_cast<std::size_t>(cand.j[c]);
    const real_t dist = norm(cfg_.domain.separation(p_.x[j], p_.x[i]));
    if (dist - p_.radius[i] - p_.radius[j] > gap_tolerance || dist == 0) continue;
    std::pair<ident_t, ident_t> key{std::min(p_.id[i], p_.id[j]), std::max(p_.id[i], p_.id[j])};
    if (std::binary_search(have.begin(), have.end(), key)) continue;
    add.push_back(key);
  }
  std::sort(add.begin(), add.end());
  add.erase(std::unique(add.begin(), add.end()), add.end());
  for (const auto& [a, b] : add) {
    const real_t ra = p_.radius[static_cast<std::size_t>(p_.slot_of(a))];
    const real_t rb = p_.radius[static_cast<std::size_t>(p_.slot_of(b))];
    bonds_.push_back(a, b, params.kn, params.ks, params.lambda * std::min(ra, rb),
                     draw_strength(params.tensile, params.seed, kTensileStream, a, b),
                     draw_strength(params.shear, params.seed, kShearStream, a, b), params.criterion);
  }
  // One table in key order, however many creations: sums over bonds in table order are then the
  // same on any rank count (a decomposed run keeps its rows so).
  std::vector<std::uint8_t> no_flags;
  sort_by_key(bonds_, no_flags);
  ++revision_;
  resolve_bonds();
  return static_cast<std::int64_t>(add.size());
}

void Simulation::restore_bonds(BondTable t) {
  ++revision_;
  bonds_ = std::move(t);
  need_rebuild_ = true;
}

void Simulation::set_external_force(ident_t id, const Vec3& f) {
  ++revision_;
  auto it = std::lower_bound(ext_by_id_.begin(), ext_by_id_.end(), id,
                             [](const std::pair<ident_t, Vec3>& e, ident_t v) { return e.first < v; });
  const bool zero = f == Vec3{};
  if (it != ext_by_id_.end() && it->first == id) {
    if (zero)
      ext_by_id_.erase(it);
    else
      it->second = f;
  } else if (!zero) {
    ext_by_id_.insert(it, {id, f});
  }
  resolve_bonds();
}

// Slots from ids after any reorder (called at the end of rebuild() and after a creation). A bond
// whose grain is gone is marked broken with mode `removed` (mark_removed; the replica leaves that
// to the run's next rebuild, as the run itself does, and only leaves such a row out of the gather).
void Simulation::resolve_bonds(bool mark_removed) {
  const std::size_t n = p_.n_owned(), n_all = p_.size();  // a bond's partner may be a ghost
  ext_.clear();
  if (!ext_by_id_.empty()) {
    ext_.assign(n, {});
    for (const auto& [id, f] : ext_by_id_) {
      const index_t s = p_.slot_of(id);
      if (s >= 0 && static_cast<std::size_t>(s) < n) ext_[static_cast<std::size_t>(s)] = f;
    }
  }
  const std::size_t m = bonds_.size();
  bonds_.start.clear();
  bonds_.refs.clear();
  bonds_.f.resize(m);
  bonds_.t_i.resize(m);
  bonds_.t_j.resize(m);
  if (m == 0) return;
  bonds_.start.assign(n_all + 1, 0);
  for (std::size_t r = 0; r < m; ++r) {
    const index_t i = any_slot_of(bonds_.id_i[r]), j = any_slot_of(bonds_.id_j[r]);
    const bool here = i >= 0 && j >= 0;
    bonds_.i[r] = here ? i : -1;
    bonds_.j[r] = here ? j : -1;
    if (!here && bonds_.intact[r] && !mark_removed) continue;
    if (!here && bonds_.intact[r]) {
      bonds_.intact[r] = 0;
      bonds_.mode[r] = static_cast<std::uint8_t>(bb::BreakMode::removed);
      bonds_.break_step[r] = step_;
      bonds_.f[r] = bonds_.t_i[r] = bonds_.t_j[r] = {};
    }
    if (!bonds_.intact[r]) continue;
    ++bonds_.start[static_cast<std::size_t>(i) + 1];
    ++bonds_.start[static_cast<std::size_t>(j) + 1];
  }
  for (std::size_t k = 0; k < n_all; ++k) bonds_.start[k + 1] += bonds_.start[k];
  bonds_.refs.resize(static_cast<std::size_t>(bonds_.start[n_all]));
  std::vector<std::int64_t> fill(bonds_.start.begin(), bonds_.start.end() - 1);
  for (std::size_t r = 0; r < m; ++r) {
    if (!bonds_.intact[r] || bonds_.i[r] < 0) continue;
    bonds_.refs[static_cast<std::size_t>(fill[static_cast<std::size_t>(bonds_.i[r])]++)] =
        static_cast<std::int64_t>(r << 1);
    bonds_.refs[static_cast<std::size_t>(fill[static_cast<std::size_t>(bonds_.j[r])]++)] =
        static_cast<std::int64_t>((r << 1) | 1);
  }
  auto partner = [&](std::int64_t ref) {
    const auto r = static_cast<std::size_t>(ref >> 1);
    return (ref & 1) ? bonds_.id_i[r] : bonds_.id_j[r];
  };
  for (std::size_t k = 0; k < n_all; ++k)
    std::sort(bonds_.refs.begin() + bonds_.start[k], bonds_.refs.begin() + bonds_.start[k + 1],
              [&](std::int64_t a, std::int64_t b) { return partner(a) < partner(b); });
}

void Simulation::bond_forces(bool increment) {
  const std::size_t m = bonds_.size();
  if (m == 0) return;
  const real_t dt = increment ? cfg_.dt : 0;
  const Domain dom = cfg_.domain;
  const std::int64_t step_no = step_ + 1;  // the step this evaluation completes
  // the longest intact bond, which a decomposed run's halo must span (sim/decomposition.cpp)
  bond_reach_ = team_->reduce<real_t>(
      m, loop_min(), real_t{0},
      [&](std::size_t lo, std::size_t hi) {
        real_t reach = 0;
        for (std::size_t r = lo; r < hi; ++r) {
          if (!bonds_.intact[r]) continue;
          const auto i = static_cast<std::size_t>(bonds_.i[r]), j = static_cast<std::size_t>(bonds_.j[r]);
          const Vec3 d = dom.separation(p_.x[j], p_.x[i]);  // x_i - x_j
          const real_t dist = norm(d);
          reach = std::max(reach, dist);
          if (dist == 0) continue;  // coincident centres: no normal; keep the loads as they are
          const bb::BondKinematics k =
              bb::bond_kinematics(d, dist, p_.radius[i], p_.radius[j], p_.v[i], p_.v[j], p_.omega[i], p_.omega[j], dt);
          const bb::Section sec = bb::section_of(bonds_.rb[r]);
          bb::BondLoad& ld = bonds_.load[r];
          bb::update(ld, k, sec, bonds_.kn[r], bonds_.ks[r], dt);
          if (increment) {
            const bb::BreakMode mode = bb::breakage(bb::stress(ld, sec), bonds_.sigma_c[r], bonds_.tau_c[r],
                                                    static_cast<bb::Criterion>(bonds_.criterion[r]));
            if (mode != bb::BreakMode::none) {
              // Gone for good (P&C): from this step on the pair interacts by contact only. The loads at
              // the break stay in the row for output.
              bonds_.intact[r] = 0;
              bonds_.mode[r] = static_cast<std::uint8_t>(mode);
              bonds_.break_step[r] = step_no;
              bonds_.f[r] = bonds_.t_i[r] = bonds_.t_j[r] = {};
              continue;
            }
          }
          const bb::BondForce bf = bb::forces(ld, k);
          bonds_.f[r] = bf.f;
          bonds_.t_i[r] = bf.t_i;
          bonds_.t_j[r] = bf.t_j;
        }
        return reach;
      },
      [](real_t a, real_t b) { return a < b ? b : a; });
}

// A bond row this rank reports (counts, energy, outputs): every row of a serial run; in a
// decomposed one the rows whose first grain it owns, and those it kept when that grain was removed
// here, so that each bond is reported by one rank.
bool Simulation::reports_bond(std::size_t r) const {
  if (!decomposed()) return true;
  return (r < bond_orphan_.size() && bond_orphan_[r]) || p_.slot_of(bonds_.id_i[r]) >= 0;
}

BondCounts Simulation::bond_counts() const {
  BondCounts c;
  for (std::size_t r = 0; r < bonds_.size(); ++r) {
    if (!reports_bond(r)) continue;
    if (bonds_.intact[r]) {
      ++c.intact;
      continue;
    }
    switch (static_cast<bb::BreakMode>(bonds_.mode[r])) {
      case bb::BreakMode::tension:
        ++c.tension;
        break;
      case bb::BreakMode::shear:
        ++c.shear;
        break;
      default:
        ++c.removed;
        break;
    }
  }
  if (decomposed()) {
    const std::vector<std::int64_t> all =
        comm_->sum(std::vector<std::int64_t>{c.intact, c.tension, c.shear, c.removed});
    c = {all[0], all[1], all[2], all[3]};
  }
  return c;
}

// Summed in key order (the table's, sim/bond_table.hpp); over all ranks, the rows of every rank
// gathered and summed in that order.
real_t Simulation::bond_energy() const {
  auto energy = [&](std::size_t r) {
    return bb::elastic_energy(bonds_.load[r], bb::section_of(bonds_.rb[r]), bonds_.kn[r], bonds_.ks[r]);
  };
  real_t e = 0;
  if (!decomposed()) {
    for (std::size_t r = 0; r < bonds_.size(); ++r)
      if (bonds_.intact[r]) e += energy(r);
    return e;
  }
  struct Row {
    ident_t a, b;
    real_t e;
  };
  parallel::Bytes mine;
  parallel::Writer w(mine);
  for (std::size_t r = 0; r < bonds_.size(); ++r)
    if (bonds_.intact[r] && reports_bond(r)) w.put(Row{bonds_.id_i[r], bonds_.id_j[r], energy(r)});
  std::vector<Row> rows;
  for (const parallel::Bytes& m : comm_->allgather(mine)) {
    parallel::Reader rd(m);
    while (!rd.done()) rows.push_back(rd.get<Row>());
  }
  std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  for (const Row& row : rows) e += row.e;
  return e;
}

}  // namespace granum::sim
