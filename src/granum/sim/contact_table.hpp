// Contact tables: per-contact arrays for particle-particle and particle-wall contacts.
//
// Each candidate pair from the neighbour list owns one row: its slots, whose ids are the key
// (ARCHITECTURE.md; not stored: id[i], id[j] of the particle store), its history, and what the
// second grain j gathers of this step: the force on i and the torque on j. Forces are computed
// once per row and summed per grain in a fixed order: gravity, the rows where the grain is first
// (partners of higher id, ascending), summed by the pair pass as soon as they are evaluated, then
// in the gather the rows where it is second (partners of lower id, ascending), walls by index and
// bonds by partner id. So the sum is bitwise independent of the thread count, the store order and
// the rebuild timing (ARCHITECTURE.md). A row whose pair is not touching has zero history: when a
// contact ends, its history ends with it. At a rebuild the history of touching rows is carried
// to the new rows by id key.
//
// Parallel bonds sit beside these in a bond table keyed by the same id pair (bond_table.hpp); the
// contact rows act in parallel with them whenever a bonded pair touches.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "granum/contact/geometry.hpp"

namespace granum::sim {

// The history of the rows, by part: xi for every model; the rolling torque and the incremental
// tangential state only when the configured models keep them (keep_roll, keep_state, set from the
// contact law at setup: sim/contact_forces.cpp). The other models never write those parts and
// read them as 0, so the rows need not store them: for Hertz-Mindlin + cdt this is 24 bytes a
// row instead of 88. get() and set() give and take the whole ContactHistory.
struct HistoryColumns {
  static_assert(sizeof(contact::ContactHistory) == 2 * sizeof(Vec3) + sizeof(contact::TangentialState),
                "ContactHistory has a new part: store it here too (get, set, resize, clear)");
  std::vector<Vec3> xi;
  std::vector<Vec3> m_roll;                 // empty unless keep_roll
  std::vector<contact::TangentialState> t;  // empty unless keep_state
  bool keep_roll = true, keep_state = true;

  GRANUM_INLINE contact::ContactHistory get(std::size_t r) const {
    contact::ContactHistory h;
    h.xi = xi[r];
    if (keep_roll) h.m_roll = m_roll[r];
    if (keep_state) h.t = t[r];
    return h;
  }
  GRANUM_INLINE void set(std::size_t r, const contact::ContactHistory& h) {
    xi[r] = h.xi;
    if (keep_roll) m_roll[r] = h.m_roll;
    if (keep_state) t[r] = h.t;
  }
  GRANUM_INLINE void clear(std::size_t r) { set(r, {}); }
  // The same for a layout known at compile time (the contact loops, per Law: keep_roll ==
  // Law::keeps_roll, keep_state == Law::keeps_state), without the tests of the flags.
  template <bool Roll, bool State>
  GRANUM_INLINE contact::ContactHistory get_as(std::size_t r) const {
    contact::ContactHistory h;
    h.xi = xi[r];
    if constexpr (Roll) h.m_roll = m_roll[r];
    if constexpr (State) h.t = t[r];
    return h;
  }
  template <bool Roll, bool State>
  GRANUM_INLINE void set_as(std::size_t r, const contact::ContactHistory& h) {
    xi[r] = h.xi;
    if constexpr (Roll) m_roll[r] = h.m_roll;
    if constexpr (State) t[r] = h.t;
  }
  void resize(std::size_t n) {  // all zero
    xi.assign(n, {});
    m_roll.assign(keep_roll ? n : 0, {});
    t.assign(keep_state ? n : 0, {});
  }
  // An empty table with the same layout.
  HistoryColumns layout() const {
    HistoryColumns e;
    e.keep_roll = keep_roll;
    e.keep_state = keep_state;
    return e;
  }
  void swap(HistoryColumns& o) noexcept {  // the rows only: both have the same layout
    xi.swap(o.xi);
    m_roll.swap(o.m_roll);
    t.swap(o.t);
  }
};

struct PairContacts {
  // The slots of a row, i and j with id[i] < id[j], kept valid when grains are removed. Rows are
  // in order of i, which is not stored: the rows of slot s as i are first[s] .. first[s + 1]. The
  // pair pass walks them per grain; i_of(r) and first_grains() give i elsewhere.
  std::vector<std::int32_t> first;
  std::vector<index_t> j;
  HistoryColumns hist;
  // Force on i [N] and torque on j [N m], which j gathers. The torque on i is summed into i's
  // total in the pair pass (Simulation::pair_forces) and not kept.
  std::vector<Vec3> f, t_j;
  // The overlap is not stored: Simulation::pair_overlap(r) forms it from the positions, which the
  // step leaves where its forces were evaluated (the same operations as the kernels: the same bits).
  std::vector<std::uint8_t> touching;
  // Gather lists: the rows where slot s is j are refs[start[s] .. start[s+1]), sorted by the id of
  // i; 32-bit (rebuild() checks that the rows fit).
  std::vector<std::int32_t> start;
  std::vector<std::int32_t> refs;

  std::size_t size() const { return j.size(); }
  // The first grain of row r: O(log N).
  index_t i_of(std::size_t r) const {
    const auto it = std::upper_bound(first.begin(), first.end(), static_cast<std::int32_t>(r));
    return static_cast<index_t>(it - first.begin() - 1);
  }
  // The first grain of every row, in row order (outputs and checks that loop over all rows).
  std::vector<index_t> first_grains() const {
    std::vector<index_t> out(size());
    for (std::size_t s = 0; s + 1 < first.size(); ++s)
      for (auto r = static_cast<std::size_t>(first[s]); r < static_cast<std::size_t>(first[s + 1]); ++r)
        out[r] = static_cast<index_t>(s);
    return out;
  }
  void resize(std::size_t n) {
    j.resize(n);
    hist.resize(n);
    f.assign(n, {});
    t_j.assign(n, {});
    touching.assign(n, 0);
  }
};

struct WallContacts {
  std::vector<index_t> p;  // slot
  std::vector<int> w;      // wall index
  std::vector<ident_t> id;
  HistoryColumns hist;
  std::vector<Vec3> f, t, x_c;  // force and torque on the grain [N], [N m]; contact point [m]
  std::vector<real_t> overlap;
  std::vector<std::uint8_t> touching;
  std::vector<std::int32_t> start;       // rows of slot s: start[s] .. start[s+1]
  std::vector<std::int32_t> by_wall_id;  // rows sorted by (wall, id): the wall-force sum order

  std::size_t size() const { return p.size(); }
  void resize(std::size_t n) {
    p.resize(n);
    w.resize(n);
    id.resize(n);
    hist.resize(n);
    f.assign(n, {});
    t.assign(n, {});
    x_c.assign(n, {});
    overlap.assign(n, 0);
    touching.assign(n, 0);
  }
};

}  // namespace granum::sim
