#include "granum/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granum::neighbor {

namespace {
constexpr int kMaxAxisCells = 1 << 20;  // caps one axis; the total is capped near 2 N below

int shift_of(int code, int a) {  // the period s_a of an image code (Domain::image_code)
  for (int k = 0; k < a; ++k) code /= 3;
  return code % 3 - 1;
}
}  // namespace

Vec3 CellList::binned_at(const state::ParticleStore& p, const Domain& d, std::size_t e) const {
  const std::size_t n = image_start_.size() - 1;
  if (e < n) return p.x[e];
  Vec3 x = p.x[static_cast<std::size_t>(image_slot_[e - n])];
  const int code = entry_code_[e];
  for (int a = 0; a < 3; ++a)
    if (const int s = shift_of(code, a); s != 0) x[a] += s * d.length(a);
  return x;
}

void CellList::make_images(const state::ParticleStore& p, const Domain& d, std::size_t n, real_t reach,
                           const RankSlab* slab) {
  entry_code_.assign(n, kHome);
  image_slot_.clear();
  image_start_.assign(n + 1, 0);
  images_ = 0;
  if (!d.any_periodic()) return;
  real_t rlo[3], rhi[3];
  for (int a = 0; a < 3; ++a) {
    rlo[a] = d.lo[a];
    rhi[a] = d.hi[a];
    if (slab && a == slab->axis) {
      rlo[a] = slab->lo;
      rhi[a] = slab->hi;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    // per axis, the periods that bring the grain within reach of the region (an owned grain is in it)
    int shifts[3][3], m[3];
    for (int a = 0; a < 3; ++a) {
      m[a] = 0;
      if (!d.periodic[a]) {
        shifts[a][m[a]++] = 0;
        continue;
      }
      for (int s = -1; s <= 1; ++s) {
        const real_t c = s == 0 ? p.x[k][a] : p.x[k][a] + s * d.length(a);
        if ((s == 0 && k < p.n_owned()) || (c >= rlo[a] - reach && c < rhi[a] + reach)) shifts[a][m[a]++] = s;
      }
    }
    bool home = false;
    for (int c = 0; c < m[2]; ++c)
      for (int b = 0; b < m[1]; ++b)
        for (int a = 0; a < m[0]; ++a) {
          const int code = (shifts[0][a] + 1) + 3 * (shifts[1][b] + 1) + 9 * (shifts[2][c] + 1);
          if (code == kHome) {
            home = true;
          } else {
            image_slot_.push_back(static_cast<index_t>(k));
            entry_code_.push_back(static_cast<std::uint8_t>(code));
          }
        }
    if (!home) entry_code_[k] = kAbsent;
    image_start_[k + 1] = static_cast<std::int32_t>(image_slot_.size());
  }
  images_ = image_slot_.size();
}

void CellList::bin(const state::ParticleStore& p, const Domain& d, real_t skin, std::size_t n, bool images,
                   const RankSlab* slab) {
  real_t r_max = 0;
  for (std::size_t k = 0; k < n; ++k) r_max = std::max(r_max, p.radius[k]);
  real_t edge = 2 * r_max + skin;
  if (!(edge > 0)) edge = 1;
  for (int a = 0; a < 3; ++a)
    if (d.periodic[a] && d.length(a) < 2 * edge)
      throw std::runtime_error("periodic box length " + std::to_string(d.length(a)) + " m along axis " +
                               std::to_string(a) + " is shorter than twice the interaction range " +
                               std::to_string(edge) + " m (2 R_max + skin)");
  // images within the interaction range of the region, with a margin for the rounding of x + s L
  if (images)
    make_images(p, d, n, edge * (1 + 1e-9), slab);
  else
    make_images(p, Domain{}, n, 0, nullptr);
  const std::size_t entries = entry_code_.size();
  std::size_t binned = 0;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t e = 0; e < entries; ++e) {
    if (entry_code_[e] == kAbsent) continue;
    ++binned;
    const Vec3 xe = binned_at(p, d, e);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], xe[a]);
      hi[a] = std::max(hi[a], xe[a]);
    }
  }
  // Cap the cell count near 2 entries (a dilute cloud would otherwise ask for a huge grid).
  const double max_cells = 2.0 * static_cast<double>(binned) + 64.0;
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) {
      // in double, capped before the cast: a grain at 1e300 m (or an extent that overflows to inf)
      // must not overflow the int cell count
      const double ext = binned ? static_cast<double>(hi[a]) - static_cast<double>(lo[a]) : 0;
      const double cells = std::floor(ext / edge) + 1;
      nc_[a] = cells >= 1 && cells < max_cells ? static_cast<int>(cells) : (cells >= 1 ? kMaxAxisCells : 1);
      edge_[a] = edge;
      origin_[a] = binned ? lo[a] : 0;
      total *= nc_[a];
    }
    if (total <= max_cells) break;
    edge *= 1.26;
    if (!(edge < 1e300)) {
      // extents beyond any edge (e.g. grains at +-1e308 m): one cell along every axis, which
      // cell_of() maps every grain into; still correct, only slower
      for (int a = 0; a < 3; ++a) {
        nc_[a] = 1;
        edge_[a] = std::numeric_limits<real_t>::infinity();
      }
      break;
    }
  }
  const int ncell = nc_[0] * nc_[1] * nc_[2];
  cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  cell_of_particle_.resize(entries);
  for (std::size_t e = 0; e < entries; ++e) {
    if (entry_code_[e] == kAbsent) {
      cell_of_particle_[e] = -1;
      continue;
    }
    const int c = cell_of(binned_at(p, d, e));
    cell_of_particle_[e] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (int c = 0; c < ncell; ++c)
    cell_start_[static_cast<std::size_t>(c) + 1] += cell_start_[static_cast<std::size_t>(c)];
  // in cell order, each entry's slot and image code (the search reads them side by side)
  cell_items_.resize(binned);
  cell_codes_.resize(binned);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t e = 0; e < entries; ++e)
    if (cell_of_particle_[e] >= 0) {
      const auto at = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_particle_[e])]++);
      cell_items_[at] = static_cast<int>(e < n ? e : static_cast<std::size_t>(image_slot_[e - n]));
      cell_codes_[at] = entry_code_[e];
    }
}

int CellList::cell_of(const Vec3& x) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    // clamp in double before the cast (a far or non-finite coordinate must not overflow the int)
    const double f = std::floor((x[a] - origin_[a]) / edge_[a]);
    c[a] = f >= nc_[a] - 1 ? nc_[a] - 1 : (f > 0 ? static_cast<int>(f) : 0);
  }
  return (c[2] * nc_[1] + c[1]) * nc_[0] + c[0];
}

std::vector<index_t> CellList::cell_order(const state::ParticleStore& p, const Domain& d, real_t skin) {
  bin(p, d, skin, p.n_owned(), false, nullptr);
  std::vector<index_t> order(cell_items_.begin(), cell_items_.end());  // by cell, then by slot
  std::vector<std::uint8_t>().swap(cell_codes_);
  return order;
}

void CellList::build(const state::ParticleStore& p, const Domain& d, real_t skin, PairList& out, const RankSlab* slab) {
  const std::size_t n = slab ? p.size() : p.n_owned(), n_owned = p.n_owned();
  bin(p, d, skin, n, true, slab);
  // Entries in neighbouring cells are less than two cell edges apart; along a period longer than
  // twice that, the image that brought them there is the minimum image (no test needed).
  bool check_image = false;
  for (int a = 0; a < 3; ++a) check_image |= d.periodic[a] && !(d.length(a) > 4 * edge_[a]);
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
        const bool ghost = ii >= n_owned;
        int cnt = 0;
        std::int64_t at = pass ? offset_[ii] : 0;
        // An owned grain pairs from where it is, with any entry; a ghost (of another rank) from
        // any of its entries, with owned grains where they are.
        const std::size_t own_images = ghost ? static_cast<std::size_t>(image_start_[ii + 1] - image_start_[ii]) : 0;
        for (std::size_t t = 0; t <= own_images; ++t) {
          const std::size_t ei = t == 0 ? ii : n + static_cast<std::size_t>(image_start_[ii]) + t - 1;
          if (entry_code_[ei] == kAbsent) continue;
          const int c = cell_of_particle_[ei];
          const int cx = c % nc_[0], cy = (c / nc_[0]) % nc_[1], cz = c / (nc_[0] * nc_[1]);
          for (int az = std::max(cz - 1, 0); az <= std::min(cz + 1, nc_[2] - 1); ++az)
            for (int ay = std::max(cy - 1, 0); ay <= std::min(cy + 1, nc_[1] - 1); ++ay)
              for (int ax = std::max(cx - 1, 0); ax <= std::min(cx + 1, nc_[0] - 1); ++ax) {
                const int cc = (az * nc_[1] + ay) * nc_[0] + ax;
                for (int s = cell_start_[static_cast<std::size_t>(cc)];
                     s < cell_start_[static_cast<std::size_t>(cc) + 1]; ++s) {
                  const auto jj = static_cast<std::size_t>(cell_items_[static_cast<std::size_t>(s)]);
                  if (p.id[jj] <= idi) continue;
                  int rel = cell_codes_[static_cast<std::size_t>(s)];  // the image of jj seen from ii
                  if (ghost) {
                    if (jj >= n_owned || rel != kHome) continue;  // two ghosts, or an owned grain's image
                    rel = 26 - entry_code_[ei];
                  }
                  // the one image the separation pairs: no pair twice, whatever the box length
                  if (check_image && d.image_code(xi, p.x[jj]) != rel) continue;
                  const Vec3 dx = d.separation(xi, p.x[jj]);
                  const real_t cut = ri + p.radius[jj] + skin;
                  if (norm2(dx) < cut * cut) {
                    if (pass) {
                      out.i[static_cast<std::size_t>(at)] = static_cast<index_t>(ii);
                      out.j[static_cast<std::size_t>(at)] = static_cast<index_t>(jj);
                      ++at;
                    } else {
                      ++cnt;
                    }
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
  // Scratch of this build only, the cells and images included: freed, so that it does not sit
  // beside the contact rows (about 26 bytes a grain; the next build allocates it again).
  std::vector<int>().swap(count_);
  std::vector<std::int64_t>().swap(offset_);
  std::vector<int>().swap(cell_of_particle_);
  std::vector<int>().swap(cell_items_);
  std::vector<std::uint8_t>().swap(cell_codes_);
  std::vector<int>().swap(cell_start_);
  std::vector<std::uint8_t>().swap(entry_code_);
  std::vector<index_t>().swap(image_slot_);
  std::vector<std::int32_t>().swap(image_start_);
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
