// Neighbour search: linked cells build a Verlet list of candidate pairs within R_i + R_j + skin;
// the list is rebuilt only when some grain has moved more than half the skin since the last build
// (or a grain plus a wall more than the whole skin), so every pair that can touch before the next
// rebuild is in it.
//
// Cells have edge >= 2 R_max + skin, so a pair is found in the 27 cells around a grain; with a
// diameter ratio r the work per grain grows by about r^3 but stays O(N). Periodic axes wrap the
// cell index. The pair list is deterministic: each pair appears once, under the grain of lower
// id, and each grain's partners are sorted by id.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "granum/core/domain.hpp"
#include "granum/core/team.hpp"
#include "granum/state/particle_store.hpp"

namespace granum::neighbor {

// The image shifts of a store's ghosts (parallel/halo.hpp) along the decomposed axis: ghost k
// (slot n_owned + k) is binned at x + shift[k] * period there, and that axis is not wrapped by the
// cells (the ghosts stand for the images). A run on one rank has no ghosts and passes none: the
// cells then wrap every periodic axis.
struct GhostImages {
  int axis = 0;
  double period = 0;                   // [m]; 0 along a wall-bounded axis
  const std::int8_t* shift = nullptr;  // per ghost
};

struct PairList {
  std::vector<index_t> i, j;  // slots; id[i] < id[j]
  std::size_t size() const { return i.size(); }
};

class CellList {
 public:
  // Builds the candidate pairs of the owned grains. Throws std::runtime_error when a periodic box
  // is too short for the interaction range. With `ghosts`, the store's ghosts take part too: every
  // pair with an owned grain is listed once, under its grain of lower id (owned or ghost), and
  // pairs of two ghosts are left out; without, the ghosts are ignored.
  void build(const state::ParticleStore& p, const Domain& d, real_t skin, PairList& out,
             const GhostImages* ghosts = nullptr);

  // Slots sorted by cell (then id), for reordering the store for locality.
  std::vector<index_t> cell_order(const state::ParticleStore& p, const Domain& d, real_t skin);

  int cells() const { return nc_[0] * nc_[1] * nc_[2]; }       // of the last build
  void set_parallel_min(std::size_t n) { parallel_min_ = n; }  // see SimulationConfig::parallel_min
  void set_team(Team* t) { team_ = t; }                        // the threads of build(); none: the caller's alone

 private:
  void bin(const state::ParticleStore& p, const Domain& d, real_t skin, std::size_t n);  // slots [0, n)
  Vec3 binned_at(const state::ParticleStore& p, std::size_t k) const;                    // x, or a ghost's image
  int cell_of(const Vec3& x) const;

  std::size_t parallel_min_ = 4096;
  Team* team_ = nullptr;
  const GhostImages* ghosts_ = nullptr;  // of the build in progress
  Vec3 origin_{};
  real_t edge_[3] = {1, 1, 1};
  int nc_[3] = {1, 1, 1};
  bool periodic_[3] = {false, false, false};
  std::vector<int> cell_start_, cell_items_, cell_of_particle_;
  std::vector<int> count_;
  std::vector<std::int64_t> offset_;
};

// The test reference: every pair (id_lo, id_hi) of owned grains closer than R_i + R_j + skin,
// by checking all N^2/2 pairs. Sorted.
std::vector<std::pair<ident_t, ident_t>> brute_force_pairs(const state::ParticleStore& p, const Domain& d, real_t skin);

}  // namespace granum::neighbor
