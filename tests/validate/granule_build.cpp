// Long granule builds (label validate, not in make test): D = 2 mm, porosity 0.4, 2,000 and 22,000
// primaries. Reports the build time and the granule's figures; asserts the target porosity, the
// overlap bound, all primaries inside the sphere and few without a bond partner.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "granum/generate/granule.hpp"

using namespace granum;
using namespace granum::generate;

namespace {
void build_and_check(std::size_t n) {
  GranuleSpec s;
  s.diameter = 2e-3;
  s.porosity = 0.4;
  s.count = n;
  s.seed = 1;
  if (std::getenv("GRANUM_GRANULE_LOG")) s.log = [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); };
  const Granule g = build_granule(s);
  std::printf(
      "granule N %zu D %.3g m: porosity %.4f (target %.2f, lens-corrected %.6f) Z %.2f bond pairs %lld "
      "(Z_b %.2f, gap tol %.3g) isolated %lld overlap mean %.2e max %.2e mu_end %.3g jams %d steps %lld dt "
      "%.3g s wall %.1f s\n",
      g.x.size(), s.diameter, g.porosity, s.porosity, g.porosity_lens_corrected, g.coordination,
      static_cast<long long>(g.bond_pairs), g.bond_coordination, s.gap_tolerance, static_cast<long long>(g.isolated),
      g.mean_overlap, g.max_overlap, g.final_friction, g.jams, static_cast<long long>(g.steps), g.dt, g.wall_time);
  for (const auto& w : g.warnings) std::printf("  warning: %s\n", w.c_str());
  EXPECT_NEAR(g.porosity, 0.4, 0.01);
  EXPECT_LT(g.mean_overlap, s.overlap_bound);
  for (std::size_t k = 0; k < g.x.size(); ++k) EXPECT_LE(norm(g.x[k]) + g.radius[k], 1e-3 * (1 + 1e-3));
  EXPECT_LT(g.isolated, static_cast<std::int64_t>(0.05 * n));
}
}  // namespace

TEST(GranuleBuild, TwoThousand) { build_and_check(2000); }
TEST(GranuleBuild, TwentyTwoThousand) { build_and_check(22000); }
