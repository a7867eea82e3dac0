// Random sequential insertion of spheres without overlap into a region (a vertical cylinder, an
// axis-aligned box or a sphere), around grains already present. Grains that find no free place after
// max_attempts tries are returned as left over, for a later batch once the earlier ones have
// fallen (pouring). Positions come from the counter-based RNG keyed by (seed, stream, counter),
// so a batch is the same whatever the thread count.
#pragma once
#include <cstdint>
#include <vector>

#include "granum/core/vec3.hpp"
#include "granum/state/particle_store.hpp"

namespace granum::generate {

struct Region {
  enum class Kind { box, cylinder, sphere } kind = Kind::box;
  Vec3 lo{}, hi{};    // box [m]
  Vec3 center{};      // cylinder: axis point at the bottom of the region (axis along +z); sphere: centre [m]
  real_t radius = 0;  // cylinder or sphere radius [m]
  real_t height = 0;  // cylinder height [m]
};

struct Placed {
  std::vector<Vec3> x;            // centres of the placed grains [m]
  std::vector<real_t> diameter;   // their diameters [m]
  std::vector<real_t> left_over;  // diameters that did not fit
};

// gap: minimum clearance kept between grains and to the region boundary [m].
Placed place_random(const state::ParticleStore& existing, const Region& region, const std::vector<real_t>& diameters,
                    real_t gap, std::uint64_t seed, std::uint64_t stream, std::uint64_t& counter,
                    int max_attempts = 2000);

}  // namespace granum::generate
