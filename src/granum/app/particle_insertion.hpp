// Grains from a generator: a simple cubic lattice, or random sequential insertion in a box
// region without overlaps (against the grains already there and the walls).
//
// Random insertion draws, per attempt, r ~ U(r_min, r_max), then the centre ~ U(lo + r, hi - r),
// from a counter-based stream (core/rng.hpp) keyed by the case seed and the source's index, so the
// packing depends on the seed only, not on threads or on what else the case does. Candidates
// that overlap are rejected; after max_attempts the insertion gives up with a clear report
// (random sequential insertion jams near a solid fraction of about 0.38, lower in practice).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "granum/app/case_config.hpp"
#include "granum/generate/pour.hpp"
#include "granum/generate/size_distribution.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::app {

std::vector<state::ParticleInit> lattice_particles(const ParticleSourceSpec& s, int material);

struct InsertionResult {
  std::vector<state::ParticleInit> grains;
  std::int64_t attempts = 0;
  bool complete = false;  // count or volume reached
};

// `stream` distinguishes sources; the existing grains and walls of `sim` are avoided.
InsertionResult random_particles(const ParticleSourceSpec& s, int material, const sim::Simulation& sim,
                                 std::uint64_t seed, std::uint64_t stream);

// A pour source (ParticleSourceSpec::pour): its size distribution, the diameters drawn up front
// (to the volume or mass, or the count) from the stream of the source, and the Pour that places
// them in batches.
generate::SizeDistribution make_distribution(const DistributionSpec& d);
std::vector<real_t> pour_diameters(const ParticleSourceSpec& s, std::uint64_t seed, std::uint64_t stream);
generate::PourConfig pour_config(const ParticleSourceSpec& s, int material, std::uint64_t seed, std::uint64_t stream);
// The stream of source k (one per source, so that adding a source leaves the others' grains unchanged).
inline std::uint64_t source_stream(std::size_t k) { return 0x9a11u + k; }

}  // namespace granum::app
