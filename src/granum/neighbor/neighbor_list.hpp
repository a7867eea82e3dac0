// Neighbour search: linked cells build a Verlet list of candidate pairs within R_i + R_j + skin;
// the list is rebuilt only when some grain has moved more than half the skin since the last build
// (or a grain plus a wall more than the whole skin), so every pair that can touch before the next
// rebuild is in it.
//
// Cells have edge >= 2 R_max + skin, so a pair is found in the 27 cells around a grain; with a
// diameter ratio r the work per grain grows by about r^3 but stays O(N). The pair list is
// deterministic: each pair appears once, under the grain of lower id, and each grain's partners are
// sorted by id.
//
// Periodic boundaries are ghosts, on one rank as on several: every grain within reach of a
// periodic face (of the box, or of the rank's slab along a periodic cut axis) is binned once more
// at each of its images x + s L (s in {-1, 0, 1} per periodic axis, corners included), and the
// cells never wrap. A pair is kept through the one image that Domain::separation picks for it (the
// minimum image, Domain::image_code), so that it is listed once whatever the box length, and the
// separation of its row has the same bits on any rank count. An image is an entry of the search,
// not a copy in the store: a row names the grain's slot (its owned slot, or the ghost of another
// rank), since the kernels form the separation by the minimum image.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "granum/core/domain.hpp"
#include "granum/core/team.hpp"
#include "granum/state/particle_store.hpp"

namespace granum::neighbor {

// This rank's slab along the decomposed axis (parallel/slabs.hpp): along a periodic cut axis the
// images are made within reach of the slab, not of the box. A run on one rank passes none.
struct RankSlab {
  int axis = 0;
  double lo = 0, hi = 0;  // [m]
};

struct PairList {
  std::vector<index_t> i, j;  // slots; id[i] < id[j]
  std::size_t size() const { return i.size(); }
};

class CellList {
 public:
  // Builds the candidate pairs of the owned grains. Throws std::runtime_error when a periodic box
  // is too short for the interaction range (2 R_max + skin, twice over: else a pair would have two
  // images within reach). With `slab`, the store's ghosts take part too: every pair with an owned
  // grain is listed once, under its grain of lower id (owned or ghost), and pairs of two ghosts are
  // left out; without, the ghosts are ignored.
  void build(const state::ParticleStore& p, const Domain& d, real_t skin, PairList& out,
             const RankSlab* slab = nullptr);

  // Slots sorted by cell (then id), for reordering the store for locality.
  std::vector<index_t> cell_order(const state::ParticleStore& p, const Domain& d, real_t skin);

  int cells() const { return nc_[0] * nc_[1] * nc_[2]; }       // of the last build
  std::size_t images() const { return images_; }               // periodic images binned by the last build
  void set_parallel_min(std::size_t n) { parallel_min_ = n; }  // see SimulationConfig::parallel_min
  void set_team(Team* t) { team_ = t; }                        // the threads of build(); none: the caller's alone

 private:
  // Bins slots [0, n) and, with `images`, their periodic images (entries n and on).
  void bin(const state::ParticleStore& p, const Domain& d, real_t skin, std::size_t n, bool images,
           const RankSlab* slab);
  void make_images(const state::ParticleStore& p, const Domain& d, std::size_t n, real_t reach, const RankSlab* slab);
  Vec3 binned_at(const state::ParticleStore& p, const Domain& d, std::size_t e) const;  // an entry's position
  int cell_of(const Vec3& x) const;

  static constexpr std::uint8_t kHome = 13, kAbsent = 255;  // image codes (Domain::image_code)
  std::size_t parallel_min_ = 4096;
  Team* team_ = nullptr;
  Vec3 origin_{};
  real_t edge_[3] = {1, 1, 1};
  int nc_[3] = {1, 1, 1};
  std::size_t images_ = 0;
  // Entries of the search: e < n is slot e itself (entry_code_[e]: kHome, or kAbsent for a ghost
  // out of reach); then the images, grouped by slot (those of slot k: n + [image_start_[k],
  // image_start_[k + 1])), each with its slot and code.
  std::vector<std::uint8_t> entry_code_;  // n + images
  std::vector<index_t> image_slot_;
  std::vector<std::int32_t> image_start_;
  std::vector<int> cell_start_, cell_items_, cell_of_particle_;  // cell_items_: slots, in cell order
  std::vector<std::uint8_t> cell_codes_;                         // their image codes
  std::vector<int> count_;
  std::vector<std::int64_t> offset_;
};

// The test reference: every pair (id_lo, id_hi) of owned grains closer than R_i + R_j + skin,
// by checking all N^2/2 pairs. Sorted.
std::vector<std::pair<ident_t, ident_t>> brute_force_pairs(const state::ParticleStore& p, const Domain& d, real_t skin);

}  // namespace granum::neighbor
