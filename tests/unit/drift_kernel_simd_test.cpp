// The vectorised first half of the step (sim/drift_kernel_simd.hpp) against the scalar loop of
// Simulation::first_half, bit for bit, on every instruction set this build compiled and this CPU
// runs. The grains are random and drawn so that every branch the kernel turns into a mask is
// taken by some and not by others: grains that do not spin (q kept), slow spins (rotate_by's
// series), fast spins (its trigonometric branch: the vector falls back to rotate_by), grains
// leaving the box through the low and the high periodic face, displacements across the seam.
#include <gtest/gtest.h>

#include <hwy/targets.h>
#include <cstring>
#include <vector>

#include "granum/core/rng.hpp"
#include "granum/sim/drift_kernel_simd.hpp"

using namespace granum;

namespace {

struct Grains {
  std::vector<Vec3> v, w, x, f, t, x0;
  std::vector<Quat> q;
  std::vector<real_t> inv_m, inv_i;
  Domain dom;
};

Grains random_grains(std::size_t n) {
  Grains g;
  CounterRng rng{5, 3, 0};
  g.dom.lo = {0, 0, 0};
  g.dom.hi = {0.01, 0.01, 0.05};
  g.dom.periodic[0] = g.dom.periodic[1] = true;
  for (std::size_t k = 0; k < n; ++k) {
    const int kind = static_cast<int>(k % 7);
    Vec3 x{rng.uniform(0, 0.01), rng.uniform(0, 0.01), rng.uniform(0, 0.05)};
    if (kind == 1) x.x = 0.01 - 1e-9;  // leaves through the high face
    if (kind == 2) x.y = 1e-9;         // through the low face
    g.x.push_back(x);
    Vec3 x0 = x - Vec3{rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4)};
    if (kind == 3) x0.x += 0.01 - 2e-5;  // the rebuild saw it on the other side of the seam
    g.x0.push_back(x0);
    g.v.push_back({kind == 1 ? 1.0 : rng.uniform(-1, 1), kind == 2 ? -1.0 : rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const real_t ws = kind == 4 ? 0 : (kind == 5 ? 5e4 : 50);  // none, fast (half angle > 1e-3 rad), slow
    g.w.push_back({rng.uniform(-ws, ws), rng.uniform(-ws, ws), rng.uniform(-ws, ws)});
    g.f.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    g.t.push_back(kind == 4 ? Vec3{} : Vec3{rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), 0});
    Quat q{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const real_t qn = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    g.q.push_back({q.w / qn, q.x / qn, q.y / qn, q.z / qn});
    g.inv_m.push_back(1.0 / rng.uniform(1e-6, 1e-5));
    g.inv_i.push_back(1.0 / rng.uniform(1e-13, 1e-12));
  }
  return g;
}

// Simulation::first_half for one grain.
void scalar_grain(Grains& g, std::size_t k, real_t dt, real_t& m2) {
  const real_t h = 0.5 * dt;
  g.v[k] += (h * g.inv_m[k]) * g.f[k];
  g.w[k] += (h * g.inv_i[k]) * g.t[k];
  g.x[k] += dt * g.v[k];
  g.q[k] = rotate_by(g.q[k], g.w[k], dt);
  g.dom.wrap(g.x[k]);
  m2 = std::max(m2, norm2(g.dom.separation(g.x0[k], g.x[k])));
}

TEST(DriftKernelSimd, IsBitwiseTheScalarLoopOnEveryTarget) {
  constexpr std::size_t n = 3003;
  constexpr real_t dt = 1e-6;
  for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    Grains ref = random_grains(n), vec = random_grains(n);
    real_t m_ref = 0, m_vec = 0;
    for (int step = 0; step < 3; ++step) {
      for (std::size_t k = 0; k < n; ++k) scalar_grain(ref, k, dt, m_ref);
      sim::DriftRows a;
      a.v = vec.v.data();
      a.omega = vec.w.data();
      a.x = vec.x.data();
      a.q = vec.q.data();
      a.force = vec.f.data();
      a.torque = vec.t.data();
      a.inv_mass = vec.inv_m.data();
      a.inv_inertia = vec.inv_i.data();
      a.x_at_rebuild = vec.x0.data();
      a.dt = dt;
      a.dom = vec.dom;
      std::size_t k = sim::drift_kernel_simd(a, 0, n, m_vec);
      ASSERT_GT(k, n - 64) << hwy::TargetName(target);
      for (; k < n; ++k) scalar_grain(vec, k, dt, m_vec);
    }
    int differ = 0, wrapped = 0;
    for (std::size_t k = 0; k < n; ++k) {
      differ += std::memcmp(&ref.v[k], &vec.v[k], sizeof(Vec3)) != 0 ||
                std::memcmp(&ref.w[k], &vec.w[k], sizeof(Vec3)) != 0 ||
                std::memcmp(&ref.x[k], &vec.x[k], sizeof(Vec3)) != 0 ||
                std::memcmp(&ref.q[k], &vec.q[k], sizeof(Quat)) != 0;
      wrapped += ref.x[k].x < 1e-5 && k % 7 == 1;
    }
    EXPECT_EQ(differ, 0) << differ << " of " << n << " grains differ on " << hwy::TargetName(target);
    EXPECT_EQ(std::memcmp(&m_ref, &m_vec, sizeof(real_t)), 0) << hwy::TargetName(target);
    EXPECT_GT(wrapped, 100);  // the high-face grains did wrap
    EXPECT_LT(m_ref, 1e-6);   // across the seam the displacement is the short one
    std::printf("[simd] first half on %s: %zu grains, %d wrapped, bitwise equal to the scalar loop\n",
                hwy::TargetName(target), n, wrapped);
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
