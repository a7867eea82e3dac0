// The vectorised pair kernel (sim/pair_kernel_simd.hpp) against the scalar row, bit for bit, on
// every instruction set this build compiled and this CPU runs (AVX-512, AVX2, SSE4, EMU128, ...).
// The reference is Law::evaluate on the same row, i.e. the scalar loop of contact_forces.cpp; the
// rows are random and drawn so that every branch the kernel turns into a mask is taken by some
// rows and not by others: apart / touching / coincident centres, history zero / in the plane / a
// little out of it (series) / far out of it (exact rescale), sticking / sliding, rolling free /
// capped / zero spin, limit_damping on pairs whose dashpot pulls, periodic images, two materials.
#include <gtest/gtest.h>

#include <hwy/targets.h>
#include <cstring>
#include <vector>

#include "granum/contact/contact_law.hpp"
#include "granum/core/rng.hpp"
#include "granum/sim/pair_kernel_simd.hpp"

using namespace granum;

namespace {

bool same(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

struct Rows {
  std::vector<index_t> i, j;
  std::vector<Vec3> x, v, w;
  std::vector<real_t> radius, mass, inv_inertia;
  std::vector<int> material;
  std::vector<state::PairParams> pairs;
  std::vector<Vec3> xi, f, t_i, t_j;
  std::vector<std::uint8_t> touching;
  Domain dom;
};

Rows random_rows(std::size_t m, std::uint64_t seed, bool uniform) {
  Rows s;
  CounterRng rng{seed, 7, 0};
  s.dom.lo = {0, 0, 0};
  s.dom.hi = {0.02, 0.02, 0.02};
  s.dom.periodic[0] = s.dom.periodic[1] = true;
  // two materials, the second pair with limit_damping and no rolling friction
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      state::PairParams p;
      p.E_eff = a + b == 0 ? 3.5e7 : 7e7;
      p.G_eff = p.E_eff / 2.6;
      p.mu = a + b == 1 ? 0.3 : 0.5;
      p.mu_roll = a + b == 2 ? 0 : 0.08;
      p.gamma = 0.9 + 0.3 * (a + b);
      p.limit_damping = a + b >= 1;
      s.pairs.push_back(p);
    }
  // every row is its own pair of grains 2r, 2r+1
  for (std::size_t r = 0; r < m; ++r) {
    const real_t ri = rng.uniform(0.5e-3, 1e-3), rj = rng.uniform(0.5e-3, 1e-3);
    const Vec3 xa{rng.uniform(0, 0.02), rng.uniform(0, 0.02), rng.uniform(0.005, 0.015)};
    Vec3 dir{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    dir = dir * (1.0 / norm(dir));
    const int kind = static_cast<int>(r % 8);
    const real_t gap = kind == 0 ? rng.uniform(0.0, 1e-4) : -rng.uniform(0.0, 0.05) * (ri + rj);
    Vec3 xb = kind == 1 && r % 16 == 1 ? xa : xa - (ri + rj + gap) * dir;  // some coincident centres
    for (int k = 0; k < 2; ++k)  // into the box: pairs across the periodic seam
      if (xb[k] < 0) xb[k] += 0.02;
    s.x.push_back(xa);
    s.x.push_back(xb);
    for (real_t rad : {ri, rj}) {
      const real_t mass = 2600 * 4.0 / 3.0 * pi * rad * rad * rad;
      s.radius.push_back(rad);
      s.mass.push_back(mass);
      s.inv_inertia.push_back(1.0 / (0.4 * mass * rad * rad));
    }
    const real_t vs = kind == 2 ? 1e-6 : 0.5;
    for (int k = 0; k < 2; ++k) {
      s.v.push_back({rng.uniform(-vs, vs), rng.uniform(-vs, vs), rng.uniform(-vs, vs)});
      const real_t ws = kind == 3 ? 0 : (kind == 4 ? 1e-3 : 100);
      s.w.push_back({rng.uniform(-ws, ws), rng.uniform(-ws, ws), rng.uniform(-ws, ws)});
    }
    s.material.push_back(uniform ? 1 : static_cast<int>(r % 3 == 0));
    s.material.push_back(uniform ? 1 : static_cast<int>(r % 5 == 0));
    s.i.push_back(static_cast<index_t>(2 * r));
    s.j.push_back(static_cast<index_t>(2 * r + 1));
    // history: zero, in the tangent plane, slightly or far out of it; small (stick) or large (slip)
    Vec3 h{};
    const int hk = static_cast<int>((r / 3) % 5);  // mixed within a vector of any width
    if (hk > 0) {
      Vec3 t = cross(dir, Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
      const real_t tilt = hk == 1 ? 0 : (hk == 2 ? 1e-10 : (hk == 3 ? 9e-4 : 0.5));
      t = t + tilt * norm(t) * dir;
      h = t * ((r % 3 == 0 ? 1e-4 : 1e-7) * ri / norm(t));
    }
    s.xi.push_back(h);
    const bool was = rng.uniform(0, 1) < 0.5 || hk > 0;
    s.touching.push_back(was);
    s.f.push_back(was ? Vec3{1, 2, 3} : Vec3{});  // stale values the kernel must overwrite
    s.t_i.push_back(Vec3{4, 5, 6});               // a buffer: what a previous chunk left
    s.t_j.push_back(was ? Vec3{7, 8, 9} : Vec3{});
  }
  return s;
}

// The scalar loop of Simulation::pair_forces for one row.
struct Branches {
  int sliding = 0, sticking = 0;
};

template <class Law>
void scalar_row(Rows& s, std::size_t r, real_t dt, real_t& ratio, Branches* b = nullptr) {
  const auto i = static_cast<std::size_t>(s.i[r]), j = static_cast<std::size_t>(s.j[r]);
  const Vec3 d = s.dom.separation(s.x[j], s.x[i]);
  const real_t dist2 = norm2(d);
  const real_t rs = s.radius[i] + s.radius[j];
  if (dist2 >= rs * rs || dist2 == 0) {
    s.t_i[r] = {};  // what the kernel leaves in a row that does not touch
    if (s.touching[r]) {
      s.touching[r] = 0;
      s.xi[r] = s.f[r] = s.t_i[r] = s.t_j[r] = {};
    }
    return;
  }
  const contact::ContactGeometry g =
      contact::pair_geometry(d, std::sqrt(dist2), s.radius[i], s.radius[j], s.mass[i], s.mass[j], s.inv_inertia[i],
                             s.inv_inertia[j], s.v[i], s.v[j], s.w[i], s.w[j]);
  const auto& pp = s.pairs[static_cast<std::size_t>(s.material[i] * 2 + s.material[j])];
  contact::ContactHistory h;
  h.xi = s.xi[r];
  const contact::ContactForce cf = Law::evaluate(g, pp, h, dt);
  s.xi[r] = h.xi;
  s.touching[r] = 1;
  s.f[r] = cf.f;
  s.t_i[r] = cf.t_i;
  s.t_j[r] = cf.t_j;
  ratio = std::max(ratio, g.delta / g.r_min);
  if (b) {  // |F_t| against mu |F_n|: at the cap the row slid
    const real_t fn = dot(cf.f, g.n);
    const real_t ft = norm(cf.f - fn * g.n);
    b->sliding += ft > (1 - 1e-9) * pp.mu * std::fabs(fn);
    b->sticking += ft < 0.99 * pp.mu * std::fabs(fn);
  }
}

// R, m, 1/I of each grain side by side (PairKernelRows::props)
std::vector<real_t> props_of(const std::vector<real_t>& r, const std::vector<real_t>& m,
                             const std::vector<real_t>& ii) {
  std::vector<real_t> p;
  for (std::size_t k = 0; k < r.size(); ++k) p.insert(p.end(), {r[k], m[k], ii[k]});
  return p;
}

sim::PairKernelRows view(Rows& s, const std::vector<real_t>& table, real_t dt, bool uniform) {
  sim::PairKernelRows a;
  a.i = s.i.data();
  a.j = s.j.data();
  a.mass = s.mass.data();
  a.x = s.x.data();
  a.v = s.v.data();
  a.omega = s.w.data();
  a.radius = s.radius.data();
  a.inv_inertia = s.inv_inertia.data();
  a.material = s.material.data();
  a.n_materials = 2;
  a.uniform_pair = uniform ? 3 : -1;  // materials (1, 1)
  a.pair_table = table.data();
  a.xi = s.xi.data();
  a.f = s.f.data();
  a.t_i = s.t_i.data();
  a.t_j = s.t_j.data();
  a.touching = s.touching.data();
  a.dt = dt;
  a.dom = s.dom;
  return a;
}

template <class Law>
void check_law(sim::SimdPairLaw law, const char* name) {
  constexpr std::size_t m = 4001;  // not a multiple of any width: the last vector overlaps
  constexpr real_t dt = 2e-6;
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (std::int64_t target : targets)
    for (int variant = 0; variant < 3; ++variant) {
      // two materials; one material; one material with the grains' R, m, 1/I side by side (props)
      const bool uniform = variant > 0, with_props = variant == 2;
      hwy::SetSupportedTargetsForTest(target);
      Rows ref = random_rows(m, 99, uniform), vec = random_rows(m, 99, uniform);
      const std::vector<real_t> table = sim::simd_pair_table(vec.pairs);
      const std::vector<real_t> props = props_of(vec.radius, vec.mass, vec.inv_inertia);
      real_t ratio_ref = 0, ratio_vec = 0;
      Branches br;
      for (int step = 0; step < 3; ++step) {  // three steps: the history each step leaves is read by the next
        for (std::size_t r = 0; r < m; ++r) scalar_row<Law>(ref, r, dt, ratio_ref, step == 2 ? &br : nullptr);
        sim::PairKernelRows a = view(vec, table, dt, uniform);
        if (with_props) a.props = props.data();
        const std::size_t done = sim::pair_kernel_simd(law, a, 0, m, ratio_vec);
        ASSERT_EQ(done, m) << hwy::TargetName(target) << ": the kernel left rows (its last vector overlaps)";
      }
      int differ = 0, touching = 0;
      for (std::size_t r = 0; r < m; ++r) {
        touching += ref.touching[r];
        // +0 force and torques where a row does not touch (pair_kernel_simd.hpp)
        const bool eq = same(ref.f[r], vec.f[r]) && same(ref.t_i[r], vec.t_i[r]) && same(ref.t_j[r], vec.t_j[r]) &&
                        same(ref.xi[r], vec.xi[r]) && ref.touching[r] == vec.touching[r];
        if (!eq && differ++ < 3)
          ADD_FAILURE() << name << " on " << hwy::TargetName(target) << ": row " << r << " differs: f " << ref.f[r].x
                        << " vs " << vec.f[r].x << ", xi " << ref.xi[r].x << " vs " << vec.xi[r].x;
      }
      EXPECT_EQ(differ, 0) << name << " on " << hwy::TargetName(target);
      EXPECT_EQ(std::memcmp(&ratio_ref, &ratio_vec, sizeof(real_t)), 0) << name << " on " << hwy::TargetName(target);
      EXPECT_GT(touching, static_cast<int>(m / 2));
      EXPECT_LT(touching, static_cast<int>(m));
      EXPECT_GT(br.sliding, 100);
      EXPECT_GT(br.sticking, 100);
      std::printf(
          "[simd] %s on %s, %s: %zu rows, %d touching (%d sliding, %d sticking), bitwise equal to the scalar "
          "row\n",
          name, hwy::TargetName(target),
          with_props ? "one material, props" : (uniform ? "one material" : "two materials"), m, touching, br.sliding,
          br.sticking);
    }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(PairKernelSimd, HertzMindlinCdtIsBitwiseTheScalarRowOnEveryTarget) {
  check_law<contact::Law<contact::Hertz, contact::MindlinTangential, contact::CdtRolling>>(
      sim::SimdPairLaw::hertz_mindlin_cdt, "hertz+mindlin+cdt");
}

TEST(PairKernelSimd, HertzMindlinNoRollingIsBitwiseTheScalarRowOnEveryTarget) {
  check_law<contact::Law<contact::Hertz, contact::MindlinTangential, contact::NoRolling>>(
      sim::SimdPairLaw::hertz_mindlin_no_rolling, "hertz+mindlin");
}

// Wall rows: a floor (plane), a cylinder around the grains and, in one row in 40, a disk wall
// (the kernel leaves that vector to the scalar row). The reference is Simulation::wall_forces's
// row: Wall::gap, contact::wall_geometry, Law::evaluate.
struct WallCase {
  std::vector<walls::Wall> walls;
  std::vector<state::PairParams> pairs;  // wall x material
  std::vector<index_t> p;
  std::vector<int> w;
  std::vector<Vec3> x, v, omega, xi, f, t, x_c;
  std::vector<real_t> radius, mass, inv_inertia, overlap;
  std::vector<int> material;
  std::vector<std::uint8_t> touching;
};

WallCase random_walls(std::size_t m) {
  WallCase c;
  CounterRng rng{11, 2, 0};
  walls::Wall floor;
  floor.kind = walls::WallKind::plane;
  floor.normal = {0, 0, 1};
  floor.velocity = {0, 0, 0.01};
  walls::Wall cyl;
  cyl.kind = walls::WallKind::cylinder;
  cyl.normal = {0, 0, 1};
  cyl.radius = 0.005;
  cyl.length = 0.004;
  walls::Wall disk;
  disk.kind = walls::WallKind::disk;
  disk.point = {0, 0, 0.004};
  disk.normal = {0, 0, -1};
  disk.radius = 0.004;
  c.walls = {floor, cyl, disk};
  for (int w = 0; w < 3; ++w)
    for (int mat = 0; mat < 2; ++mat) {
      state::PairParams pp;
      pp.E_eff = 7e7 * (1 + mat);
      pp.G_eff = pp.E_eff / 2.5;
      pp.mu = 0.2 + 0.1 * w;
      pp.mu_roll = mat == 0 ? 0.05 : 0;
      pp.gamma = 1.1;
      pp.limit_damping = w == 1;
      c.pairs.push_back(pp);
    }
  for (std::size_t r = 0; r < m; ++r) {
    const real_t rad = rng.uniform(0.3e-3, 0.6e-3);
    const int kind = static_cast<int>(r % 5);
    // the first quarter on the floor alone (vectors without a cylinder row), then both walls
    const int w = r % 40 == 7 ? 2 : (r < m / 4 ? 0 : static_cast<int>(r % 2));
    Vec3 x;
    if (w == 0) {  // near the floor: touching or apart by up to 2 %
      x = {rng.uniform(-0.004, 0.004), rng.uniform(-0.004, 0.004), rad * (1 + rng.uniform(-0.04, 0.02))};
    } else {  // near the cylinder, some beyond its ends, one on its axis
      const real_t phi = rng.uniform(0, 2 * pi), rho = 0.005 - rad * (1 + rng.uniform(-0.04, 0.02));
      x = {rho * std::cos(phi), rho * std::sin(phi), rng.uniform(-0.0005, 0.0045)};
      if (r % 97 == 3) x = {0, 0, 0.002};
    }
    c.x.push_back(x);
    c.v.push_back({rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)});
    const real_t ws = kind == 3 ? 0 : 200;
    c.omega.push_back({rng.uniform(-ws, ws), rng.uniform(-ws, ws), rng.uniform(-ws, ws)});
    const real_t mass = 2650 * 4.0 / 3.0 * pi * rad * rad * rad;
    c.radius.push_back(rad);
    c.mass.push_back(mass);
    c.inv_inertia.push_back(1.0 / (0.4 * mass * rad * rad));
    c.material.push_back(static_cast<int>(r % 3 == 0));
    c.p.push_back(static_cast<index_t>(r));
    c.w.push_back(w);
    // A row that was not touching holds no history (the engine's invariant, contact_table.hpp).
    const bool was = rng.uniform(0, 1) < 0.6;
    const real_t h = !was || kind == 1 ? 0 : (kind == 2 ? 1e-4 : 1e-7) * rad;
    c.xi.push_back(h == 0 ? Vec3{} : Vec3{h, -0.5 * h, 0.1 * h});  // out of the tangent plane: rotated first
    c.touching.push_back(was);
    c.f.push_back(was ? Vec3{1, 2, 3} : Vec3{});
    c.t.push_back(was ? Vec3{4, 5, 6} : Vec3{});
    c.x_c.push_back({7, 8, 9});  // kept where the row does not touch
    c.overlap.push_back(was ? 1e-6 : 0);
  }
  return c;
}

template <class Law>
void scalar_wall_row(WallCase& c, std::size_t r, real_t dt, real_t& ratio) {
  const auto k = static_cast<std::size_t>(c.p[r]);
  const walls::Wall& wall = c.walls[static_cast<std::size_t>(c.w[r])];
  Vec3 n;
  const real_t gap = wall.gap(c.x[k], c.radius[k], n);
  if (gap >= 0 || norm2(n) == 0) {
    if (c.touching[r]) {
      c.touching[r] = 0;
      c.xi[r] = c.f[r] = c.t[r] = {};
      c.overlap[r] = 0;
    }
    return;
  }
  const contact::ContactGeometry g =
      contact::wall_geometry(n, -gap, c.radius[k], c.mass[k], c.inv_inertia[k], c.v[k], c.omega[k], wall.velocity);
  const auto& pp = c.pairs[static_cast<std::size_t>(c.w[r]) * 2 + static_cast<std::size_t>(c.material[k])];
  contact::ContactHistory h;
  h.xi = c.xi[r];
  const contact::ContactForce cf = Law::evaluate(g, pp, h, dt);
  c.xi[r] = h.xi;
  c.touching[r] = 1;
  c.f[r] = cf.f;
  c.t[r] = cf.t_i;
  c.x_c[r] = c.x[k] - g.lever_i * n;
  c.overlap[r] = g.delta;
  ratio = std::max(ratio, g.delta / g.r_min);
}

template <class Law>
void check_walls(sim::SimdPairLaw law, const char* name) {
  constexpr std::size_t m = 3001;
  constexpr real_t dt = 2e-6;
  for (std::int64_t target : hwy::SupportedAndGeneratedTargets())
    for (bool with_props : {false, true}) {
      hwy::SetSupportedTargetsForTest(target);
      WallCase ref = random_walls(m), vec = random_walls(m);
      const std::vector<real_t> props = props_of(vec.radius, vec.mass, vec.inv_inertia);
      std::vector<real_t> wall_table;
      sim::fill_simd_wall_table(vec.walls, wall_table);
      const std::vector<real_t> pair_table = sim::simd_pair_table(vec.pairs);
      real_t ratio_ref = 0, ratio_vec = 0;
      std::size_t by_scalar = 0;
      for (int step = 0; step < 3; ++step) {
        for (std::size_t r = 0; r < m; ++r) scalar_wall_row<Law>(ref, r, dt, ratio_ref);
        sim::WallKernelRows a;
        a.p = vec.p.data();
        a.w = vec.w.data();
        a.x = vec.x.data();
        a.v = vec.v.data();
        a.omega = vec.omega.data();
        a.radius = vec.radius.data();
        a.mass = vec.mass.data();
        a.inv_inertia = vec.inv_inertia.data();
        if (with_props) a.props = props.data();
        a.material = vec.material.data();
        a.n_materials = 2;
        a.wall_table = wall_table.data();
        a.pair_table = pair_table.data();
        a.xi = vec.xi.data();
        a.f = vec.f.data();
        a.t = vec.t.data();
        a.x_c = vec.x_c.data();
        a.overlap = vec.overlap.data();
        a.touching = vec.touching.data();
        a.dt = dt;
        for (std::size_t r = 0; r < m;) {  // as Simulation::wall_forces
          r = sim::wall_kernel_simd(law, a, r, m, ratio_vec);
          for (const std::size_t stop = std::min(m, r + 8); r < stop; ++r, ++by_scalar)
            scalar_wall_row<Law>(vec, r, dt, ratio_vec);
        }
      }
      int differ = 0, touching = 0;
      for (std::size_t r = 0; r < m; ++r) {
        touching += ref.touching[r];
        const bool eq = same(ref.f[r], vec.f[r]) && same(ref.t[r], vec.t[r]) && same(ref.xi[r], vec.xi[r]) &&
                        same(ref.x_c[r], vec.x_c[r]) && ref.touching[r] == vec.touching[r] &&
                        std::memcmp(&ref.overlap[r], &vec.overlap[r], sizeof(real_t)) == 0;
        if (!eq && differ++ < 3)
          ADD_FAILURE() << name << " walls on " << hwy::TargetName(target) << ": row " << r << " (wall " << ref.w[r]
                        << ") differs: f " << ref.f[r].x << " vs " << vec.f[r].x;
      }
      EXPECT_EQ(differ, 0) << name << " walls on " << hwy::TargetName(target);
      EXPECT_EQ(std::memcmp(&ratio_ref, &ratio_vec, sizeof(real_t)), 0);
      EXPECT_GT(touching, static_cast<int>(m / 3));
      EXPECT_LT(touching, static_cast<int>(m));
      EXPECT_LT(by_scalar, m);  // most rows ran in the kernel
      std::printf(
          "[simd] %s wall rows on %s%s: %zu rows, %d touching, %zu row evaluations by the scalar row (disk "
          "walls, tails), bitwise equal\n",
          name, hwy::TargetName(target), with_props ? ", props" : "", m, touching, by_scalar);
    }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(PairKernelSimd, WallRowsAreBitwiseTheScalarRowOnEveryTarget) {
  check_walls<contact::Law<contact::Hertz, contact::MindlinTangential, contact::CdtRolling>>(
      sim::SimdPairLaw::hertz_mindlin_cdt, "hertz+mindlin+cdt");
  check_walls<contact::Law<contact::Hertz, contact::MindlinTangential, contact::NoRolling>>(
      sim::SimdPairLaw::hertz_mindlin_no_rolling, "hertz+mindlin");
}

}  // namespace
