// Thread-count independence (ARCHITECTURE.md): a pour of 1000 polydisperse spheres into a box of
// five planes (floor and four sides), Hertz-Mindlin + cdt, mu 0.5, e 0.5, over 10,000 steps, run
// on one and on two OpenMP threads, must end in bitwise identical positions, velocities and spins
// (compared by id with memcmp), the one-thread run with the scalar contact loop and the two-thread
// run with the vectorised one. The reference is the one-thread run itself: any reduction whose
// order depends on the thread count would show up as a last-bit difference that then grows.
// Likewise the rebuild timing and the store order: the same pour with a quarter of the default
// skin (about four times the rebuilds) and the store sorted by cell at every rebuild.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "granum/core/rng.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {

constexpr real_t L = 0.03;  // box side [m]
constexpr int N = 1000;

struct Final {
  std::vector<Vec3> x, v, w;
  std::int64_t max_contacts = 0, wall_contacts = 0, rebuilds = 0;
};

Final pour(int threads, bool simd, real_t skin = 0, int reorder_every = 20) {
  omp_set_num_threads(threads);
  state::MaterialTable mt;
  mt.add(test::material(5e7, 0.3, 2500, 0.5, 0.5, 0.05));
  mt.add(test::rigid(0.5, 0.5, 0.05));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("hertz_mindlin");
  cfg.dt = 1e-5;         // 0.26 of the Rayleigh step of the smallest grain (R = 1 mm)
  cfg.parallel_min = 0;  // every loop really runs on `threads` threads, however small
  cfg.simd = simd;
  cfg.skin = skin;
  cfg.reorder_every = reorder_every;
  sim::Simulation s(mt, cfg);
  s.add_wall(test::plane({0, 0, 0}, {0, 0, 1}));
  s.add_wall(test::plane({0, 0, 0}, {1, 0, 0}));
  s.add_wall(test::plane({L, 0, 0}, {-1, 0, 0}));
  s.add_wall(test::plane({0, 0, 0}, {0, 1, 0}));
  s.add_wall(test::plane({0, L, 0}, {0, -1, 0}));

  // Random non-overlapping placement in [R, L-R]^2 x [R, 0.1 m], radii 1..2 mm, random velocity
  // (downward bias) and spin, so that grains collide from the first steps on.
  CounterRng rng{42, 1, 0};
  std::vector<Vec3> xs;
  std::vector<real_t> rs;
  while (static_cast<int>(xs.size()) < N) {
    const real_t r = rng.uniform(1e-3, 2e-3);
    const Vec3 x{rng.uniform(r, L - r), rng.uniform(r, L - r), rng.uniform(r, 0.1)};
    bool free = true;
    for (std::size_t k = 0; k < xs.size() && free; ++k) free = norm(x - xs[k]) > r + rs[k];
    if (!free) continue;
    xs.push_back(x);
    rs.push_back(r);
    const Vec3 v{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-1.0, 0.2)};
    const Vec3 w{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
    s.add_particle({static_cast<ident_t>(xs.size() - 1), r, 0, x, v, w});
  }

  Final out;
  for (int k = 0; k < 10000; ++k) {
    s.step();
    if (k % 100 == 0) {
      out.max_contacts = std::max(out.max_contacts, s.contact_count());
      out.wall_contacts = std::max(out.wall_contacts, s.wall_contact_count());
    }
  }
  out.rebuilds = s.diagnostics().rebuilds;
  const auto& p = s.particles();
  for (ident_t id = 0; id < N; ++id) {
    const auto sl = static_cast<std::size_t>(p.slot_of(id));
    out.x.push_back(p.x[sl]);
    out.v.push_back(p.v[sl]);
    out.w.push_back(p.omega[sl]);
  }
  return out;
}

// Grains whose position, velocity or spin differ in any bit between two runs.
int differing(const Final& a, const Final& b) {
  int differ = 0;
  for (int k = 0; k < N; ++k) {
    const auto u = static_cast<std::size_t>(k);
    differ += std::memcmp(&a.x[u], &b.x[u], sizeof(Vec3)) != 0 || std::memcmp(&a.v[u], &b.v[u], sizeof(Vec3)) != 0 ||
              std::memcmp(&a.w[u], &b.w[u], sizeof(Vec3)) != 0;
  }
  return differ;
}

// The two-thread run also uses the vectorised pair kernel (sim/pair_kernel_simd.hpp), the
// one-thread run the scalar loop: both must give the same bits.
TEST(ThreadCount, PourIsBitwiseIdenticalOnOneAndTwoThreads) {
  const Final a = pour(1, false);
  const Final b = pour(2, true);
  omp_set_num_threads(2);
  std::printf("[threads] pour: up to %lld grain contacts and %lld wall contacts, %lld neighbour rebuilds\n",
              static_cast<long long>(a.max_contacts), static_cast<long long>(a.wall_contacts),
              static_cast<long long>(a.rebuilds));
  EXPECT_GT(a.max_contacts, 100);  // the pour did collide
  EXPECT_GT(a.wall_contacts, 10);
  EXPECT_GT(a.rebuilds, 5);
  const int differ = differing(a, b);
  EXPECT_EQ(differ, 0) << differ << " of " << N << " grains differ between 1 and 2 threads";
}

// The rows' histories are carried across rebuilds by id and the sums go in id order, so neither
// when the list is rebuilt nor where a grain sits in the store may change a bit.
TEST(ThreadCount, PourIsBitwiseIdenticalForAnySkinAndStoreOrder) {
  const Final a = pour(1, true);              // skin 0.2 R_min = 0.2 mm, sorted every 20 rebuilds
  const Final b = pour(1, true, 0.05e-3, 1);  // a quarter of it, sorted at every rebuild
  std::printf("[threads] pour: %lld rebuilds with the default skin, %lld with a quarter of it\n",
              static_cast<long long>(a.rebuilds), static_cast<long long>(b.rebuilds));
  EXPECT_GT(b.rebuilds, 2 * a.rebuilds);  // the rebuilds did come at other steps
  const int differ = differing(a, b);
  EXPECT_EQ(differ, 0) << differ << " of " << N << " grains differ between the two skins";
}

}  // namespace
