// Size distributions against their defining integrals, and overlap-free insertion checked by
// brute force.
#include <gtest/gtest.h>

#include <cmath>

#include "granum/generate/insertion.hpp"
#include "granum/generate/size_distribution.hpp"

using namespace granum;
using namespace granum::generate;

TEST(SizeDistribution, UniformByNumberHasUniformQuantiles) {
  const auto s = SizeDistribution::uniform_number(1e-3, 3e-3);
  for (real_t u : {0.1, 0.25, 0.5, 0.9}) EXPECT_NEAR(s.diameter(u), 1e-3 + 2e-3 * u, 1e-9);
}

TEST(SizeDistribution, UniformByVolumeMassFractions) {
  // Uniform by mass on [1, 3] mm: P(d) = (d - 1)/2. A large sample's mass fractions must match.
  const auto s = SizeDistribution::uniform_volume(1e-3, 3e-3);
  const auto d = draw_count(s, 400000, 42, 0);
  const auto p = realised_passing(d, {1.5e-3, 2e-3, 2.5e-3});
  EXPECT_NEAR(p[0], 0.25, 0.005);
  EXPECT_NEAR(p[1], 0.50, 0.005);
  EXPECT_NEAR(p[2], 0.75, 0.005);
  // number density ~ d^-3: fraction by number below 2 mm = (1 - 1/4)/(1 - 1/9) * ... computed:
  // F_n(d) = (1/d_min^2 - 1/d^2) / (1/d_min^2 - 1/d_max^2)
  std::size_t below = 0;
  for (real_t x : d) below += x < 2e-3;
  const real_t fn = (1.0 - 0.25) / (1.0 - 1.0 / 9.0);
  EXPECT_NEAR(static_cast<real_t>(below) / d.size(), fn, 0.003);
}

TEST(SizeDistribution, SieveCurveInterpolatesPassing) {
  const auto s = SizeDistribution::sieve({0.3e-3, 0.6e-3, 1.18e-3}, {0.0, 0.4, 1.0});
  EXPECT_NEAR(s.passing_mass(0.45e-3), 0.2, 1e-3);
  EXPECT_NEAR(s.passing_mass(0.6e-3), 0.4, 1e-3);
  EXPECT_NEAR(s.passing_mass(0.89e-3), 0.7, 1e-3);
  const auto d = draw_count(s, 300000, 1, 2);
  const auto p = realised_passing(d, {0.45e-3, 0.6e-3, 0.89e-3});
  EXPECT_NEAR(p[0], 0.2, 0.006);
  EXPECT_NEAR(p[1], 0.4, 0.006);
  EXPECT_NEAR(p[2], 0.7, 0.006);
}

TEST(SizeDistribution, MixtureInEqualMassParts) {
  // Three fractions in equal mass proportions (the sand paper's Sample 4 idea).
  const auto s = SizeDistribution::mixture({{0.3e-3, 0.425e-3, 1}, {0.425e-3, 0.6e-3, 1}, {0.6e-3, 1.18e-3, 1}});
  const auto d = draw_count(s, 300000, 3, 0);
  const auto p = realised_passing(d, {0.425e-3, 0.6e-3});
  EXPECT_NEAR(p[0], 1.0 / 3.0, 0.008);
  EXPECT_NEAR(p[1], 2.0 / 3.0, 0.008);
}

TEST(SizeDistribution, DrawToVolumeHitsTarget) {
  const auto s = SizeDistribution::uniform_number(0.6e-3, 1.16e-3);
  const real_t target = 0.2257e-6;  // the sand paper's Sample 1 grain volume [m^3]
  const auto d = draw_to_volume(s, target, 7, 0);
  real_t v = 0;
  for (real_t x : d) v += pi / 6 * x * x * x;
  EXPECT_NEAR(v / target, 1.0, pi / 6 * std::pow(1.16e-3, 3) / target);  // within one grain
  // expected count from the number-mean of d^3: N = V / (pi/6 <d^3>), about 549 in the paper
  EXPECT_NEAR(static_cast<real_t>(d.size()), target / (pi / 6 * s.mean_d3()), 3 * std::sqrt(549.0));
  EXPECT_EQ(d, draw_to_volume(s, target, 7, 0));  // reproducible
}

TEST(Insertion, NoOverlapsInCylinder) {
  state::ParticleStore existing;
  const auto s = SizeDistribution::uniform_number(0.6e-3, 1.16e-3);
  const auto d = draw_count(s, 600, 5, 0);
  Region reg;
  reg.kind = Region::Kind::cylinder;
  reg.radius = 5e-3;
  reg.height = 20e-3;
  std::uint64_t counter = 0;
  const auto placed = place_random(existing, reg, d, 1e-6, 9, 1, counter);
  EXPECT_EQ(placed.x.size() + placed.left_over.size(), d.size());
  EXPECT_GT(placed.x.size(), 500u);
  for (std::size_t a = 0; a < placed.x.size(); ++a) {
    const real_t ra = placed.diameter[a] / 2;
    EXPECT_LE(std::hypot(placed.x[a].x, placed.x[a].y) + ra, reg.radius);
    EXPECT_GE(placed.x[a].z - ra, 0);
    EXPECT_LE(placed.x[a].z + ra, reg.height);
    for (std::size_t b = a + 1; b < placed.x.size(); ++b)
      EXPECT_GE(norm(placed.x[a] - placed.x[b]), ra + placed.diameter[b] / 2);
  }
}
