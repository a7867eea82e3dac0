// Granule builder (generate/granule.hpp): a ~500-primary granule at its target porosity with all
// primaries inside the sphere, overlaps below the bound, the bond-pair count equal to a brute-force
// count, bitwise the same on 1 and 2 threads, different for another seed; unreachable targets are
// reported.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "granum/core/error.hpp"
#include "granum/generate/granule.hpp"

using namespace granum;
using namespace granum::generate;

namespace {
GranuleSpec small_spec(real_t porosity, std::uint64_t seed = 7) {
  GranuleSpec s;
  s.diameter = 2e-3;
  s.count = 500;
  s.porosity = porosity;
  s.seed = seed;
  s.parallel_min = 0;  // the threaded paths, also for 500 primaries
  return s;
}

std::int64_t brute_pairs(const Granule& g, real_t tol) {
  std::int64_t c = 0;
  for (std::size_t i = 0; i < g.x.size(); ++i)
    for (std::size_t j = i + 1; j < g.x.size(); ++j)
      c += norm(g.x[i] - g.x[j]) - g.radius[i] - g.radius[j] <= tol * std::min(g.radius[i], g.radius[j]);
  return c;
}

void print(const char* what, const Granule& g) {
  std::printf(
      "%s: N %zu porosity %.4f (lens-corrected %.6f) Z %.2f bonds %lld (Z_b %.2f) isolated %lld overlap mean "
      "%.2e max %.2e mu_end %.3g jams %d steps %lld wall %.2f s\n",
      what, g.x.size(), g.porosity, g.porosity_lens_corrected, g.coordination, static_cast<long long>(g.bond_pairs),
      g.bond_coordination, static_cast<long long>(g.isolated), g.mean_overlap, g.max_overlap, g.final_friction, g.jams,
      static_cast<long long>(g.steps), g.wall_time);
}
}  // namespace

TEST(Granule, ReachesTargetPorosityInsideTheSphere) {
  const GranuleSpec spec = small_spec(0.45);
  omp_set_num_threads(1);
  const Granule g = build_granule(spec);
  print("500, phi 0.45", g);
  ASSERT_EQ(g.x.size(), 500u);
  // porosity from the primaries themselves: 1 - sum (4/3) pi r^3 / ((pi/6) D^3)
  real_t v = 0;
  for (real_t r : g.radius) v += 4.0 / 3.0 * pi * r * r * r;
  const real_t phi = 1 - v / (pi / 6 * 8e-9);
  EXPECT_NEAR(phi, 0.45, 0.01);
  EXPECT_NEAR(g.porosity, phi, 1e-12);
  // all inside the sphere, up to the overlap bound with the wall
  for (std::size_t k = 0; k < g.x.size(); ++k)
    EXPECT_LE(norm(g.x[k]) + g.radius[k], 1e-3 + spec.overlap_bound * g.radius[k]) << k;
  // overlaps from the positions, brute force: the mean below the bound, none above 10 times it
  real_t sum = 0, worst = 0;
  int n = 0;
  for (std::size_t i = 0; i < g.x.size(); ++i)
    for (std::size_t j = i + 1; j < g.x.size(); ++j) {
      const real_t d = g.radius[i] + g.radius[j] - norm(g.x[i] - g.x[j]);
      if (d > 0) sum += d / std::min(g.radius[i], g.radius[j]), worst = std::max(worst, d / g.radius[i]), ++n;
    }
  ASSERT_GT(n, 0);
  EXPECT_LT(sum / n, spec.overlap_bound * 1.5);  // pairs only here; the builder's mean includes the wall
  EXPECT_LT(worst, 10 * spec.overlap_bound);
  EXPECT_NEAR(g.coordination, 2.0 * n / 500, 1e-12);
  // the future bonds: pairs within the gap tolerance, brute force
  EXPECT_EQ(g.bond_pairs, brute_pairs(g, spec.gap_tolerance));
  // a connected granule: nearly every primary has a bond partner, and the mean bond count is at
  // least the 3 of a loose frictional packing
  EXPECT_LT(g.isolated, 25);
  EXPECT_GT(g.bond_coordination, 3.0);

  // same seed on 2 threads: bitwise the same granule
  omp_set_num_threads(2);
  const Granule g2 = build_granule(spec);
  ASSERT_EQ(g2.x.size(), g.x.size());
  for (std::size_t k = 0; k < g.x.size(); ++k) {
    EXPECT_EQ(g2.x[k].x, g.x[k].x);
    EXPECT_EQ(g2.x[k].y, g.x[k].y);
    EXPECT_EQ(g2.x[k].z, g.x[k].z);
    EXPECT_EQ(g2.radius[k], g.radius[k]);
  }
  EXPECT_EQ(g2.steps, g.steps);
  // another seed: another granule
  const Granule g3 = build_granule(small_spec(0.45, 8));
  int same = 0;
  for (std::size_t k = 0; k < g.x.size(); ++k) same += g3.x[k].x == g.x[k].x;
  EXPECT_EQ(same, 0);
}

TEST(Granule, TooDenseTargetIsReported) {
  // 500 frictionless spheres cannot fill 75 % of a sphere (random close packing is about 64 %)
  const GranuleSpec spec = small_spec(0.25);
  try {
    build_granule(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("porosity = 0.25"), std::string::npos) << m;
    EXPECT_NE(m.find("jam"), std::string::npos) << m;
  }
}

TEST(Granule, BadSpecNamesTheKey) {
  GranuleSpec s = small_spec(0.4);
  s.porosity = 1.2;
  EXPECT_THROW(build_granule(s), InputError);
  s = small_spec(0.4);
  s.count = 1;
  try {
    build_granule(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("count = 1"), std::string::npos) << e.what();
  }
}

TEST(GapPairs, MatchesBruteForceOnALattice) {
  // a simple cubic lattice of spacing 2r(1 + 0.005): with tol 0.02 each interior sphere has 6
  // bond partners, with tol 0.001 none
  std::vector<Vec3> x;
  std::vector<real_t> r;
  const real_t a = 2e-3 * 1.005;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) x.push_back({i * a, j * a, k * a}), r.push_back(1e-3);
  EXPECT_EQ(gap_pairs(x, r, 0.02).size(), 3u * 5 * 5 * 4);
  EXPECT_EQ(gap_pairs(x, r, 0.001).size(), 0u);
}

TEST(Granule, SizeDistributionAndPorosityGiveTheCount) {
  // primaries uniform by volume in [d, 1.5 d] drawn until the solid volume (1 - phi) pi D^3 / 6:
  // the realised solid volume is exact, the size ratio kept, the count near V_solid / E[V]
  GranuleSpec s = small_spec(0.45);
  s.count = 0;
  const real_t d = 0.16e-3;
  s.sizes = SizeDistribution::uniform_volume(d, 1.5 * d);
  const Granule g = build_granule(s);
  print("polydisperse, phi 0.45", g);
  real_t v = 0, r_min = 1, r_max = 0;
  for (real_t r : g.radius) v += 4.0 / 3.0 * pi * r * r * r, r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  EXPECT_NEAR(v / (0.55 * pi / 6 * 8e-9), 1.0, 1e-12);
  EXPECT_LE(r_max / r_min, 1.5 * (1 + 1e-9));
  const real_t expect = 0.55 * 8e-9 / s.sizes->mean_d3();
  EXPECT_NEAR(static_cast<real_t>(g.x.size()), expect, 0.1 * expect);
  EXPECT_NEAR(g.porosity, 0.45, 1e-12);
  EXPECT_EQ(g.bond_pairs, brute_pairs(g, s.gap_tolerance));
}
