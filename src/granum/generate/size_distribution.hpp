// Grain size distributions, sampled by number from a seeded counter-based RNG.
//
// A distribution is given by mass (sieve curves, mass proportions of fractions) or by number; the
// sampler always draws grain diameters by number. For a mass density f_m(d) the number density is
//   f_n(d) = f_m(d) d^-3 / integral(f_m(s) s^-3 ds)
// because a grain of diameter d carries mass proportional to d^3.
// Kinds:
//   uniform_number   d uniform in [d_min, d_max] by number
//   uniform_volume   d uniform in [d_min, d_max] by mass (volume) fraction
//   sieve            passing mass fraction P(d) at sieve sizes d_k, linear between them
//   mixture          fractions [d_min_k, d_max_k], each uniform by mass, in given mass proportions
// The number CDF is tabulated on a fine grid once (2048 points per segment) and inverted by
// bisection, so sampling costs O(log n) and needs no rejection loop.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "granum/core/types.hpp"

namespace granum::generate {

struct Fraction {
  real_t d_min = 0, d_max = 0;  // [m]
  real_t mass_share = 1;        // [-], normalised over all fractions
};

class SizeDistribution {
 public:
  static SizeDistribution uniform_number(real_t d_min, real_t d_max);
  static SizeDistribution uniform_volume(real_t d_min, real_t d_max);
  // sizes [m] increasing, passing fractions [-] non-decreasing from 0 to 1
  static SizeDistribution sieve(const std::vector<real_t>& sizes, const std::vector<real_t>& passing);
  static SizeDistribution mixture(const std::vector<Fraction>& fractions);

  // Diameter [m] for a uniform number u in [0, 1).
  real_t diameter(real_t u) const;
  real_t d_min() const { return grid_.front(); }
  real_t d_max() const { return grid_.back(); }
  // Passing mass fraction P(d) of the requested distribution.
  real_t passing_mass(real_t d) const;
  // Number-weighted mean of d^3 [m^3], for the expected grain count of a target volume.
  real_t mean_d3() const { return mean_d3_; }

 private:
  void tabulate();
  std::vector<real_t> grid_;      // diameters, increasing
  std::vector<real_t> mass_pdf_;  // f_m on the grid (unnormalised)
  std::vector<real_t> num_cdf_;   // number CDF on the grid, 0 .. 1
  std::vector<real_t> mass_cdf_;  // mass CDF on the grid, 0 .. 1
  real_t mean_d3_ = 0;
};

// Diameters drawn until their total volume reaches target_volume [m^3] (the last grain is kept
// only when that brings the total closer to the target). stream separates independent draws.
std::vector<real_t> draw_to_volume(const SizeDistribution& dist, real_t target_volume, std::uint64_t seed,
                                   std::uint64_t stream);
std::vector<real_t> draw_count(const SizeDistribution& dist, std::size_t n, std::uint64_t seed, std::uint64_t stream);

// The realised distribution of a sample, for the report next to the requested one: passing mass
// fraction at each of the given sizes.
std::vector<real_t> realised_passing(const std::vector<real_t>& diameters, const std::vector<real_t>& sizes);

}  // namespace granum::generate
