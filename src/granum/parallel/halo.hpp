// Migration and halo of a decomposed run (docs/parallel.md): grains move to the rank whose slab
// holds them, and every rank keeps, after its owned grains, ghost copies of the other ranks' grains
// within the halo width of its slab, so that every pair with an owned grain is found and evaluated
// on that rank (Newton off across ranks: a straddling pair is evaluated on both sides).
//
// A ghost carries its owner's wrapped position unchanged, once per rank that needs it, whichever of
// its periodic images (along a periodic cut axis) come within the halo width of that rank's slab;
// the neighbour search bins those images, and a rank's own grains' images too (neighbor_list.hpp).
// The separation is still formed one way, Domain::separation (the minimum image), so a pair's
// separation has the same bits on every rank count. The halo width is at least the largest
// interaction distance, 2 R_max + skin (and the longest bond).
#pragma once
#include <cstdint>
#include <vector>

#include "granum/parallel/comm.hpp"
#include "granum/parallel/slabs.hpp"
#include "granum/state/particle_store.hpp"

namespace granum::parallel {

// Sends every owned grain that the slabs give to another rank there, with all its data, and takes
// in those sent here; the ghosts are dropped. Returns how many grains left this rank. Collective.
std::size_t migrate(state::ParticleStore& p, const Slabs& s, Comm& comm);

struct Halo {
  // per rank: the owned slots whose copies it holds, in the order of its ghosts
  std::vector<std::vector<index_t>> send;
  // ranks + 1 bounds: the ghosts from rank r are slots n_owned + [from[r], from[r + 1])
  std::vector<std::size_t> from;
  double width = 0;  // [m]
};

// Drops the ghosts and appends a copy of every grain of another rank that lies, itself or a
// periodic image of it along the cut axis, within `width` [m] of this rank's slab; each once. One
// rank has no ghosts (its periodic images are made by the neighbour search). Collective.
Halo build_halo(state::ParticleStore& p, const Slabs& s, double width, Comm& comm);

// The ghosts take their owners' position, velocity, angular velocity and orientation, along the
// halo's lists, without searching again. Collective.
void refresh_ghosts(state::ParticleStore& p, const Halo& h, Comm& comm);

}  // namespace granum::parallel
