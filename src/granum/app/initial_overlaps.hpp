// Initial state checks across all particle sources (issue 8).
//
// Overlaps: the grains a stage inserts (before the first stage: every lattice, random, file and
// dump source) are checked, once, against each other and against the grains already in the
// simulation, with the import rule: a pair overlaps when delta = R_i + R_j - |x_i - x_j| exceeds
// tol * min(R_i, R_j), tol the larger overlap_tolerance of the two sources (1e-6 for a lattice or
// random source; two primaries of one granule source are not checked: the granule builder relaxed
// them). Two grains of different [[particles]] blocks at the same centre would otherwise
// get no force (no contact normal) and a few per cent overlap shoots a grain out at m/s.
//
// Bounded work: a random insertion (or pour) that asks for more grains than can ever fit is
// refused before any is placed, with the arithmetic: random sequential addition of equal spheres
// saturates at a solid fraction of about 0.38 (S. Torquato, O. U. Uche, F. H. Stillinger, 2006,
// "Random sequential addition of hard spheres in high Euclidean dimensions", Phys. Rev. E 74,
// 061308), polydisperse sets a little above; a request above 0.45 of the region cannot complete.
// Any source is refused above 5e7 grains (as a lattice is), computed in floating point first.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "granum/app/case_config.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::app {

// Where a new grain came from, for messages.
struct GrainOrigin {
  int source = -1;  // index into CaseConfig::sources
  int line = 0;     // line of its file, 0 for a generated grain
};

// Throws InputError listing the worst overlapping pairs (up to 20) with their sources, when a
// grain in slots [first_new, n_owned) of `sim` overlaps another grain. `origin[k]` describes slot
// first_new + k.
void check_initial_overlaps(const CaseConfig& c, const sim::Simulation& sim, std::size_t first_new,
                            const std::vector<GrainOrigin>& origin, const std::string& stage);

// The highest solid fraction random insertion is asked to reach; above it a request is refused.
inline constexpr double max_random_fraction = 0.45;
inline constexpr double max_source_grains = 5e7;

// Refuses (InputError with the arithmetic) a random or pour source that cannot be placed.
void check_source_bounded(const ParticleSourceSpec& s, double mean_grain_volume);

}  // namespace granum::app
