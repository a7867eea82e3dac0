// The replica of a decomposed run (Simulation::replica): one serial Simulation with every rank's
// grains in id order, the touching contact and wall rows with their forces and histories, the
// bonds, the walls, the clock and the diagnostics, so that outputs, checkpoints and measurements
// written for one process read it unchanged (docs/parallel.md). Rows are taken from the rank that
// reports them (the owner of the row's first grain), so each appears once.
#include <algorithm>
#include <stdexcept>

#include "granum/sim/simulation.hpp"

namespace granum::sim {

std::unique_ptr<Simulation> Simulation::replica() const {
  auto r = std::make_unique<Simulation>(materials_, cfg_);
  r->walls_ = walls_;
  r->time_ = time_;
  r->step_ = step_;
  r->ext_by_id_ = ext_by_id_;
  r->times_ = times_;
  r->diag_ = diag_;
  r->bond_reach_ = bond_reach_;

  // This rank's grains, touching rows of its owned first grains, its wall rows and reported bonds.
  const std::size_t n = p_.n_owned();
  parallel::Bytes mine;
  parallel::Writer w(mine);
  w.put(static_cast<std::uint64_t>(n));
  for (std::size_t k = 0; k < n; ++k) w.put(p_.record(k));
  std::vector<HeldPair> pairs;
  for (std::size_t k = 0; k < n && k + 1 < pc_.first.size(); ++k)
    for (auto q = static_cast<std::size_t>(pc_.first[k]); q < static_cast<std::size_t>(pc_.first[k + 1]); ++q)
      if (pc_.touching[q])
        pairs.push_back({p_.id[k], p_.id[static_cast<std::size_t>(pc_.j[q])], pc_.f[q], pc_.t_j[q], pc_.hist.get(q)});
  pairs.insert(pairs.end(), held_pairs_.begin(), held_pairs_.end());  // rows held while cleared
  w.put(static_cast<std::uint64_t>(pairs.size()));
  for (const auto& x : pairs) w.put(x);
  std::vector<HeldWall> walls(held_walls_);
  for (std::size_t q = 0; q < wc_.size(); ++q)
    if (wc_.touching[q])
      walls.push_back({wc_.id[q], wc_.w[q], wc_.f[q], wc_.t[q], wc_.x_c[q], wc_.overlap[q], wc_.hist.get(q)});
  w.put(static_cast<std::uint64_t>(walls.size()));
  for (const auto& x : walls) w.put(x);
  // Histories waiting by id without rows (after set_comm or a restore): those of owned first
  // grains, for the replica's checkpoint.
  std::vector<SavedPairHistory> held;
  std::vector<SavedWallHistory> held_walls;
  if (decomposed() && pending_ && held_pairs_.empty() && held_walls_.empty()) {
    for (const auto& h : pending_pairs_)
      if (p_.slot_of(h.a) >= 0) held.push_back(h);
    for (const auto& h : pending_walls_)
      if (p_.slot_of(h.a) >= 0) held_walls.push_back(h);
  }
  w.put(static_cast<std::uint64_t>(held.size()));
  for (const auto& h : held) w.put(h);
  w.put(static_cast<std::uint64_t>(held_walls.size()));
  for (const auto& h : held_walls) w.put(h);
  std::vector<BondRecord> bonds;
  for (std::size_t q = 0; q < bonds_.size(); ++q)
    if (reports_bond(q)) bonds.push_back(record(bonds_, q));
  w.put(static_cast<std::uint64_t>(bonds.size()));
  for (const auto& b : bonds) w.put(b);

  std::vector<state::GrainRecord> grains;
  std::vector<HeldPair> all_pairs;
  std::vector<HeldWall> all_walls;
  std::vector<BondRecord> all_bonds;
  std::vector<SavedPairHistory> all_held;
  std::vector<SavedWallHistory> all_held_walls;
  const std::vector<parallel::Bytes> from =
      decomposed() ? comm_->allgather(mine) : std::vector<parallel::Bytes>{std::move(mine)};
  for (const parallel::Bytes& m : from) {
    parallel::Reader rd(m);
    for (auto c = rd.get<std::uint64_t>(); c > 0; --c) grains.push_back(rd.get<state::GrainRecord>());
    for (auto c = rd.get<std::uint64_t>(); c > 0; --c) all_pairs.push_back(rd.get<HeldPair>());
    for (auto c = rd.get<std::uint64_t>(); c > 0; --c) all_walls.push_back(rd.get<HeldWall>());
    for (auto c = rd.get<std::uint64_t>(); c > 0; --c) all_held.push_back(rd.get<SavedPairHistory>());
    for (auto c = rd.get<std::uint64_t>(); c > 0; --c) all_held_walls.push_back(rd.get<SavedWallHistory>());
    for (auto c = rd.get<std::uint64_t>(); c > 0; --c) all_bonds.push_back(rd.get<BondRecord>());
  }
  if (decomposed()) r->diag_.max_overlap_ratio = comm_->max(diag_.max_overlap_ratio);

  // Grains in id order: slot k holds the k-th id.
  std::sort(grains.begin(), grains.end(),
            [](const state::GrainRecord& a, const state::GrainRecord& b) { return a.id < b.id; });
  r->p_.add_records(grains);
  r->p_.set_next_id(p_.next_id());
  const std::size_t m = grains.size();
  auto slot = [&](ident_t id) {
    const index_t s = r->p_.slot_of(id);
    if (s < 0) throw std::logic_error("Simulation::replica: a row names a grain no rank owns");
    return s;
  };

  // Pair rows by (id_i, id_j), grouped by first slot; the gather lists as rebuild() makes them.
  std::sort(all_pairs.begin(), all_pairs.end(),
            [](const HeldPair& a, const HeldPair& b) { return a.a != b.a ? a.a < b.a : a.b < b.b; });
  PairContacts& pc = r->pc_;
  pc.resize(all_pairs.size());
  pc.first.assign(m + 1, 0);
  for (std::size_t q = 0; q < all_pairs.size(); ++q) {
    const auto& x = all_pairs[q];
    ++pc.first[static_cast<std::size_t>(slot(x.a)) + 1];
    pc.j[q] = slot(x.b);
    pc.f[q] = x.f;
    pc.t_j[q] = x.t_j;
    pc.hist.set(q, x.h);
    pc.touching[q] = 1;
  }
  for (std::size_t k = 0; k < m; ++k) pc.first[k + 1] += pc.first[k];
  pc.start.assign(m + 1, 0);
  for (std::size_t q = 0; q < pc.size(); ++q) ++pc.start[static_cast<std::size_t>(pc.j[q]) + 1];
  for (std::size_t k = 0; k < m; ++k) pc.start[k + 1] += pc.start[k];
  pc.refs.resize(pc.size());
  {
    std::vector<std::int32_t> fill(pc.start.begin(), pc.start.end() - 1);
    for (std::size_t q = 0; q < pc.size(); ++q)  // rows in order of their first grain's id
      pc.refs[static_cast<std::size_t>(fill[static_cast<std::size_t>(pc.j[q])]++)] = static_cast<std::int32_t>(q);
  }

  // Wall rows by (id, wall), per grain; the (wall, id) order of the totals.
  std::sort(all_walls.begin(), all_walls.end(),
            [](const HeldWall& a, const HeldWall& b) { return a.a != b.a ? a.a < b.a : a.w < b.w; });
  WallContacts& wc = r->wc_;
  wc.resize(all_walls.size());
  wc.start.assign(m + 1, 0);
  for (std::size_t q = 0; q < all_walls.size(); ++q) {
    const auto& x = all_walls[q];
    wc.p[q] = slot(x.a);
    ++wc.start[static_cast<std::size_t>(wc.p[q]) + 1];
    wc.w[q] = x.w;
    wc.id[q] = x.a;
    wc.f[q] = x.f;
    wc.t[q] = x.t;
    wc.x_c[q] = x.x_c;
    wc.overlap[q] = x.overlap;
    wc.hist.set(q, x.h);
    wc.touching[q] = 1;
  }
  for (std::size_t k = 0; k < m; ++k) wc.start[k + 1] += wc.start[k];
  wc.by_wall_id.resize(wc.size());
  for (std::size_t q = 0; q < wc.size(); ++q) wc.by_wall_id[q] = static_cast<std::int32_t>(q);
  std::sort(wc.by_wall_id.begin(), wc.by_wall_id.end(), [&](std::int32_t a, std::int32_t b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return wc.w[ua] != wc.w[ub] ? wc.w[ua] < wc.w[ub] : wc.id[ua] < wc.id[ub];
  });

  // Bonds in key order, slots resolved in the replica.
  for (const BondRecord& b : all_bonds) push_record(r->bonds_, b);
  std::vector<std::uint8_t> none;
  sort_by_key(r->bonds_, none);

  r->prepare(this);
  r->skin_ = skin_;
  r->r_min_ = r_min_;
  r->r_max_ = r_max_;
  r->resolve_bonds(false);  // a bond of a grain removed since the run's last rebuild stays as it is there
  r->split_shares();
  r->forces_valid_ = true;
  // Stepping the replica would start with a rebuild that carries these histories by id.
  r->pending_pairs_ = r->saved_pair_history();
  r->pending_walls_ = r->saved_wall_history();
  r->pending_ = true;
  if (!all_held.empty() || !all_held_walls.empty()) {  // with the held histories, in key order
    r->pending_pairs_.insert(r->pending_pairs_.end(), all_held.begin(), all_held.end());
    std::sort(r->pending_pairs_.begin(), r->pending_pairs_.end(),
              [](const auto& a, const auto& b) { return a.a != b.a ? a.a < b.a : a.b < b.b; });
    r->pending_walls_.insert(r->pending_walls_.end(), all_held_walls.begin(), all_held_walls.end());
    std::sort(r->pending_walls_.begin(), r->pending_walls_.end(),
              [](const auto& a, const auto& b) { return a.w != b.w ? a.w < b.w : a.a < b.a; });
  }
  r->need_rebuild_ = true;
  return r;
}

}  // namespace granum::sim
