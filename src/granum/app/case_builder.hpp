// CaseConfig -> a ready sim::Simulation: materials, walls (a box becomes its planes), the grains
// of every source due before the first stage, and the time step.
//
// The checks that need the grains are made here, each an InputError pointing at the case file:
// grains that lie in a wall (no room), imported grains that overlap or lie outside [domain], a
// random insertion that cannot place its grains, and a time step above the Rayleigh step.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "granum/app/case_config.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::app {

// The granules of the case's granule sources (generate::build_granule), each built once and kept
// by source index, centred at the origin as built (and as saved); `events` are the builds' reports
// ("granule", "warning") that the runner has not yet recorded in events.csv.
struct GranuleCache {
  bool build = true;  // false (granum check): granule sources are neither built nor inserted
  bool log = false;   // each build's progress on stderr (granum run without -q)
  bool save = true;   // writes the `save = ...` files
  std::map<std::size_t, generate::Granule> built;
  std::vector<std::pair<std::string, std::string>> events;
};

struct BuiltCase {
  std::unique_ptr<sim::Simulation> sim;
  std::map<std::string, std::vector<int>> walls;  // wall or box-face name -> indices in sim->walls()
  std::vector<int> wall_spec;                     // per sim wall: index of its [[wall]]
  real_t dt_rayleigh = 0;                         // over every grain the case will hold [s]
  real_t dt = 0;                                  // [s]
  std::int64_t planned_particles = 0;  // grains of all sources, imported ones too (random by volume: estimate)
  std::vector<std::string> warnings;
  GranuleCache granules;
};

struct BuildOptions {
  bool particles = true;     // false for a restart: the checkpoint brings the grains
  bool granules = true;      // false (granum check): granule sources are not built (their size is estimated)
  bool granule_log = false;  // granule builds print their progress on stderr
  bool granule_save = true;  // granule `save` files are written (on several MPI ranks, by rank 0 alone)
};

BuiltCase build_case(const CaseConfig& c, const BuildOptions& opt = {});

// Adds the grains of the sources bound to `stage` ("" for those before the first stage), placed
// against the grains and walls the simulation holds now. Returns how many were added.
// Granule sources are built on first use and kept in `granules`.
std::int64_t insert_sources(const CaseConfig& c, sim::Simulation& sim, const std::string& stage,
                            GranuleCache& granules);

// The granule of granule source k: built (and saved when the source asks) on first use, then kept.
const generate::Granule& granule_of(const CaseConfig& c, std::size_t k, GranuleCache& granules);

// Grains that lie in a wall (or outside [domain]): an InputError naming the source and the wall.
void check_room(const CaseConfig& c, const ParticleSourceSpec& s, const std::vector<state::ParticleInit>& ps,
                const sim::Simulation& sim, const std::vector<int>& wall_spec);

// Smallest primary radius of granule source `s` before it is built [m]: the radius the builder's
// step 1 gives, D ((1 - phi)/N)^(1/3) / 2 for equal primaries, and the distribution's d_min
// scaled by (V_solid / (N E[V]))^(1/3) for a distribution (d_min / 2 with N drawn).
real_t planned_granule_r_min(const ParticleSourceSpec& s);

// A granule file (io/granule_file.hpp): its first line starts with "# granum granule".
bool is_granule_file(const std::string& path);

// The overlap tolerance in use for a file or dump source [-] (docs/case-file.md, [[particles]]
// file): overlap_tolerance when given; else, for a granule file, 1.5 x the max_overlap its header
// records (at least 1e-6), or 0.01 (10 x the builder's default overlap_bound) when it records
// none; else the key's default, 1e-6. The builder relaxes the primaries to small but nonzero
// overlaps, so the plain default would refuse every saved granule.
real_t overlap_tolerance_of(const ParticleSourceSpec& s);

// The Simulation's walls built from one [[wall]] (a box gives up to six planes).
std::vector<walls::Wall> make_walls(const WallSpec& w, int material);

}  // namespace granum::app
