// The loop over contacts, written once for every combination of contact sub-models
// (contact/contact_law.hpp), the neighbour rebuild that feeds it, and the fixed-order gather.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "granum/integrate/velocity_verlet.hpp"
#include "granum/sim/drift_kernel_simd.hpp"
#include "granum/sim/pair_kernel_simd.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::sim {

namespace {
// The id key of a row carried over a rebuild, and where its history waits (a row of old_h in
// rebuild()): 24 bytes a touching row beside the old history columns, instead of a full copy.
struct PairKey {
  ident_t a, b;
  std::size_t h;
};
struct WallKey {
  ident_t a;
  int w;
  std::size_t h;
};

// max(max_ratio, delta / r_min), dividing only where the quotient can be larger: when
// delta <= max_ratio r_min (1 - 1e-12), with the products' rounding far inside that margin, the
// exact quotient is below max_ratio and so is the rounded one. The maximum is bitwise that of
// dividing every row, and a division per contact is saved (most rows do not raise the maximum).
GRANUM_INLINE real_t raise_overlap_ratio(real_t max_ratio, real_t delta, real_t r_min) {
  if (delta <= max_ratio * r_min * (1.0 - 1e-12)) return max_ratio;
  return std::max(max_ratio, delta / r_min);
}

// The vector kernel that evaluates Law exactly as Law::evaluate does, if there is one.
template <class Law>
constexpr SimdPairLaw simd_law() {
  using L = contact::Law<contact::Hertz, contact::MindlinTangential, contact::CdtRolling>;
  using L0 = contact::Law<contact::Hertz, contact::MindlinTangential, contact::NoRolling>;
  if constexpr (std::is_same_v<Law, L>) return SimdPairLaw::hertz_mindlin_cdt;
  if constexpr (std::is_same_v<Law, L0>) return SimdPairLaw::hertz_mindlin_no_rolling;
  return SimdPairLaw::none;
}
}  // namespace

void Simulation::rebuild() {
  if (!prepared_) prepare();
  const bool reorder = cfg_.reorder_every > 0 && diag_.rebuilds % cfg_.reorder_every == 0;
  // A decomposed run first sends the rows' histories and the bonds to the grains' new owners (into
  // the pending lists), migrates the grains and builds the halo (sim/decomposition.cpp).
  if (decomposed()) redistribute(reorder);
  // n owned grains; n_all with the ghosts, which may be the first grain of a row (never both)
  const std::size_t n = p_.n_owned(), n_all = p_.size();

  // History of touching rows, keyed by ids; from a checkpoint on the first rebuild after restore.
  // The keys point into old_h / old_wh: the rows' own history columns, taken over (no copy), or
  // the checkpoint's histories.
  std::vector<PairKey> old;
  std::vector<WallKey> old_w;
  HistoryColumns old_h = pc_.hist.layout(), old_wh = wc_.hist.layout();
  if (pending_) {
    old_h.resize(pending_pairs_.size());
    old_wh.resize(pending_walls_.size());
    old.reserve(pending_pairs_.size());
    old_w.reserve(pending_walls_.size());
    for (std::size_t k = 0; k < pending_pairs_.size(); ++k) {
      const auto& s = pending_pairs_[k];
      old.push_back({s.a, s.b, k});
      old_h.set(k, s.h);
    }
    for (std::size_t k = 0; k < pending_walls_.size(); ++k) {
      const auto& s = pending_walls_[k];
      old_w.push_back({s.a, s.w, k});
      old_wh.set(k, s.h);
    }
    pending_pairs_.clear();
    pending_walls_.clear();
    held_pairs_.clear();
    held_walls_.clear();
    pending_ = false;
  } else {
    std::size_t touching = 0, touching_w = 0;
    for (auto t : pc_.touching) touching += t;
    for (auto t : wc_.touching) touching_w += t;
    old.reserve(touching);
    old_w.reserve(touching_w);
    for (std::size_t k = 0; k + 1 < pc_.first.size(); ++k)
      for (auto r = static_cast<std::size_t>(pc_.first[k]); r < static_cast<std::size_t>(pc_.first[k + 1]); ++r)
        if (pc_.touching[r]) old.push_back({p_.id[k], p_.id[static_cast<std::size_t>(pc_.j[r])], r});
    for (std::size_t r = 0; r < wc_.size(); ++r)
      if (wc_.touching[r]) old_w.push_back({wc_.id[r], wc_.w[r], r});
    old_h.swap(pc_.hist);  // pc_.hist is left empty
    old_wh.swap(wc_.hist);
  }
  // The rest of the old rows is dead (the next pair_forces() writes every row): freed before the
  // neighbour search, so that the new rows take the place of the old ones, not more.
  std::vector<index_t>().swap(pc_.j);
  std::vector<real_t>().swap(props_simd_);
  std::vector<Vec3>().swap(pc_.f);
  std::vector<Vec3>().swap(pc_.t_j);
  std::vector<std::uint8_t>().swap(pc_.touching);
  std::vector<std::int32_t>().swap(pc_.refs);
  std::sort(old.begin(), old.end(),
            [](const PairKey& x, const PairKey& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::sort(old_w.begin(), old_w.end(),
            [](const WallKey& x, const WallKey& y) { return x.a != y.a ? x.a < y.a : x.w < y.w; });

  if (reorder && n > 0 && !decomposed()) p_.permute(cells_.cell_order(p_, cfg_.domain, skin_));

  // The candidate pairs become the rows' slots: no second copy of the list is kept; their first
  // slots (row_i) only until the row lists are made.
  std::vector<index_t> row_i;
  {
    neighbor::PairList candidates;
    neighbor::RankSlab slab{dec_.slabs.axis, 0, 0};
    if (decomposed()) {
      const auto r = static_cast<std::size_t>(comm_->rank());
      slab.lo = dec_.slabs.cut[r];
      slab.hi = dec_.slabs.cut[r + 1];
    }
    cells_.build(p_, cfg_.domain, skin_, candidates, decomposed() ? &slab : nullptr);
    row_i = std::move(candidates.i);
    pc_.j = std::move(candidates.j);
  }
  const std::size_t m = row_i.size();
  // The row lists hold rows and their offsets in 32 bits.
  if (m > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::runtime_error("too many contact candidates (" + std::to_string(m) + ") for one process");
  // Rows by first grain (the candidates come grouped so); then the first slots are dropped, before
  // the rows are made.
  pc_.first.assign(n_all + 1, 0);
  for (std::size_t r = 0; r < m; ++r) {
    if (r > 0 && row_i[r] < row_i[r - 1])
      throw std::logic_error("rebuild: candidate pairs not grouped by their first grain");
    ++pc_.first[static_cast<std::size_t>(row_i[r]) + 1];
  }
  for (std::size_t k = 0; k < n_all; ++k) pc_.first[k + 1] += pc_.first[k];
  std::vector<index_t>().swap(row_i);
  pc_.hist.resize(m);  // the forces after the old history is freed
  pc_.touching.assign(m, 0);
  team_->for_shares(n_all, loop_min(), [&](int, std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i)
      for (auto r = static_cast<std::size_t>(pc_.first[i]); r < static_cast<std::size_t>(pc_.first[i + 1]); ++r) {
        const ident_t id_i = p_.id[i], id_j = p_.id[static_cast<std::size_t>(pc_.j[r])];
        auto it = std::lower_bound(old.begin(), old.end(), std::pair{id_i, id_j},
                                   [](const PairKey& k, const std::pair<ident_t, ident_t>& v) {
                                     return k.a != v.first ? k.a < v.first : k.b < v.second;
                                   });
        // A carried row was touching at the last evaluation: mark it so, so that pair_forces()
        // clears its history if the pair has separated since (else a stale history would wait in
        // the row until the pair touched again, and the result would depend on the rebuild timing).
        if (it != old.end() && it->a == id_i && it->b == id_j) {
          pc_.hist.set(r, old_h.get(it->h));
          pc_.touching[r] = 1;
        }
      }
  });

  old_h = pc_.hist.layout();  // free the old history before the forces and gather lists are made
  std::vector<PairKey>().swap(old);
  pc_.f.assign(m, {});
  pc_.t_j.assign(m, {});

  // The gather lists of the rows where a grain is second, each in order of the partner's id: the
  // first grains' rows are appended in that order.
  pc_.start.assign(n_all + 1, 0);
  for (std::size_t r = 0; r < m; ++r) ++pc_.start[static_cast<std::size_t>(pc_.j[r]) + 1];
  for (std::size_t k = 0; k < n_all; ++k) pc_.start[k + 1] += pc_.start[k];
  pc_.refs.resize(m);
  {
    std::vector<std::int32_t> fill(pc_.start.begin(), pc_.start.end() - 1);
    for (const index_t slot : decomposed() ? all_by_id_ : p_.by_id()) {
      const auto i = static_cast<std::size_t>(slot);
      for (auto r = static_cast<std::size_t>(pc_.first[i]); r < static_cast<std::size_t>(pc_.first[i + 1]); ++r)
        pc_.refs[static_cast<std::size_t>(fill[static_cast<std::size_t>(pc_.j[r])]++)] = static_cast<std::int32_t>(r);
    }
  }

  // Wall rows: every (grain, wall) within the skin, per grain in wall order.
  const std::size_t nw = walls_.size();
  // Two passes, counting and filling; the gaps are formed twice instead of kept (no scratch beside
  // the rows).
  wc_.start.assign(n + 1, 0);
  auto near = [&](std::size_t k, std::size_t w) {
    Vec3 nrm;
    return walls_[w].gap(p_.x[k], p_.radius[k], nrm) < skin_;
  };
  team_->for_shares(n, loop_min(), [&](int, std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      int cnt = 0;
      for (std::size_t w = 0; w < nw; ++w) cnt += near(k, w);
      wc_.start[k + 1] = cnt;
    }
  });
  std::int64_t wall_rows = 0;
  for (std::size_t k = 0; k < n; ++k) {
    wall_rows += wc_.start[k + 1];
    if (wall_rows > std::numeric_limits<std::int32_t>::max())
      throw std::runtime_error("too many grain-wall candidates (" + std::to_string(wall_rows) + ") for one process");
    wc_.start[k + 1] += wc_.start[k];
  }
  wc_.resize(static_cast<std::size_t>(wc_.start[n]));
  team_->for_shares(n, loop_min(), [&](int, std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      std::size_t r = static_cast<std::size_t>(wc_.start[k]);
      for (std::size_t w = 0; w < nw; ++w) {
        if (!near(k, w)) continue;
        wc_.p[r] = static_cast<index_t>(k);
        wc_.w[r] = static_cast<int>(w);
        wc_.id[r] = p_.id[k];
        auto it = std::lower_bound(old_w.begin(), old_w.end(), std::pair{p_.id[k], static_cast<int>(w)},
                                   [](const WallKey& key, const std::pair<ident_t, int>& v) {
                                     return key.a != v.first ? key.a < v.first : key.w < v.second;
                                   });
        if (it != old_w.end() && it->a == p_.id[k] && it->w == static_cast<int>(w)) {
          wc_.hist.set(r, old_wh.get(it->h));
          wc_.touching[r] = 1;  // as for pair rows above
        }
        ++r;
      }
    }
  });
  wc_.by_wall_id.resize(wc_.size());
  for (std::size_t r = 0; r < wc_.size(); ++r) wc_.by_wall_id[r] = static_cast<std::int32_t>(r);
  std::sort(wc_.by_wall_id.begin(), wc_.by_wall_id.end(), [&](std::int32_t a, std::int32_t b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    return wc_.w[ua] != wc_.w[ub] ? wc_.w[ua] < wc_.w[ub] : wc_.id[ua] < wc_.id[ub];
  });

  uniform_material_ = n_all > 0 ? p_.material[0] : -1;
  for (std::size_t k = 1; k < n_all && uniform_material_ >= 0; ++k)
    if (p_.material[k] != uniform_material_) uniform_material_ = -1;
  keep_positions();
  wall_at_rebuild_.resize(nw);
  for (std::size_t w = 0; w < nw; ++w) wall_at_rebuild_[w] = walls_[w].displacement;
  resolve_bonds();  // slots changed with the reorder; bond rows are kept by id key
  split_shares();
  need_rebuild_ = false;
  ++diag_.rebuilds;
#if defined(__GLIBC__)
  // The rebuild's scratch (the reorder's copies, the old history and keys, the first slots) was
  // freed; glibc keeps freed blocks below its raised mmap threshold in the heap, resident. Hand the
  // free pages back: 19 bytes a grain of the 100k benchmark's peak.
  malloc_trim(0);
#endif
}

// The positions for the displacement test, as floats about the middle of the grains' box where
// their rounding error is small against the skin (any lab cell in metres: a 1 m cell loses
// 3e-8 m), else as doubles.
void Simulation::keep_positions() {
  const std::size_t n = p_.n_owned();
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) {
      lo[a] = k ? std::min(lo[a], p_.x[k][a]) : p_.x[k][a];
      hi[a] = k ? std::max(hi[a], p_.x[k][a]) : p_.x[k][a];
    }
  x_ref_ = 0.5 * (lo + hi);
  // Offsets beyond 1e30 m, or not finite, would not fit a float: then doubles (err stays NaN).
  const bool fits = n > 0 && hi.x - lo.x < 1e30 && hi.y - lo.y < 1e30 && hi.z - lo.z < 1e30;
  real_t err = fits ? 0 : std::numeric_limits<real_t>::quiet_NaN();
  x_at_rebuild_f_.resize(fits ? n : 0);
  for (std::size_t k = 0; k < n && fits; ++k) {
    const Vec3 u = p_.x[k] - x_ref_;
    const Vec3f f{static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)};
    x_at_rebuild_f_[k] = f;
    const Vec3 back{x_ref_.x + static_cast<real_t>(f.x), x_ref_.y + static_cast<real_t>(f.y),
                    x_ref_.z + static_cast<real_t>(f.z)};
    err = std::max(err, norm(cfg_.domain.separation(back, p_.x[k])));
  }
  if (err <= skin_ / 32) {  // also false for a NaN
    x_ref_error_ = err;
    std::vector<Vec3>().swap(x_at_rebuild_);
  } else {
    std::vector<Vec3f>().swap(x_at_rebuild_f_);
    x_ref_error_ = 0;
    x_at_rebuild_.assign(p_.x.begin(), p_.x.begin() + static_cast<std::ptrdiff_t>(n));
  }
}

void Simulation::split_shares() {
  const std::size_t n = p_.n_owned();
  const int parts = team_->size();
  grain_at_.assign(static_cast<std::size_t>(parts) + 1, n);
  grain_at_[0] = 0;
  // Estimated cost of a grain: its drift and gather, its rows as first grain, and each contact it
  // had at the last evaluation (a touching row costs several times a separated one). A pour has
  // its contacts at the bottom: shares of equal grain counts would leave one thread idle.
  if (parts > 1) {
    auto cost = [&](std::size_t k) {
      const auto rows = static_cast<std::size_t>(pc_.first[k + 1] - pc_.first[k]);
      return 8 + 4 * rows + 16 * static_cast<std::size_t>(p_.contacts[k]);
    };
    std::size_t total = 0;
    for (std::size_t k = 0; k < n; ++k) total += cost(k);
    std::size_t sum = 0;
    int t = 1;
    for (std::size_t k = 0; k < n && t < parts; ++k) {
      while (t < parts && sum >= total * static_cast<std::size_t>(t) / static_cast<std::size_t>(parts))
        grain_at_[static_cast<std::size_t>(t++)] = k;
      sum += cost(k);
    }
  }
  pair_at_ = grain_at_;  // the rows of ghost first grains go with the last share
  pair_at_.back() = p_.size();
  wall_at_.resize(static_cast<std::size_t>(parts) + 1);
  for (std::size_t t = 0; t <= static_cast<std::size_t>(parts); ++t) {
    const std::size_t g = grain_at_[t];
    wall_at_[t] = static_cast<std::size_t>(wc_.start[g]);
  }
}

const char* Simulation::pair_kernel() const {
  const SimdPairLaw vec = contact::dispatch(cfg_.law, []<class Law>() { return simd_law<Law>(); });
  return cfg_.simd && simd_enabled() && vec != SimdPairLaw::none ? simd_target() : "scalar";
}

// Rows are evaluated per grain share, a chunk of rows at a time, and each chunk's rows are at once
// summed into the totals of their first grains (gravity, then the rows in order: partners of
// higher id, ascending), while the torques on i are still in the cache; the gather adds the rest.
void Simulation::pair_forces() {
  const int nm = materials_.size();
  const real_t dt = cfg_.dt;
  const Domain dom = cfg_.domain;
  const Vec3 grav = cfg_.gravity;
  const std::size_t n = p_.size();     // owned grains and ghosts: rows of a ghost first grain too
  constexpr std::size_t kChunk = 256;  // rows whose first slots and torques on i wait in buffers (7 KB)
  real_t max_ratio = 0;
  contact::dispatch(cfg_.law, [&]<class Law>() {
    auto row = [&](std::size_t r, std::size_t i, Vec3 & t_i, real_t & ratio) __attribute__((always_inline)) {
      const auto j = static_cast<std::size_t>(pc_.j[r]);
      const Vec3 d = dom.separation(p_.x[j], p_.x[i]);  // x_i - x_j
      const real_t dist2 = norm2(d);
      const real_t rs = p_.radius[i] + p_.radius[j];
      if (dist2 >= rs * rs || dist2 == 0) {
        t_i = {};  // as the vector kernel leaves it
        if (pc_.touching[r]) {
          pc_.touching[r] = 0;
          pc_.hist.set_as<Law::keeps_roll, Law::keeps_state>(r, {});
          pc_.f[r] = {};
          pc_.t_j[r] = {};
        }
        return;
      }
      const contact::ContactGeometry g =
          contact::pair_geometry(d, std::sqrt(dist2), p_.radius[i], p_.radius[j], p_.mass[i], p_.mass[j],
                                 p_.inv_inertia[i], p_.inv_inertia[j], p_.v[i], p_.v[j], p_.omega[i], p_.omega[j]);
      const auto& pp = pairs_[static_cast<std::size_t>(p_.material[i] * nm + p_.material[j])];
      contact::ContactHistory h = pc_.hist.get_as<Law::keeps_roll, Law::keeps_state>(r);
      const contact::ContactForce cf = Law::evaluate(g, pp, h, dt);
      pc_.hist.set_as<Law::keeps_roll, Law::keeps_state>(r, h);
      pc_.touching[r] = 1;
      pc_.f[r] = cf.f;
      t_i = cf.t_i;
      pc_.t_j[r] = cf.t_j;
      ratio = raise_overlap_ratio(ratio, g.delta, g.r_min);
    };
    const SimdPairLaw vec = cfg_.simd && simd_enabled() ? simd_law<Law>() : SimdPairLaw::none;
    // The vector kernel does whole vectors of a chunk, the scalar row the rest: the same per-row
    // results on any thread count and vector width (pair_kernel_simd.hpp).
    PairKernelRows rows;
    if (vec != SimdPairLaw::none) {
      rows.j = pc_.j.data();
      rows.mass = p_.mass.data();
      rows.x = p_.x.data();
      rows.v = p_.v.data();
      rows.omega = p_.omega.data();
      rows.radius = p_.radius.data();
      rows.inv_inertia = p_.inv_inertia.data();
      props_simd_.resize(3 * n);  // freed by rebuild(), not to add to its peak
      team_->for_shares(n, loop_min(), [&](int, std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k < hi; ++k) {
          real_t* q = props_simd_.data() + 3 * k;
          q[0] = p_.radius[k];
          q[1] = p_.mass[k];
          q[2] = p_.inv_inertia[k];
        }
      });
      rows.props = props_simd_.data();
      rows.material = p_.material.data();
      rows.n_materials = nm;
      rows.uniform_pair = uniform_material_ >= 0 ? uniform_material_ * (nm + 1) : -1;
      rows.pair_table = pair_table_simd_.data();
      rows.xi = pc_.hist.xi.data();
      rows.f = pc_.f.data();
      rows.t_j = pc_.t_j.data();
      rows.touching = pc_.touching.data();
      rows.dt = dt;
      rows.dom = dom;
    }
    max_ratio = max_over(n, pair_at_, [&](std::size_t lo, std::size_t hi) {
      real_t ratio = 0;
      if (lo >= hi) return ratio;
      Vec3 t_i[kChunk];
      index_t first_of[kChunk];
      // The running total of grain k: gravity, then its rows as first grain in row order.
      std::size_t k = lo;
      Vec3 f = p_.mass[k] * grav, t{};
      int c = 0;
      auto next_grain = [&]() {
        p_.force[k] = f;
        p_.torque[k] = t;
        p_.contacts[k] = c;
        if (++k < hi) {
          f = p_.mass[k] * grav;
          t = {};
          c = 0;
        }
      };
      const auto end = static_cast<std::size_t>(pc_.first[hi]);
      for (auto r0 = static_cast<std::size_t>(pc_.first[lo]); r0 < end; r0 += kChunk) {
        const std::size_t r1 = std::min(end, r0 + kChunk);
        for (std::size_t r = r0, g = k; r < r1; ++r) {
          while (r >= static_cast<std::size_t>(pc_.first[g + 1])) ++g;
          first_of[r - r0] = static_cast<index_t>(g);
        }
        std::size_t r = r0;
        if (vec != SimdPairLaw::none) {
          PairKernelRows chunk = rows;
          chunk.i = first_of;
          chunk.t_i = t_i;
          chunk.chunk_first = r0;
          r = pair_kernel_simd(vec, chunk, r0, r1, ratio);
        }
        for (; r < r1; ++r) row(r, static_cast<std::size_t>(first_of[r - r0]), t_i[r - r0], ratio);
        for (r = r0; r < r1; ++r) {
          while (r >= static_cast<std::size_t>(pc_.first[k + 1])) next_grain();
          if (!pc_.touching[r]) continue;
          f += pc_.f[r];
          t += t_i[r - r0];
          ++c;
        }
      }
      while (k < hi) next_grain();
      return ratio;
    });
    return 0;
  });
  diag_.max_overlap_ratio = max_ratio;
}

void Simulation::wall_forces() {
  const std::size_t nm = static_cast<std::size_t>(materials_.size());
  const real_t dt = cfg_.dt;
  real_t max_ratio = diag_.max_overlap_ratio;
  contact::dispatch(cfg_.law, [&]<class Law>() {
    auto row = [&](std::size_t r, real_t & ratio) __attribute__((always_inline)) {
      const auto k = static_cast<std::size_t>(wc_.p[r]);
      const auto& wall = walls_[static_cast<std::size_t>(wc_.w[r])];
      Vec3 n;
      const real_t gap = wall.gap(p_.x[k], p_.radius[k], n);
      if (gap >= 0 || norm2(n) == 0) {
        if (wc_.touching[r]) {
          wc_.touching[r] = 0;
          wc_.hist.set_as<Law::keeps_roll, Law::keeps_state>(r, {});
          wc_.f[r] = {};
          wc_.t[r] = {};
          wc_.overlap[r] = 0;
        }
        return;
      }
      const contact::ContactGeometry g = contact::wall_geometry(n, -gap, p_.radius[k], p_.mass[k], p_.inv_inertia[k],
                                                                p_.v[k], p_.omega[k], wall.velocity);
      const auto& pp = wall_pairs_[static_cast<std::size_t>(wc_.w[r]) * nm + static_cast<std::size_t>(p_.material[k])];
      contact::ContactHistory h = wc_.hist.get_as<Law::keeps_roll, Law::keeps_state>(r);
      const contact::ContactForce cf = Law::evaluate(g, pp, h, dt);
      wc_.hist.set_as<Law::keeps_roll, Law::keeps_state>(r, h);
      wc_.touching[r] = 1;
      wc_.f[r] = cf.f;
      wc_.t[r] = cf.t_i;
      wc_.x_c[r] = p_.x[k] - g.lever_i * n;
      wc_.overlap[r] = g.delta;
      ratio = raise_overlap_ratio(ratio, g.delta, g.r_min);
    };
    const SimdPairLaw vec = cfg_.simd && simd_enabled() ? simd_law<Law>() : SimdPairLaw::none;
    if (vec == SimdPairLaw::none) {
      max_ratio = std::max(max_ratio, max_over(wc_.size(), wall_at_, [&](std::size_t lo, std::size_t hi) {
                             real_t ratio = 0;
                             for (std::size_t r = lo; r < hi; ++r) row(r, ratio);
                             return ratio;
                           }));
      return 0;
    }
    // As pair_forces(): shares in whole vectors, the rest (and vectors with a disk or sphere wall)
    // by the scalar row.
    fill_simd_wall_table(walls_, wall_table_simd_);
    WallKernelRows rows;
    rows.p = wc_.p.data();
    rows.w = wc_.w.data();
    rows.x = p_.x.data();
    rows.v = p_.v.data();
    rows.omega = p_.omega.data();
    rows.radius = p_.radius.data();
    rows.mass = p_.mass.data();
    rows.inv_inertia = p_.inv_inertia.data();
    // filled by pair_forces(), which runs just before this in step() and compute_forces()
    rows.props = props_simd_.size() == 3 * p_.size() ? props_simd_.data() : nullptr;
    rows.material = p_.material.data();
    rows.n_materials = static_cast<int>(nm);
    rows.wall_table = wall_table_simd_.data();
    rows.pair_table = wall_pair_table_simd_.data();
    rows.xi = wc_.hist.xi.data();
    rows.f = wc_.f.data();
    rows.t = wc_.t.data();
    rows.x_c = wc_.x_c.data();
    rows.overlap = wc_.overlap.data();
    rows.touching = wc_.touching.data();
    rows.dt = dt;
    max_ratio = std::max(max_ratio, max_over(wc_.size(), wall_at_, [&](std::size_t lo, std::size_t hi) {
                           real_t ratio = 0;
                           for (std::size_t r = lo; r < hi;) {
                             r = wall_kernel_simd(vec, rows, r, hi, ratio);
                             for (const std::size_t stop = std::min(hi, r + 8); r < stop; ++r) row(r, ratio);
                           }
                           return ratio;
                         }));
    return 0;
  });
  diag_.max_overlap_ratio = max_ratio;

  // Wall totals in (wall, id) order: exact reproducibility of servo inputs (ARCHITECTURE.md); over
  // all ranks' rows in a decomposed run.
  if (decomposed()) {
    reduce_wall_totals();
    return;
  }
  for (auto& w : walls_) {
    w.force = {};
    w.torque = {};
    w.contacts = 0;
  }
  // Each wall's rows are a run of by_wall_id, summed in registers: F -= f, T -= (x - point) x f + t,
  // component by component as the Vec3 operators do. (Through the wall's fields and a copy of x,
  // GCC 12 spilled x to the stack and reloaded it wider than it stored it: a failed store
  // forwarding on every row, a third of this loop's time in the demo.)
  const std::size_t nr = wc_.by_wall_id.size();
  for (std::size_t s = 0; s < nr;) {
    const int wi = wc_.w[static_cast<std::size_t>(wc_.by_wall_id[s])];
    const Vec3 pt = walls_[static_cast<std::size_t>(wi)].point;
    real_t fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    int c = 0;
    for (; s < nr; ++s) {
      const auto r = static_cast<std::size_t>(wc_.by_wall_id[s]);
      if (wc_.w[r] != wi) break;
      if (!wc_.touching[r]) continue;
      const Vec3& x = p_.x[static_cast<std::size_t>(wc_.p[r])];
      const Vec3& f = wc_.f[r];
      const Vec3& t = wc_.t[r];
      const real_t ax = x.x - pt.x, ay = x.y - pt.y, az = x.z - pt.z;
      fx -= f.x;
      fy -= f.y;
      fz -= f.z;
      tx -= (ay * f.z - az * f.y) + t.x;
      ty -= (az * f.x - ax * f.z) + t.y;
      tz -= (ax * f.y - ay * f.x) + t.z;
      ++c;
    }
    auto& w = walls_[static_cast<std::size_t>(wi)];
    w.force = {fx, fy, fz};
    w.torque = {tx, ty, tz};
    w.contacts = c;
  }
}

// kick: also the closing half kick of the step (second_half), in the same pass over the grains, a
// block of them at a time, so that F and T are read back from the cache; the kick runs a vector of
// grains at a time where the kernels do (drift_kernel_simd.hpp).
void Simulation::gather(bool kick) {
  const std::size_t n = p_.n_owned();
  const real_t alpha = cfg_.local_damping;
  const real_t h = 0.5 * cfg_.dt;
  auto grain = [&](std::size_t k) __attribute__((always_inline)) {
    // gravity and the rows where k is first, summed by pair_forces(); then its rows as second grain
    Vec3 f = p_.force[k], t = p_.torque[k];
    int c = p_.contacts[k];
    for (std::int32_t s = pc_.start[k]; s < pc_.start[k + 1]; ++s) {
      const auto r = static_cast<std::size_t>(pc_.refs[static_cast<std::size_t>(s)]);
      if (!pc_.touching[r]) continue;
      ++c;
      f -= pc_.f[r];
      t += pc_.t_j[r];
    }
    for (std::int32_t s = wc_.start[k]; s < wc_.start[k + 1]; ++s) {
      const auto r = static_cast<std::size_t>(s);
      if (!wc_.touching[r]) continue;
      ++c;
      f += wc_.f[r];
      t += wc_.t[r];
    }
    if (!bonds_.start.empty()) {  // bond rows, by partner id; not counted as contacts
      for (std::int64_t s = bonds_.start[k]; s < bonds_.start[k + 1]; ++s) {
        const std::int64_t ref = bonds_.refs[static_cast<std::size_t>(s)];
        const auto r = static_cast<std::size_t>(ref >> 1);
        if (!bonds_.intact[r]) continue;
        if (ref & 1) {
          f -= bonds_.f[r];
          t += bonds_.t_j[r];
        } else {
          f += bonds_.f[r];
          t += bonds_.t_i[r];
        }
      }
    }
    if (!ext_.empty()) f += ext_[k];
    if (alpha > 0) {
      f = integrate::local_damping(f, p_.v[k], alpha);
      t = integrate::local_damping(t, p_.omega[k], alpha);
    }
    p_.force[k] = f;
    p_.torque[k] = t;
    p_.contacts[k] = c;
  };
  // second_half(), per grain
  auto half_kick = [&](std::size_t k, real_t & vmax2, int& bad) __attribute__((always_inline)) {
    p_.v[k] += (h * p_.inv_mass[k]) * p_.force[k];
    p_.omega[k] += (h * p_.inv_inertia[k]) * p_.torque[k];
    vmax2 = std::max(vmax2, norm2(p_.v[k]));
    bad |= !(isfinite(p_.x[k]) && isfinite(p_.v[k]) && isfinite(p_.omega[k]));
  };
  KickRows rows;
  const bool vec = kick && cfg_.simd && simd_enabled();
  if (vec) {
    rows.v = p_.v.data();
    rows.omega = p_.omega.data();
    rows.x = p_.x.data();
    rows.force = p_.force.data();
    rows.torque = p_.torque.data();
    rows.inv_mass = p_.inv_mass.data();
    rows.inv_inertia = p_.inv_inertia.data();
    rows.dt = cfg_.dt;
  }
  struct Checks {
    real_t vmax2;  // largest |v|^2 after the kick [m^2/s^2]
    int bad;       // a non-finite position or velocity
  };
  constexpr std::size_t kBlock = 256;  // grains whose F and T wait in the cache for the kick (12 KB)
  const Checks checks = team_->reduce<Checks>(
      n, grain_at_, loop_min(), Checks{0, 0},
      [&](std::size_t lo, std::size_t hi) {
        Checks c{0, 0};
        for (std::size_t b = lo; b < hi; b += kBlock) {
          const std::size_t e = std::min(hi, b + kBlock);
          for (std::size_t k = b; k < e; ++k) grain(k);
          if (!kick) continue;
          std::size_t k = vec ? kick_kernel_simd(rows, b, e, c.vmax2, c.bad) : b;
          for (; k < e; ++k) half_kick(k, c.vmax2, c.bad);
        }
        return c;
      },
      [](Checks a, Checks b) {
        return Checks{a.vmax2 < b.vmax2 ? b.vmax2 : a.vmax2, a.bad | b.bad};
      });
  if (kick) check_step(checks.vmax2, checks.bad);
}

}  // namespace granum::sim
