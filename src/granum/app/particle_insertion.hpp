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
#include "granum/sim/simulation.hpp"

namespace granum::app {

std::vector<state::ParticleInit> lattice_particles(const ParticleSourceSpec& s, int material);

struct InsertionResult {
  std::vector<state::ParticleInit> grains;
  std::int64_t attempts = 0;
  bool complete = false;  // count or volume reached
};

// `stream` distinguishes sources; the existing grains and walls of `sim` are avoided.
InsertionResult random_particles(const ParticleSourceSpec& s, int material, const sim::Simulation& sim, std::uint64_t seed,
                                 std::uint64_t stream);

}  // namespace granum::app
