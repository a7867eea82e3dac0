// A decomposed run in the simulation (docs/parallel.md): at a rebuild the rows' histories and the
// bonds go to their grains' new owners, the grains migrate and the halo is built anew; each step the
// ghosts' motion is refreshed, and the rebuild decision, the wall totals and the blow-up checks are
// taken over all ranks. Everything that decides a result is keyed by id, never by rank or slot,
// so the bits are those of the serial run.
//
// Rows by id between rebuilds: a contact row's history is kept by the rank that owns its first
// grain (its home); a straddling row also lives on the rank of the second grain, where it evolves
// with the same bits. At a rebuild the home sends the history to the first grain's new owner, and
// that one, once the halo is known, to the owner of the second grain when it is a ghost there.
// Bonds go the same way (the copy only while intact). A bond row whose first grain is removed stays
// with the rank that removed it, so that every bond is reported once.
#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "granum/parallel/halo.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::sim {

namespace {

// Per rank: the pair histories, wall histories and bond rows sent there.
struct Outbox {
  std::vector<Simulation::SavedPairHistory> pairs;
  std::vector<Simulation::SavedWallHistory> walls;
  std::vector<BondRecord> bonds;
};

template <class T>
void put_all(parallel::Writer& w, const std::vector<T>& v) {
  w.put(static_cast<std::uint64_t>(v.size()));
  for (const T& x : v) w.put(x);
}

template <class T>
void get_all(parallel::Reader& rd, std::vector<T>& into) {
  const auto n = rd.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) into.push_back(rd.get<T>());
}

// Sends every outbox to its rank and returns what every rank sent here, in rank order.
Outbox post(std::vector<Outbox>& out, parallel::Comm& comm) {
  std::vector<parallel::Bytes> msg(out.size());
  for (std::size_t r = 0; r < out.size(); ++r) {
    parallel::Writer w(msg[r]);
    put_all(w, out[r].pairs);
    put_all(w, out[r].walls);
    put_all(w, out[r].bonds);
  }
  const std::vector<parallel::Bytes> in = comm.exchange(std::move(msg));
  Outbox got;
  for (const parallel::Bytes& m : in) {
    parallel::Reader rd(m);
    get_all(rd, got.pairs);
    get_all(rd, got.walls);
    get_all(rd, got.bonds);
  }
  return got;
}
}  // namespace

void Simulation::set_comm(parallel::Comm* comm) {
  if (decomposed()) throw std::logic_error("Simulation::set_comm: the run is decomposed already");
  ++revision_;
  comm_ = comm;
  dec_ = {};
  dec_.ranks = comm ? comm->size() : 1;
  halo_ = {};
  slabs_cut_ = false;
  all_by_id_.clear();
  bond_orphan_.clear();
  prepared_ = false;
  need_rebuild_ = true;
  if (!decomposed()) return;
  hold_rows_by_id();
  // The longest bond while every grain is here: the first halo must reach its partner.
  bond_reach_ = 0;
  for (std::size_t r = 0; r < bonds_.size(); ++r) {
    const index_t i = p_.slot_of(bonds_.id_i[r]), j = p_.slot_of(bonds_.id_j[r]);
    if (bonds_.intact[r] && i >= 0 && j >= 0)
      bond_reach_ =
          std::max(bond_reach_,
                   norm(cfg_.domain.separation(p_.x[static_cast<std::size_t>(j)], p_.x[static_cast<std::size_t>(i)])));
  }
  // One block of the grains in id order; the first rebuild moves every grain to its slab's owner.
  const std::vector<index_t>& by = p_.by_id();
  const auto n = static_cast<std::int64_t>(by.size());
  const std::int64_t ranks = comm->size(), me = comm->rank();
  const auto lo = static_cast<std::size_t>(n * me / ranks), hi = static_cast<std::size_t>(n * (me + 1) / ranks);
  std::vector<index_t> keep(by.begin() + static_cast<std::ptrdiff_t>(lo), by.begin() + static_cast<std::ptrdiff_t>(hi));
  std::sort(keep.begin(), keep.end());
  const ident_t id_lo = lo < hi ? p_.id[static_cast<std::size_t>(by[lo])] : 0;
  const ident_t id_hi = lo < hi ? p_.id[static_cast<std::size_t>(by[hi - 1])] : -1;
  // Bond rows: those whose first grain stays here, and on rank 0 those whose first grain is gone.
  BondTable kept;
  for (std::size_t r = 0; r < bonds_.size(); ++r) {
    const ident_t a = bonds_.id_i[r];
    const bool gone = p_.slot_of(a) < 0;
    if ((gone && me == 0) || (!gone && a >= id_lo && a <= id_hi)) {
      push_record(kept, record(bonds_, r));
      bond_orphan_.push_back(gone ? 1 : 0);
    }
  }
  bonds_ = std::move(kept);
  p_.permute(keep);
  sort_all_by_id();
  // the bonds are resolved at the first rebuild, when their partners are here as ghosts
}

// The rows' histories by id key (the rows of owned first grains; the pending lists kept as they
// are when they wait already), and the rows cleared: the store is about to change under them.
void Simulation::hold_rows_by_id() {
  if (!pending_) {
    held_pairs_.clear();
    held_walls_.clear();
    for (std::size_t k = 0; k < p_.n_owned() && k + 1 < pc_.first.size(); ++k)
      for (auto r = static_cast<std::size_t>(pc_.first[k]); r < static_cast<std::size_t>(pc_.first[k + 1]); ++r)
        if (pc_.touching[r])
          held_pairs_.push_back(
              {p_.id[k], p_.id[static_cast<std::size_t>(pc_.j[r])], pc_.f[r], pc_.t_j[r], pc_.hist.get(r)});
    for (std::size_t r = 0; r < wc_.size(); ++r)
      if (wc_.touching[r])
        held_walls_.push_back({wc_.id[r], wc_.w[r], wc_.f[r], wc_.t[r], wc_.x_c[r], wc_.overlap[r], wc_.hist.get(r)});
    // in the order of saved_pair_history and saved_wall_history
    std::sort(held_pairs_.begin(), held_pairs_.end(),
              [](const HeldPair& x, const HeldPair& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
    std::sort(held_walls_.begin(), held_walls_.end(),
              [](const HeldWall& x, const HeldWall& y) { return x.w != y.w ? x.w < y.w : x.a < y.a; });
    pending_pairs_.clear();
    pending_walls_.clear();
    for (const HeldPair& x : held_pairs_) pending_pairs_.push_back({x.a, x.b, x.h});
    for (const HeldWall& x : held_walls_) pending_walls_.push_back({x.a, x.w, x.h});
    pending_ = true;
  }
  pc_.resize(0);
  pc_.first.assign(1, 0);
  pc_.start.assign(1, 0);
  pc_.refs.clear();
  wc_.resize(0);
  wc_.start.assign(1, 0);
  wc_.by_wall_id.clear();
  bonds_.start.clear();
  bonds_.refs.clear();
  need_rebuild_ = true;
}

void Simulation::remove_owned(const std::vector<ident_t>& ids, const std::vector<index_t>& slots) {
  hold_rows_by_id();
  std::vector<ident_t> gone(ids);
  std::sort(gone.begin(), gone.end());
  auto is_gone = [&](ident_t id) { return std::binary_search(gone.begin(), gone.end(), id); };
  // A removed grain's rows end with it (as separated pairs serially).
  std::erase_if(pending_pairs_, [&](const SavedPairHistory& h) { return is_gone(h.a) || is_gone(h.b); });
  std::erase_if(pending_walls_, [&](const SavedWallHistory& h) { return is_gone(h.a); });
  std::erase_if(held_pairs_, [&](const HeldPair& h) { return is_gone(h.a) || is_gone(h.b); });
  std::erase_if(held_walls_, [&](const HeldWall& h) { return is_gone(h.a); });
  bond_orphan_.resize(bonds_.size(), 0);
  for (std::size_t r = 0; r < bonds_.size(); ++r)
    if (is_gone(bonds_.id_i[r]) && p_.slot_of(bonds_.id_i[r]) >= 0) bond_orphan_[r] = 1;
  p_.remove(slots);  // drops the ghosts too; the rebuild that follows brings them anew
  halo_ = {};
  sort_all_by_id();
  need_rebuild_ = true;
}

void Simulation::redistribute(bool reorder) {
  parallel::Comm& comm = *comm_;
  const int ranks = comm.size();
  std::size_t n = p_.n_owned();

  // Cost of a grain: 1 + its rows as first grain (parallel/slabs.hpp); the slabs are cut anew when
  // the imbalance passes the threshold, and at the first rebuild.
  std::vector<std::int64_t> cost(n, 1);
  if (pc_.first.size() > n)
    for (std::size_t k = 0; k < n; ++k) cost[k] += pc_.first[k + 1] - pc_.first[k];
  const std::int64_t mine = std::accumulate(cost.begin(), cost.end(), std::int64_t{0});
  dec_.imbalance = parallel::imbalance(mine, comm);
  hold_rows_by_id();
  if (!slabs_cut_ || dec_.imbalance > cfg_.rebalance_threshold) {
    dec_.slabs = parallel::balance_slabs(n, p_.x.data(), cost.data(), cfg_.domain, comm);
    slabs_cut_ = true;
    ++dec_.rebalances;
  }
  const parallel::Slabs& slabs = dec_.slabs;
  const int axis = slabs.axis;
  auto new_owner = [&](index_t owned_slot) { return slabs.owner(p_.x[static_cast<std::size_t>(owned_slot)][axis]); };

  // The halo spans every pair that can touch before the next rebuild and every intact bond.
  dec_.halo_width = std::max(2 * r_max_, comm.max(bond_reach_)) + skin_;

  // 1. What this rank keeps by id goes to its first grain's new owner.
  std::vector<Outbox> out(static_cast<std::size_t>(ranks));
  for (const SavedPairHistory& h : pending_pairs_) {
    const index_t s = p_.slot_of(h.a);
    if (s >= 0) out[static_cast<std::size_t>(new_owner(s))].pairs.push_back(h);
  }
  for (const SavedWallHistory& h : pending_walls_) {
    const index_t s = p_.slot_of(h.a);
    if (s >= 0) out[static_cast<std::size_t>(new_owner(s))].walls.push_back(h);
  }
  BondTable bonds;
  std::vector<std::uint8_t> orphan;
  bond_orphan_.resize(bonds_.size(), 0);
  for (std::size_t r = 0; r < bonds_.size(); ++r) {
    if (bond_orphan_[r]) {
      push_record(bonds, record(bonds_, r));
      orphan.push_back(1);
      continue;
    }
    const index_t s = p_.slot_of(bonds_.id_i[r]);
    if (s >= 0) out[static_cast<std::size_t>(new_owner(s))].bonds.push_back(record(bonds_, r));
    // else a copy of the row of another rank's grain: that rank sends it anew
  }
  Outbox got = post(out, comm);
  pending_pairs_ = std::move(got.pairs);
  pending_walls_ = std::move(got.walls);
  for (const BondRecord& b : got.bonds) {
    push_record(bonds, b);
    orphan.push_back(0);
  }

  // 2. The grains move, the store is sorted by cell, the halo is built.
  dec_.migrated += static_cast<std::int64_t>(parallel::migrate(p_, slabs, comm));
  n = p_.n_owned();
  if (reorder && n > 0) p_.permute(cells_.cell_order(p_, cfg_.domain, skin_));
  halo_ = parallel::build_halo(p_, slabs, dec_.halo_width, comm);
  dec_.ghosts = static_cast<std::int64_t>(p_.n_ghosts());
  sort_all_by_id();

  // 3. A row whose second grain is a ghost here also goes to that grain's owner.
  auto ghost_rank = [&](index_t slot) {
    const std::size_t g = static_cast<std::size_t>(slot) - n;
    return static_cast<std::size_t>(std::upper_bound(halo_.from.begin(), halo_.from.end(), g) - halo_.from.begin() - 1);
  };
  std::vector<Outbox> out2(static_cast<std::size_t>(ranks));
  for (const SavedPairHistory& h : pending_pairs_) {
    const index_t b = any_slot_of(h.b);
    if (b >= 0 && static_cast<std::size_t>(b) >= n) out2[ghost_rank(b)].pairs.push_back(h);
  }
  for (std::size_t r = 0; r < bonds.size(); ++r) {
    if (orphan[r] || !bonds.intact[r]) continue;
    const index_t j = any_slot_of(bonds.id_j[r]);
    if (j < 0) continue;  // its second grain is gone: resolve_bonds marks it removed, as serially
    if (static_cast<std::size_t>(j) >= n) out2[ghost_rank(j)].bonds.push_back(record(bonds, r));
  }
  got = post(out2, comm);
  pending_pairs_.insert(pending_pairs_.end(), got.pairs.begin(), got.pairs.end());
  for (const BondRecord& b : got.bonds) {
    push_record(bonds, b);
    orphan.push_back(0);
  }

  // The bond rows by key, as created serially.
  sort_by_key(bonds, orphan);
  bonds_ = std::move(bonds);
  bond_orphan_ = std::move(orphan);
}

void Simulation::refresh_ghosts() { parallel::refresh_ghosts(p_, halo_, *comm_); }

// The serial loop of wall_forces() over the rows of every rank: each rank forms its rows' terms
// with the serial operations, and every rank adds all of them in (wall, id) order.
void Simulation::reduce_wall_totals() {
  parallel::Bytes mine;
  {
    parallel::Writer w(mine);
    for (const std::int32_t ref : wc_.by_wall_id) {  // this rank's rows in (wall, id) order
      const auto r = static_cast<std::size_t>(ref);
      if (!wc_.touching[r]) continue;
      const auto& wall = walls_[static_cast<std::size_t>(wc_.w[r])];
      const auto k = static_cast<std::size_t>(wc_.p[r]);
      Vec3 n;
      wall.gap(p_.x[k], p_.radius[k], n);
      w.put(WallRow{wc_.w[r], wc_.id[r], wc_.f[r], cross(p_.x[k] - wall.point, wc_.f[r]) + wc_.t[r], dot(wc_.f[r], n),
                    wc_.overlap[r], p_.radius[k], p_.mass[k], p_.material[k]});
    }
  }
  // every rank's rows, each rank's in order: merged into (wall, id) order
  auto before = [](const WallRow& a, const WallRow& b) { return a.w != b.w ? a.w < b.w : a.id < b.id; };
  std::vector<WallRow>& rows = all_wall_rows_;
  rows.clear();
  for (const parallel::Bytes& b : comm_->allgather(mine)) {
    const auto mid = static_cast<std::ptrdiff_t>(rows.size());
    parallel::Reader rd(b);
    while (!rd.done()) rows.push_back(rd.get<WallRow>());
    std::inplace_merge(rows.begin(), rows.begin() + mid, rows.end(), before);
  }
  for (auto& w : walls_) {
    w.force = {};
    w.torque = {};
    w.contacts = 0;
  }
  for (const WallRow& row : rows) {
    auto& w = walls_[static_cast<std::size_t>(row.w)];
    w.force -= row.f;
    w.torque -= row.torque;
    ++w.contacts;
  }
}

bool Simulation::any_rank(bool mine) { return comm_->max(mine ? 1.0 : 0.0) > 0; }

void Simulation::sort_all_by_id() {
  all_by_id_.resize(p_.size());
  std::iota(all_by_id_.begin(), all_by_id_.end(), index_t{0});
  std::sort(all_by_id_.begin(), all_by_id_.end(), [&](index_t a, index_t b) {
    return p_.id[static_cast<std::size_t>(a)] < p_.id[static_cast<std::size_t>(b)];
  });
}

index_t Simulation::any_slot_of(ident_t id) const {
  if (!decomposed()) return p_.slot_of(id);
  const auto it = std::lower_bound(all_by_id_.begin(), all_by_id_.end(), id,
                                   [&](index_t s, ident_t v) { return p_.id[static_cast<std::size_t>(s)] < v; });
  return it != all_by_id_.end() && p_.id[static_cast<std::size_t>(*it)] == id ? *it : -1;
}

// Bonds made in a decomposed run: the search of the serial run over every rank's grains (the
// replica, in id order, with every bond there is), so that the same pairs are bonded with the same
// strengths; each rank keeps the new rows of its own first grains, and the rebuild that follows
// sends their copies to the second grains' owners and resolves them.
std::int64_t Simulation::create_bonds_on_ranks(const BondParams& params, real_t gap_tolerance) {
  std::unique_ptr<Simulation> all = replica();  // collective
  const BondTable& t = all->bonds();
  std::vector<std::pair<ident_t, ident_t>> before;
  before.reserve(t.size());
  for (std::size_t r = 0; r < t.size(); ++r) before.emplace_back(t.id_i[r], t.id_j[r]);
  std::sort(before.begin(), before.end());
  const std::int64_t added = all->create_bonds(params, gap_tolerance);
  const state::ParticleStore& q = all->particles();
  bond_orphan_.resize(bonds_.size(), 0);
  for (std::size_t r = 0; r < t.size(); ++r) {
    const std::pair<ident_t, ident_t> key{t.id_i[r], t.id_j[r]};
    if (std::binary_search(before.begin(), before.end(), key)) continue;
    // the halo must reach every new bond's partner (every rank takes the same maximum)
    const auto i = static_cast<std::size_t>(q.slot_of(key.first)), j = static_cast<std::size_t>(q.slot_of(key.second));
    bond_reach_ = std::max(bond_reach_, norm(cfg_.domain.separation(q.x[j], q.x[i])));
    const index_t s = p_.slot_of(key.first);
    if (s < 0 || static_cast<std::size_t>(s) >= p_.n_owned()) continue;
    push_record(bonds_, record(t, r));
    bond_orphan_.push_back(0);
  }
  sort_by_key(bonds_, bond_orphan_);
  ++revision_;
  hold_rows_by_id();  // the rebuild resolves the bonds with their partners as ghosts
  return added;
}

}  // namespace granum::sim
