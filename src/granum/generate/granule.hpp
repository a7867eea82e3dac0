// Granule builder: a spherical agglomerate of primary spheres at a target porosity, by radius
// expansion inside a rigid spherical container (docs/models/granule_builder.md).
//
// Method (Potyondy D.O., Cundall P.A. 2004, "A bonded-particle model for rock", Int. J. Rock Mech.
// Min. Sci. 41:1329-1364, section 3.1, "material genesis"; radius expansion as in their step 2):
//   1. Final radii r_i are fixed by the target: sum_i (4/3) pi r_i^3 = (1 - phi) (pi/6) D^3, with N
//      equal radii, N radii drawn from a SizeDistribution and scaled by one factor, or radii drawn
//      from it until that solid volume is reached (then scaled by a factor within one grain).
//   2. The grains are placed at random without overlap at radii s0 r_i (s0 = initial_scale) inside
//      a sphere wall of radius D/2 (generate/insertion.hpp).
//   3. The radii grow, r = s r_i, s -> s (1 + growth_step) up to 1, with a damped DEM (linear
//      spring, Coulomb friction mu_g, no gravity, local damping). After each increment the
//      packing relaxes until the mean overlap is below growth_overlap (or it gives up: jammed).
//   4. A jammed packing before s = 1 cannot reach the target at this friction. Friction makes
//      looser packings (a frictional packing jams at a lower solid fraction), so growth starts at
//      mu_g = growth_friction and halves mu_g (down to 0) each time it jams; a target denser than the
//      frictionless jamming point is unreachable and reported as such.
//   5. At s = 1 the packing relaxes until the kinetic energy per grain is below ke_tolerance times
//      the elastic energy scale and the mean overlap is below overlap_bound; a packing that
//      cannot get there has jammed at s = 1 and is treated as in 4.
// Porosity phi = 1 - V_grains / V_sphere with V_sphere = (pi/6) D^3 and V_grains the sum of the
// sphere volumes (overlaps counted twice); the lens volumes of the remaining overlaps are reported
// as the correction (porosity_lens_corrected), below 1e-5 for overlaps below 1e-3 R.
// Deterministic for a seed: positions from the counter-based RNG, the DEM bitwise thread-independent.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "granum/core/vec3.hpp"
#include "granum/generate/size_distribution.hpp"
#include "granum/state/material.hpp"

namespace granum::generate {

struct GranuleSpec {
  real_t diameter = 2e-3;                 // D, container diameter [m]
  real_t porosity = 0.4;                  // target phi [-], in (0, 1)
  std::size_t count = 0;                  // N primaries; 0: drawn from `sizes` until the solid volume is reached
  std::optional<SizeDistribution> sizes;  // primary diameters (shape); none: N equal primaries
  std::uint64_t seed = 1;
  // The primaries' material for the build: density [kg/m^3], k_n [N/m] (linear spring), e_n.
  // Its mu is replaced by the growth friction. k_n = 0: 1e4 N/m.
  state::Material material = default_material();
  real_t growth_friction = 0.5;  // mu_g at the start of growth [-], halved at each jam
  real_t gap_tolerance = 0.01;   // bond candidates: gap <= gap_tolerance * min(r_i, r_j) [-]
  real_t overlap_bound = 1e-3;   // the mean overlap / min(r_i, r_j) at the end must be below [-]
  real_t initial_scale = 0.7;    // s0, radii at insertion / final radii [-]
  real_t growth_step = 0.01;     // relative radius increment per growth step [-]
  real_t growth_overlap = 0.01;  // the mean overlap / min radius each growth step relaxes to [-]
  real_t local_damping = 0.7;    // PFC local damping during the build [-]
  // relaxation end: E_kin per primary below ke_tolerance * 0.5 k_n (overlap_bound r_min)^2 [-]
  real_t ke_tolerance = 1e-2;
  std::int64_t max_steps = 2000000;             // time steps in all, then the build fails [-]
  std::size_t parallel_min = 4096;              // as SimulationConfig::parallel_min (tests set 0)
  bool strict = true;                           // unreachable target: throw InputError; false: return with warnings
  std::function<void(const std::string&)> log;  // progress lines (each growth step, jam), if set

  static state::Material default_material();
};

struct Granule {
  GranuleSpec spec;
  std::vector<ident_t> id;                   // 0 .. N-1
  std::vector<Vec3> x;                       // centres [m], container centre at the origin
  std::vector<real_t> radius;                // [m]
  real_t porosity = 0;                       // 1 - V_grains / V_sphere [-]
  real_t porosity_lens_corrected = 0;        // the same with the overlap lenses counted once [-]
  real_t coordination = 0;                   // 2 touching pairs / N (walls not counted) [-]
  std::int64_t contacts = 0;                 // touching pairs
  std::int64_t bond_pairs = 0;               // pairs with gap <= gap_tolerance min(r_i, r_j)
  real_t bond_coordination = 0;              // 2 bond_pairs / N [-]
  std::int64_t isolated = 0;                 // primaries with no bond pair
  real_t max_overlap = 0, mean_overlap = 0;  // over touching pairs and the wall, / min radius [-]
  real_t final_friction = 0;                 // mu_g when the growth ended [-]
  int jams = 0;                              // times the growth jammed and mu_g was halved
  std::int64_t steps = 0;                    // DEM steps of the build
  real_t dt = 0;                             // their time step [s]
  real_t wall_time = 0;                      // [s]
  std::vector<std::string> warnings;
};

// Builds the granule; throws granum::InputError naming the spec field for bad or unreachable input.
Granule build_granule(const GranuleSpec& spec);

// Pairs (i < j, indices into x/r) with |x_i - x_j| - r_i - r_j <= tol * min(r_i, r_j), sorted.
std::vector<std::pair<std::size_t, std::size_t>> gap_pairs(const std::vector<Vec3>& x, const std::vector<real_t>& r,
                                                           real_t tol);

}  // namespace granum::generate
