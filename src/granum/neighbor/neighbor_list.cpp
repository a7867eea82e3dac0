#include "granum/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granum::neighbor {

namespace {
constexpr int kMaxAxisCells = 1 << 20;  // caps one axis; the total is capped near 2 N below
}  // namespace

Vec3 CellList::binned_at(const state::ParticleStore& p, std::size_t k) const {
  Vec3 x = p.x[k];
  if (ghosts_ && k >= p.n_owned()) x[ghosts_->axis] += ghosts_->shift[k - p.n_owned()] * ghosts_->period;
  return x;
}

void CellList::bin(const state::ParticleStore& p, const Domain& d_in, real_t skin, std::size_t n) {
  Domain d = d_in;  // the axes the cells wrap: not the one the ghosts stand for
  if (ghosts_) d.periodic[ghosts_->axis] = false;
  real_t r_max = 0;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t k = 0; k < n; ++k) {
    r_max = std::max(r_max, p.radius[k]);
    const Vec3 xk = binned_at(p, k);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], xk[a]);
      hi[a] = std::max(hi[a], xk[a]);
    }
  }
  real_t edge = 2 * r_max + skin;
  if (!(edge > 0)) edge = 1;
  // Cap the cell count near 2 N (a dilute cloud would otherwise ask for a huge grid).
  const double max_cells = 2.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) {
      periodic_[a] = d.periodic[a];
      if (d.periodic[a]) {
        const real_t L = d.length(a);
        if (L < 2 * edge)
          throw std::runtime_error("periodic box length " + std::to_string(L) + " m along axis " + std::to_string(a) +
                                   " is shorter than twice the interaction range " + std::to_string(edge) +
                                   " m (2 R_max + skin)");
        nc_[a] = std::max(1, static_cast<int>(std::floor(L / edge)));
        edge_[a] = L / nc_[a];
        origin_[a] = d.lo[a];
      } else {
        // in double, capped before the cast: a grain at 1e300 m (or an extent that overflows to
        // inf) must not overflow the int cell count
        const double ext = n ? static_cast<double>(hi[a]) - static_cast<double>(lo[a]) : 0;
        const double cells = std::floor(ext / edge) + 1;
        nc_[a] = cells >= 1 && cells < max_cells ? static_cast<int>(cells) : (cells >= 1 ? kMaxAxisCells : 1);
        edge_[a] = edge;
        origin_[a] = n ? lo[a] : 0;
      }
      total *= nc_[a];
    }
    if (total <= max_cells) break;
    edge *= 1.26;
    for (int a = 0; a < 3; ++a)
      if (d.periodic[a] && d.length(a) < 2 * edge) edge = d.length(a) / 2;  // keep periodic valid
    if (!(edge < 1e300)) {
      // extents beyond any edge (e.g. grains at +-1e308 m): one cell along those axes, which
      // cell_of() maps every grain into; still correct, only slower
      for (int a = 0; a < 3; ++a)
        if (!d.periodic[a]) {
          nc_[a] = 1;
          edge_[a] = std::numeric_limits<real_t>::infinity();
        }
      break;
    }
  }
  const int ncell = nc_[0] * nc_[1] * nc_[2];
  cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  cell_of_particle_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int c = cell_of(binned_at(p, k));
    cell_of_particle_[k] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (int c = 0; c < ncell; ++c)
    cell_start_[static_cast<std::size_t>(c) + 1] += cell_start_[static_cast<std::size_t>(c)];
  cell_items_.resize(n);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k)
    cell_items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_particle_[k])]++)] = static_cast<int>(k);
}

int CellList::cell_of(const Vec3& x) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    // clamp in double before the cast (a far or non-finite coordinate must not overflow the int)
    const double f = std::floor((x[a] - origin_[a]) / edge_[a]);
    int k;
    if (periodic_[a]) {
      const double m = std::isfinite(f) ? std::fmod(f, nc_[a]) : 0;
      k = static_cast<int>(m < 0 ? m + nc_[a] : m);
    } else {
      k = f >= nc_[a] - 1 ? nc_[a] - 1 : (f > 0 ? static_cast<int>(f) : 0);
    }
    c[a] = k;
  }
  return (c[2] * nc_[1] + c[1]) * nc_[0] + c[0];
}

std::vector<index_t> CellList::cell_order(const state::ParticleStore& p, const Domain& d, real_t skin) {
  ghosts_ = nullptr;
  bin(p, d, skin, p.n_owned());
  std::vector<index_t> order(cell_items_.begin(), cell_items_.end());  // by cell, then by slot
  return order;
}

void CellList::build(const state::ParticleStore& p, const Domain& d, real_t skin, PairList& out,
                     const GhostImages* ghosts) {
  ghosts_ = ghosts;
  const std::size_t n = ghosts ? p.size() : p.n_owned(), n_owned = p.n_owned();
  bin(p, d, skin, n);
  // Unique neighbour offsets per axis (fewer than 3 cells along a periodic axis would otherwise
  // visit a cell twice).
  auto offsets = [&](int a, int c, int* list) {
    int m = 0;
    for (int dc = -1; dc <= 1; ++dc) {
      int k = c + dc;
      if (periodic_[a])
        k = (k + nc_[a]) % nc_[a];
      else if (k < 0 || k >= nc_[a])
        continue;
      bool seen = false;
      for (int t = 0; t < m; ++t) seen |= list[t] == k;
      if (!seen) list[m++] = k;
    }
    return m;
  };
  count_.assign(n, 0);
  // Two passes (count, then fill at a prefix-sum offset) keep the list independent of the thread
  // count without per-thread buffers.
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      offset_.assign(n + 1, 0);
      for (std::size_t k = 0; k < n; ++k) offset_[k + 1] = offset_[k] + count_[k];
      out.i.resize(static_cast<std::size_t>(offset_[n]));
      out.j.resize(static_cast<std::size_t>(offset_[n]));
    }
    auto grains = [&](int, std::size_t lo, std::size_t hi) {
      for (std::size_t ii = lo; ii < hi; ++ii) {
        const Vec3 xi = p.x[ii];
        const real_t ri = p.radius[ii];
        const ident_t idi = p.id[ii];
        const int c = cell_of_particle_[ii];
        const int cx = c % nc_[0], cy = (c / nc_[0]) % nc_[1], cz = c / (nc_[0] * nc_[1]);
        int ox[3], oy[3], oz[3];
        const int mx = offsets(0, cx, ox), my = offsets(1, cy, oy), mz = offsets(2, cz, oz);
        int cnt = 0;
        std::int64_t at = pass ? offset_[ii] : 0;
        for (int az = 0; az < mz; ++az)
          for (int ay = 0; ay < my; ++ay)
            for (int ax = 0; ax < mx; ++ax) {
              const int cc = (oz[az] * nc_[1] + oy[ay]) * nc_[0] + ox[ax];
              for (int s = cell_start_[static_cast<std::size_t>(cc)]; s < cell_start_[static_cast<std::size_t>(cc) + 1];
                   ++s) {
                const int jj = cell_items_[static_cast<std::size_t>(s)];
                if (p.id[static_cast<std::size_t>(jj)] <= idi) continue;
                if (ii >= n_owned && static_cast<std::size_t>(jj) >= n_owned) continue;  // two ghosts
                const Vec3 dx = d.separation(xi, p.x[static_cast<std::size_t>(jj)]);
                const real_t cut = ri + p.radius[static_cast<std::size_t>(jj)] + skin;
                if (norm2(dx) < cut * cut) {
                  if (pass) {
                    out.i[static_cast<std::size_t>(at)] = static_cast<index_t>(ii);
                    out.j[static_cast<std::size_t>(at)] = jj;
                    ++at;
                  } else {
                    ++cnt;
                  }
                }
              }
            }
        if (!pass) {
          count_[ii] = cnt;
        } else {
          auto b = out.j.begin() + offset_[ii], e = out.j.begin() + offset_[ii + 1];
          std::sort(b, e, [&](index_t a, index_t bb) {
            return p.id[static_cast<std::size_t>(a)] < p.id[static_cast<std::size_t>(bb)];
          });
        }
      }
    };
    if (team_)
      team_->for_shares(n, parallel_min_, grains);
    else
      grains(0, 0, n);
  }
  // Scratch of this build only, the cells included: freed, so that it does not sit beside the
  // contact rows (about 26 bytes a grain; the next build allocates it again).
  std::vector<int>().swap(count_);
  std::vector<std::int64_t>().swap(offset_);
  std::vector<int>().swap(cell_of_particle_);
  std::vector<int>().swap(cell_items_);
  std::vector<int>().swap(cell_start_);
  ghosts_ = nullptr;
}

std::vector<std::pair<ident_t, ident_t>> brute_force_pairs(const state::ParticleStore& p, const Domain& d,
                                                           real_t skin) {
  std::vector<std::pair<ident_t, ident_t>> out;
  const std::size_t n = p.n_owned();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const real_t cut = p.radius[a] + p.radius[b] + skin;
      if (norm2(d.separation(p.x[a], p.x[b])) < cut * cut)
        out.emplace_back(std::min(p.id[a], p.id[b]), std::max(p.id[a], p.id[b]));
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace granum::neighbor
