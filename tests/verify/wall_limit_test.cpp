// A wall is the limit of a huge sphere (docs/models/walls.md: R* = R_i, m* = m_i): a
// sphere hitting a plane must match the same sphere hitting a sphere of radius 1e6 R (so
// R* = R / (1 + 1e-6), m* = m / (1 + 1e-18)) of the same material, in peak force, peak overlap,
// contact time, rebound and, for an oblique impact, spin. The plane gets the grains' own
// (elastic) material, so E* is the same in both runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "granum/integrate/time_step.hpp"
#include "impact_harness.hpp"

using namespace granum;

namespace {

constexpr real_t R = 2.5e-3, E = 3.8e11, nu = 0.23, rho = 4000;

struct Run {
  test::ImpactResult r;
  real_t f_n_max = 0, f_abs_max = 0;  // peak normal and peak total contact force on the grain [N]
};

// Steps through the impact and records the contact force on grain 0 (for the pair row, grain 0 is
// side i, and the normal is +z in both set-ups). The harness then measures the same impact again.
void peaks(sim::Simulation& s, Run& out) {
  bool began = false;
  for (int k = 0; k < 100000; ++k) {
    s.step();
    Vec3 f{};
    bool touching = false;
    const auto& pc = s.pair_contacts();
    for (std::size_t q = 0; q < pc.size(); ++q)
      if (pc.touching[q]) {
        f = s.particles().id[static_cast<std::size_t>(pc.i_of(q))] == 0 ? pc.f[q] : -pc.f[q];
        touching = true;
      }
    const auto& wc = s.wall_contacts();
    for (std::size_t q = 0; q < wc.size(); ++q)
      if (wc.touching[q]) {
        f = wc.f[q];
        touching = true;
      }
    if (touching) {
      began = true;
      out.f_n_max = std::max(out.f_n_max, f.z);
      out.f_abs_max = std::max(out.f_abs_max, norm(f));
    } else if (began) {
      return;
    }
  }
}

Run run(const char* preset, bool wall, real_t e, real_t mu, Vec3 v0) {
  state::MaterialTable mt;
  state::Material m = test::material(E, nu, rho, e, mu);
  m.k_n = 2e6;  // linear preset; the pair (series springs) and the plane pair both get 1e6 N/m
  mt.add(m);
  const real_t ms = rho * 4.0 / 3.0 * pi * R * R * R;
  const real_t E_eff = E / (2 * (1 - nu * nu));
  auto law = contact::ContactLawConfig::preset(preset);
  law.rolling = contact::RollingKind::none;
  const real_t t_c = law.normal == contact::NormalKind::hertz
                         ? integrate::hertz_impact(E_eff, R, ms, std::fabs(v0.z)).t_c
                         : pi / std::sqrt(1e6 / ms);
  sim::SimulationConfig cfg;
  cfg.law = law;
  cfg.gravity = {};
  cfg.dt = t_c / 1000;
  auto build = [&] {
    sim::Simulation s(mt, cfg);
    const real_t gap = 1e-7;
    s.add_particle({0, R, 0, {0, 0, R + gap}, v0, {}});
    if (wall) {
      s.add_wall(test::plane({0, 0, 0}, {0, 0, 1}, 0));
    } else {
      const real_t Rj = 1e6 * R;
      s.add_particle({1, Rj, 0, {0, 0, -Rj}, {}, {}});
    }
    return s;
  };
  Run out;
  sim::Simulation a = build();
  peaks(a, out);
  sim::Simulation b = build();
  out.r = test::run_impact(b, 100000);
  return out;
}

void compare(const char* preset, real_t e, real_t mu, Vec3 v0) {
  const Run rw = run(preset, true, e, mu, v0);
  const Run rs = run(preset, false, e, mu, v0);
  const test::ImpactResult &w = rw.r, &s = rs.r;
  const real_t d_f = rw.f_n_max / rs.f_n_max - 1, d_fa = rw.f_abs_max / rs.f_abs_max - 1,
               d_d = w.delta_max / s.delta_max - 1, d_t = w.t_contact / s.t_contact - 1,
               d_v = w.v_after.z / s.v_after.z - 1;
  std::printf(
      "[wall-limit] %s e=%.1f mu=%.1f: plane/sphere - 1: F_n,max %.1e, |F|max %.1e, delta_max %.1e, t_c %.1e,"
      " v_n' %.1e",
      preset, e, mu, d_f, d_fa, d_d, d_t, d_v);
  EXPECT_NEAR(d_f, 0, 1e-3) << preset;
  EXPECT_NEAR(d_fa, 0, 1e-3) << preset;
  EXPECT_NEAR(d_d, 0, 1e-3) << preset;
  EXPECT_NEAR(d_t, 0, 1e-3) << preset;
  EXPECT_NEAR(d_v, 0, 1e-3) << preset;
  if (mu > 0) {
    const real_t d_vt = w.v_after.x / s.v_after.x - 1, d_w = w.omega_after.y / s.omega_after.y - 1;
    std::printf(", v_t' %.1e, omega' %.1e", d_vt, d_w);
    EXPECT_NEAR(d_vt, 0, 1e-3) << preset;
    EXPECT_NEAR(d_w, 0, 1e-3) << preset;
  }
  std::printf("\n");
}

TEST(WallLimit, HertzNormalImpact) { compare("hertz_mindlin", 0.5, 0, {0, 0, -3.9}); }
TEST(WallLimit, HertzElasticImpact) { compare("hertz_mindlin", 1.0, 0, {0, 0, -3.9}); }
TEST(WallLimit, HertzObliqueWithFriction) { compare("hertz_mindlin", 0.5, 0.3, {2.0, 0, -3.9}); }
TEST(WallLimit, LinearNormalImpact) { compare("linear", 0.5, 0, {0, 0, -0.39}); }
TEST(WallLimit, LinearObliqueWithFriction) { compare("linear", 0.5, 0.3, {0.2, 0, -0.39}); }

}  // namespace
