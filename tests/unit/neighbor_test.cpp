// The cell list must find exactly the brute-force pair set (Cabana's neighbour unit test idea),
// on random polydisperse sets with diameter ratio 3, before and after random moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "granum/core/rng.hpp"
#include "granum/neighbor/neighbor_list.hpp"

using namespace granum;

namespace {

std::vector<std::pair<ident_t, ident_t>> cell_pairs(const state::ParticleStore& p, const Domain& d, real_t skin) {
  neighbor::CellList cl;
  neighbor::PairList pl;
  cl.build(p, d, skin, pl);
  std::vector<std::pair<ident_t, ident_t>> out;
  for (std::size_t k = 0; k < pl.size(); ++k) {
    const ident_t a = p.id[static_cast<std::size_t>(pl.i[k])], b = p.id[static_cast<std::size_t>(pl.j[k])];
    EXPECT_LT(a, b);
    out.emplace_back(a, b);
  }
  std::sort(out.begin(), out.end());
  EXPECT_TRUE(std::adjacent_find(out.begin(), out.end()) == out.end()) << "duplicate pair";
  return out;
}

void check(bool periodic) {
  const int n = 10000;
  const real_t L = 0.06;  // solid fraction about 0.3 for radii 0.5 ... 1.5 mm
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = {L, L, L};
  d.periodic[0] = d.periodic[1] = periodic;
  state::ParticleStore p;
  for (int k = 0; k < n; ++k) {
    const auto u = static_cast<std::uint64_t>(k);
    const real_t r = 0.5e-3 + 1.0e-3 * uniform01(1, 0, u);
    p.add({-1, r, 0, {L * uniform01(1, 1, u), L * uniform01(1, 2, u), L * uniform01(1, 3, u)}, {}, {}}, 1000);
  }
  const real_t skin = 0.2e-3;
  EXPECT_EQ(cell_pairs(p, d, skin), neighbor::brute_force_pairs(p, d, skin));
  for (int round = 0; round < 5; ++round) {
    for (int k = 0; k < n; ++k) {
      const auto u = static_cast<std::uint64_t>(k + n * (round + 1));
      Vec3 dx{uniform01(2, 1, u) - 0.5, uniform01(2, 2, u) - 0.5, uniform01(2, 3, u) - 0.5};
      p.x[static_cast<std::size_t>(k)] += 4e-3 * dx;
      d.wrap(p.x[static_cast<std::size_t>(k)]);
    }
    // reorder the store too: the pair set must not depend on it
    std::vector<index_t> order(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) order[static_cast<std::size_t>(k)] = (k * 7919) % n;
    p.permute(order);
    EXPECT_EQ(cell_pairs(p, d, skin), neighbor::brute_force_pairs(p, d, skin)) << "round " << round;
  }
}

TEST(CellList, MatchesBruteForcePolydisperse) { check(false); }
TEST(CellList, MatchesBruteForcePeriodic) { check(true); }

}  // namespace

// Grains at huge coordinates (a CSV with x = 1e300, or -1.7e308 and 1.7e308, whose extent
// overflows to inf) once overflowed the int cell count: the cell list must still find exactly the
// brute-force pairs (here the two touching grains near the origin and the two near 1e300).
TEST(CellList, HugeCoordinatesMatchBruteForce) {
  for (const real_t far : {1e12, 1e300, 1.7e308}) {
    state::ParticleStore p;
    const std::vector<Vec3> xs{{0, 0, 0},      {0.0019, 0, 0}, {far, 0, 0}, {-far, 0, 0},
                               {0, far, -far}, {0.01, 0, 0},   {0, 0, far}};
    for (const Vec3& x : xs) {
      state::ParticleInit init;
      init.x = x;
      init.radius = 0.001;
      p.add(init, 2500);
    }
    state::ParticleInit twin;  // touches the grain at (far, 0, 0) when far is exact enough
    twin.x = {far, 0, 0.0015};
    twin.radius = 0.001;
    p.add(twin, 2500);
    Domain d;
    d.lo = {-1e300, -1e300, -1e300};
    d.hi = {1e300, 1e300, 1e300};
    const auto ref = neighbor::brute_force_pairs(p, d, 1e-4);
    EXPECT_EQ(cell_pairs(p, d, 1e-4), ref) << "far = " << far;
    EXPECT_GE(ref.size(), 2u);
  }
}

// Periodic boxes only a little longer than twice the interaction range (2 R_max + skin = 2.2 mm):
// 4.5 to 8 mm, periodic along one, two or three axes, where a grain pairs through its own images
// and, along the shortest, two of a pair's images lie within two cell edges: each pair is still
// listed once, through its minimum image.
TEST(CellList, ShortPeriodicBoxesMatchBruteForce) {
  int round = 0;
  for (const real_t L : {4.5e-3, 5.3e-3, 6.1e-3, 8e-3})
    for (int axes = 1; axes <= 3; ++axes) {
      Domain d;
      d.lo = {0, 0, 0};
      d.hi = {L, L * 1.1, L * 1.2};
      for (int a = 0; a < axes; ++a) d.periodic[a] = true;
      state::ParticleStore p;
      const int n = static_cast<int>(60 * (L / 4.5e-3) * (L / 4.5e-3) * (L / 4.5e-3));
      for (int k = 0; k < n; ++k) {
        const auto u = static_cast<std::uint64_t>(k + 1000 * round);
        const real_t r = 0.5e-3 + 0.5e-3 * uniform01(3, 0, u);
        p.add(
            {-1, r, 0, {d.hi.x * uniform01(3, 1, u), d.hi.y * uniform01(3, 2, u), d.hi.z * uniform01(3, 3, u)}, {}, {}},
            1000);
      }
      const real_t skin = 0.2e-3;
      const auto ref = neighbor::brute_force_pairs(p, d, skin);
      EXPECT_EQ(cell_pairs(p, d, skin), ref) << "L = " << L << ", " << axes << " periodic axes";
      EXPECT_GT(ref.size(), static_cast<std::size_t>(n)) << "too few pairs to test anything";
      ++round;
    }
}

// The images of one grain at a corner of a box periodic along x, y and z: 7 (3 faces, 3 edges, the
// opposite corner); in the middle of a face, 1; deep inside, none. Its pairs with a grain at each
// other corner are found through them.
TEST(CellList, AGrainAtACornerHasSevenImages) {
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = {0.01, 0.01, 0.01};
  d.periodic[0] = d.periodic[1] = d.periodic[2] = true;
  auto images = [&](const std::vector<Vec3>& xs) {
    state::ParticleStore p;
    for (const Vec3& x : xs) p.add({-1, 0.5e-3, 0, x, {}, {}}, 1000);
    neighbor::CellList cl;
    neighbor::PairList pl;
    cl.build(p, d, 0.1e-3, pl);
    return std::pair{cl.images(), pl.size()};
  };
  EXPECT_EQ(images({{0.0002, 0.0002, 0.0002}}).first, 7u);
  EXPECT_EQ(images({{0.0002, 0.005, 0.005}}).first, 1u);
  EXPECT_EQ(images({{0.005, 0.005, 0.005}}).first, 0u);
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k)
    corners.push_back({k & 1 ? 0.0097 : 0.0003, k & 2 ? 0.0097 : 0.0003, k & 4 ? 0.0097 : 0.0003});
  const auto [n_images, pairs] = images(corners);
  EXPECT_EQ(n_images, 8u * 7u);
  EXPECT_EQ(pairs, 28u) << "the 8 corner grains are all within 2 R + skin of each other through the seams";
}
