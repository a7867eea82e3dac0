// The vectorised first half of the step (sim/drift_kernel_simd.hpp) against the scalar loop of
// Simulation::first_half, bit for bit, on every instruction set this build compiled and this CPU
// runs. The grains are random and drawn so that every branch the kernel turns into a mask is
// taken by some and not by others: grains that do not spin (q kept), slow spins (rotate_by's
// series), fast spins (its trigonometric branch: the vector falls back to rotate_by), grains
// leaving the box through the low and the high periodic face, displacements across the seam,
// orientations off the unit sphere (rotate_by's square-root renormalisation);
// the positions at the rebuild as doubles and as floats about a reference point. The closing half
// kick of Simulation::gather likewise, with a grain made non-finite in some runs.
#include <gtest/gtest.h>

#include <hwy/targets.h>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "granum/core/rng.hpp"
#include "granum/sim/drift_kernel_simd.hpp"

using namespace granum;

namespace {

struct Grains {
  std::vector<Vec3> v, w, x, f, t, x0;
  std::vector<sim::Vec3f> x0f;  // x0 - ref as floats (Simulation::keep_positions)
  Vec3 ref{0.004, 0.006, 0.02};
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
    const Vec3 u = x0 - g.ref;
    g.x0f.push_back({static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)});
    g.v.push_back({kind == 1 ? 1.0 : rng.uniform(-1, 1), kind == 2 ? -1.0 : rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const real_t ws = kind == 4 ? 0 : (kind == 5 ? 5e4 : 50);  // none, fast (half angle > 1e-3 rad), slow
    g.w.push_back({rng.uniform(-ws, ws), rng.uniform(-ws, ws), rng.uniform(-ws, ws)});
    g.f.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    g.t.push_back(kind == 4 ? Vec3{} : Vec3{rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), 0});
    Quat q{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const real_t qn = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    const real_t scale = kind == 6 ? 1.001 / qn : 1 / qn;  // off the unit sphere: the square-root renormalisation
    g.q.push_back({q.w * scale, q.x * scale, q.y * scale, q.z * scale});
    g.inv_m.push_back(1.0 / rng.uniform(1e-6, 1e-5));
    g.inv_i.push_back(1.0 / rng.uniform(1e-13, 1e-12));
  }
  return g;
}

// Simulation::first_half for one grain.
void scalar_grain(Grains& g, std::size_t k, real_t dt, real_t& m2, bool as_float) {
  const real_t h = 0.5 * dt;
  g.v[k] += (h * g.inv_m[k]) * g.f[k];
  g.w[k] += (h * g.inv_i[k]) * g.t[k];
  g.x[k] += dt * g.v[k];
  g.q[k] = rotate_by(g.q[k], g.w[k], dt);
  g.dom.wrap(g.x[k]);
  const sim::Vec3f& f = g.x0f[k];
  const Vec3 x0 = as_float ? Vec3{g.ref.x + static_cast<real_t>(f.x), g.ref.y + static_cast<real_t>(f.y),
                                  g.ref.z + static_cast<real_t>(f.z)}
                           : g.x0[k];
  m2 = std::max(m2, norm2(g.dom.separation(x0, g.x[k])));
}

class DriftKernelSimd : public ::testing::TestWithParam<bool> {};

TEST_P(DriftKernelSimd, IsBitwiseTheScalarLoopOnEveryTarget) {
  constexpr std::size_t n = 3003;
  constexpr real_t dt = 1e-6;
  const bool as_float = GetParam();
  for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    Grains ref = random_grains(n), vec = random_grains(n);
    real_t m_ref = 0, m_vec = 0;
    for (int step = 0; step < 3; ++step) {
      for (std::size_t k = 0; k < n; ++k) scalar_grain(ref, k, dt, m_ref, as_float);
      sim::DriftRows a;
      a.v = vec.v.data();
      a.omega = vec.w.data();
      a.x = vec.x.data();
      a.q = vec.q.data();
      a.force = vec.f.data();
      a.torque = vec.t.data();
      a.inv_mass = vec.inv_m.data();
      a.inv_inertia = vec.inv_i.data();
      a.x_at_rebuild = as_float ? nullptr : vec.x0.data();
      a.x_at_rebuild_f = as_float ? vec.x0f.data() : nullptr;
      a.x_ref = vec.ref;
      a.dt = dt;
      a.dom = vec.dom;
      std::size_t k = sim::drift_kernel_simd(a, 0, n, m_vec);
      ASSERT_GT(k, n - 64) << hwy::TargetName(target);
      for (; k < n; ++k) scalar_grain(vec, k, dt, m_vec, as_float);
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
    // The true largest displacement (from the doubles) is within the floats' error of the one the
    // floats give: |x - x0| <= |x - x0~| + |x0~ - x0|.
    real_t true_m2 = 0, err = 0;
    for (std::size_t k = 0; k < n; ++k) {
      true_m2 = std::max(true_m2, norm2(ref.dom.separation(ref.x0[k], ref.x[k])));
      const sim::Vec3f& f = ref.x0f[k];
      const Vec3 back{ref.ref.x + static_cast<real_t>(f.x), ref.ref.y + static_cast<real_t>(f.y),
                      ref.ref.z + static_cast<real_t>(f.z)};
      err = std::max(err, norm(back - ref.x0[k]));
    }
    if (as_float) {
      EXPECT_GT(err, 0);
      EXPECT_LT(err, 1.9e-9);  // 2^-24 of the at most 0.031 m to the reference
      EXPECT_LE(std::sqrt(true_m2), std::sqrt(m_ref) + err);
      EXPECT_GE(std::sqrt(true_m2), std::sqrt(m_ref) - err);
    } else {
      EXPECT_EQ(true_m2, m_ref);
    }
    std::printf(
        "[simd] first half on %s (%s positions at the rebuild): %zu grains, %d wrapped, bitwise equal to "
        "the scalar loop\n",
        hwy::TargetName(target), as_float ? "float" : "double", n, wrapped);
  }
  hwy::SetSupportedTargetsForTest(0);
}

// Simulation::gather's half kick for one grain.
void scalar_kick(Grains& g, std::size_t k, real_t dt, real_t& vmax2, int& bad) {
  const real_t h = 0.5 * dt;
  g.v[k] += (h * g.inv_m[k]) * g.f[k];
  g.w[k] += (h * g.inv_i[k]) * g.t[k];
  vmax2 = std::max(vmax2, norm2(g.v[k]));
  bad |= !(isfinite(g.x[k]) && isfinite(g.v[k]) && isfinite(g.w[k]));
}

TEST(KickKernelSimd, IsBitwiseTheScalarLoopOnEveryTarget) {
  constexpr std::size_t n = 1001;
  constexpr real_t dt = 1e-6;
  const real_t inf = std::numeric_limits<real_t>::infinity(), nan = std::numeric_limits<real_t>::quiet_NaN();
  // 0: all finite; then one grain (in a whole vector, or among the scalar rest) with a NaN force,
  // an infinite position, a NaN angular velocity
  for (int bad_case = 0; bad_case < 4; ++bad_case) {
    for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
      hwy::SetSupportedTargetsForTest(target);
      Grains ref = random_grains(n), vec = random_grains(n);
      for (Grains* g : {&ref, &vec}) {
        if (bad_case == 1) g->f[17].y = nan;     // |v|^2 NaN: left out of the maximum, flagged
        if (bad_case == 2) g->x[n - 2].z = inf;  // in the scalar rest
        if (bad_case == 3) g->w[500].x = nan;
        g->v[333] = {3, -4, 12};  // the fastest grain by far: |v| = 13 m/s, the others below 3
      }
      real_t m_ref = 0, m_vec = 0;
      int bad_ref = 0, bad_vec = 0;
      for (std::size_t k = 0; k < n; ++k) scalar_kick(ref, k, dt, m_ref, bad_ref);
      sim::KickRows a;
      a.v = vec.v.data();
      a.omega = vec.w.data();
      a.x = vec.x.data();
      a.force = vec.f.data();
      a.torque = vec.t.data();
      a.inv_mass = vec.inv_m.data();
      a.inv_inertia = vec.inv_i.data();
      a.dt = dt;
      std::size_t k = sim::kick_kernel_simd(a, 0, n, m_vec, bad_vec);
      ASSERT_GT(k, n - 64) << hwy::TargetName(target);
      for (; k < n; ++k) scalar_kick(vec, k, dt, m_vec, bad_vec);
      int differ = 0;
      for (std::size_t q = 0; q < n; ++q)
        differ += std::memcmp(&ref.v[q], &vec.v[q], sizeof(Vec3)) != 0 ||
                  std::memcmp(&ref.w[q], &vec.w[q], sizeof(Vec3)) != 0;
      EXPECT_EQ(differ, 0) << differ << " of " << n << " grains differ on " << hwy::TargetName(target);
      EXPECT_EQ(std::memcmp(&m_ref, &m_vec, sizeof(real_t)), 0) << hwy::TargetName(target);
      // the largest |v|^2 of the grains with one, grain 333's (13 m/s before a kick of at most 0.5 m/s)
      real_t top = 0;
      for (std::size_t q = 0; q < n; ++q)
        if (!std::isnan(norm2(vec.v[q]))) top = std::max(top, norm2(vec.v[q]));
      EXPECT_EQ(m_vec, top) << hwy::TargetName(target);
      EXPECT_EQ(m_vec, norm2(vec.v[333]));
      EXPECT_GT(m_vec, 12.5 * 12.5);
      EXPECT_EQ(bad_vec, bad_case != 0) << hwy::TargetName(target) << " case " << bad_case;
      EXPECT_EQ(bad_ref, bad_vec);
    }
  }
  hwy::SetSupportedTargetsForTest(0);
}

INSTANTIATE_TEST_SUITE_P(Positions, DriftKernelSimd, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Float" : "Double"; });

}  // namespace
