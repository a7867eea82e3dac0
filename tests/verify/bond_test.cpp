// Parallel bonds against analytic references (contact/bond/parallel_bond.hpp,
// docs/models/parallel_bond.md; physics.md section 4):
//  - two bonded spheres pulled apart at a slow constant speed break when F_n = sigma_c A, and
//    sheared ones when |F_s| = tau_c A, each within 0.1 %, at the elongation sigma_c / kb_n
//    (resp. the slip tau_c / kb_s) that Hooke's law for the bond gives;
//  - a straight chain of 10 bonded spheres clamped at one end, loaded by a transverse tip force P:
//    tip deflection P L^3 / (3 E I) (Euler-Bernoulli) plus the bonds' shear slip, with
//    E = kb_n (R_i + R_j), I = pi Rb^4 / 4, L from the centre of the clamped sphere to the tip's;
//    and the stored bond energy equals the work of the load, P delta / 2 (Clapeyron).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace granum;

namespace {

constexpr real_t R = 1e-3;  // sphere radius [m]

sim::Simulation make_sim(real_t dt, real_t local_damping = 0) {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.dt = dt;
  cfg.gravity = {0, 0, 0};
  cfg.local_damping = local_damping;
  return sim::Simulation(mt, cfg);
}

sim::BondParams params(real_t kn, real_t ks, real_t sigma_c, real_t tau_c) {
  sim::BondParams b;
  b.kn = kn;
  b.ks = ks;
  b.lambda = 1;
  b.tensile = {sim::StrengthKind::constant, sigma_c, 0};
  b.shear = {sim::StrengthKind::constant, tau_c, 0};
  return b;
}

// Holds a grain's velocity and spin fixed (the integrator then moves it at exactly v).
void drive(sim::Simulation& s, ident_t id, const Vec3& v) {
  auto& p = s.particles();
  const auto k = static_cast<std::size_t>(p.slot_of(id));
  p.inv_mass[k] = 0;
  p.inv_inertia[k] = 0;
  p.v[k] = v;
  p.omega[k] = {};
}

// Runs until the single bond breaks; returns its row.
std::size_t run_to_break(sim::Simulation& s, std::int64_t max_steps) {
  for (std::int64_t k = 0; k < max_steps && s.bonds().intact[0]; ++k) s.step();
  return 0;
}

constexpr real_t kn = 1e12, ks = 1e12;  // [Pa/m]
const real_t A = pi * R * R;

TEST(BondStrength, TensionBreaksAtSigmaCTimesArea) {
  const real_t sigma_c = 1e6, tau_c = 1e12;  // shear out of reach
  const real_t dt = 1e-7, V = 1e-3;          // relative speed: kb_n A V dt = 1e-4 sigma_c A per step
  sim::Simulation s = make_sim(dt);
  const real_t gap = 1e-9;  // apart: no contact force
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R + gap, 0, 0}, {}, {}});
  ASSERT_EQ(s.create_bonds(params(kn, ks, sigma_c, tau_c), 1e-8), 1);
  drive(s, 0, {-0.5 * V, 0, 0});
  drive(s, 1, {0.5 * V, 0, 0});
  // Hooke's law of the bond half way: the pull on grain 1 is kb_n A u towards grain 0
  s.run(5000);
  const real_t u = 5000 * V * dt;
  const auto k1 = static_cast<std::size_t>(s.particles().slot_of(1));
  EXPECT_NEAR(s.particles().force[k1].x, -kn * A * u, 1e-9 * kn * A * u);
  EXPECT_NEAR(s.bond_energy(), 0.5 * kn * A * u * u, 1e-9 * kn * A * u * u);
  run_to_break(s, 20000);
  const auto& b = s.bonds();
  ASSERT_FALSE(b.intact[0]);
  EXPECT_EQ(b.mode[0], static_cast<std::uint8_t>(contact::bond::BreakMode::tension));
  const real_t f_break = -b.load[0].fn;  // tension: F_n < 0
  EXPECT_NEAR(f_break, sigma_c * A, 1e-3 * sigma_c * A);
  EXPECT_NEAR(static_cast<real_t>(b.break_step[0]) * V * dt, sigma_c / kn, 1e-3 * sigma_c / kn);
  EXPECT_EQ(s.bond_counts().tension, 1);
  // broken: gone for good, the grains feel nothing
  s.step();
  EXPECT_EQ(s.particles().force[k1].x, 0.0);
}

// Pure shear: the pair is moved sideways with both spheres held against rotation (infinite
// inertia: w_i = w_j = 0 every step), so dtheta_n = dtheta_s = 0 and no twisting or bending moment
// arises; only the shear spring is loaded (the normal force from the tilt of the axis, of order
// u_s^2 / d, stays 4 orders below).
TEST(BondStrength, ShearBreaksAtTauCTimesArea) {
  const real_t sigma_c = 1e12, tau_c = 1e6;
  const real_t dt = 1e-7, V = 1e-3;
  sim::Simulation s = make_sim(dt);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R + 1e-9, 0, 0}, {}, {}});
  ASSERT_EQ(s.create_bonds(params(kn, ks, sigma_c, tau_c), 1e-8), 1);
  drive(s, 0, {0, -0.5 * V, 0});
  drive(s, 1, {0, 0.5 * V, 0});
  run_to_break(s, 20000);
  const auto& b = s.bonds();
  ASSERT_FALSE(b.intact[0]);
  EXPECT_EQ(b.mode[0], static_cast<std::uint8_t>(contact::bond::BreakMode::shear));
  EXPECT_NEAR(norm(b.load[0].fs), tau_c * A, 1e-3 * tau_c * A);
  EXPECT_NEAR(static_cast<real_t>(b.break_step[0]) * V * dt, tau_c / ks, 1e-3 * tau_c / ks);
  EXPECT_EQ(b.load[0].mn, 0.0);
  EXPECT_EQ(norm(b.load[0].ms), 0.0);
  EXPECT_LT(std::fabs(b.load[0].fn), 1e-3 * tau_c * A);
  EXPECT_EQ(s.bond_counts().shear, 1);
}

// The combined criterion (option): sigma/sigma_c + tau/tau_c >= 1. Pulled apart and sheared at
// equal speeds with kb_n = kb_s and sigma_c = tau_c, both ratios grow alike and the bond breaks
// when each is 1/2, i.e. at half the single-mode force.
TEST(BondStrength, CombinedCriterionBreaksAtTheSumOfRatios) {
  const real_t c = 1e6, dt = 1e-7, V = 1e-3;
  sim::Simulation s = make_sim(dt);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R + 1e-9, 0, 0}, {}, {}});
  sim::BondParams bp = params(kn, ks, c, c);
  bp.criterion = contact::bond::Criterion::combined;
  ASSERT_EQ(s.create_bonds(bp, 1e-8), 1);
  drive(s, 0, {-0.5 * V, -0.5 * V, 0});
  drive(s, 1, {0.5 * V, 0.5 * V, 0});
  run_to_break(s, 20000);
  const auto& b = s.bonds();
  ASSERT_FALSE(b.intact[0]);
  EXPECT_NEAR(-b.load[0].fn, 0.5 * c * A, 2e-3 * c * A);
  EXPECT_NEAR(norm(b.load[0].fs), 0.5 * c * A, 2e-3 * c * A);
}

// Cantilever: 10 spheres on the x axis, centres d = 2R + 10 nm apart (a gap, so no contact force
// acts: the bending compression at the bond edge stays below 1 nm), sphere 0 clamped (held fixed
// in position and rotation), tip load P along -z on sphere 9, local damping alpha = 0.7 to rest.
// L = 9 d (centre of the clamped sphere to the centre of the tip sphere).
// Beam: delta = P L^3 / (3 E I) + 9 P / (kb_s A), the second term the shear slip of the 9 bonds
// (0.23 % here, kb_s = kb_n). The discrete chain, rigid spheres joined by bending springs kb_n I at
// the contact points x_k = (2k+1) d/2, gives exactly delta = P/(kb_n I) sum_k (L - x_k)^2
// + 9 P/(kb_s A) = 969 P d^2 / (4 kb_n I) + 9 P / (kb_s A), 0.3 % below the beam value.
TEST(BondBending, CantileverTipDeflection) {
  const real_t dt = 2e-7;
  sim::Simulation s = make_sim(dt, 0.7);
  const real_t d = 2 * R + 1e-8;
  for (int k = 0; k < 10; ++k) s.add_particle({k, R, 0, {k * d, 0, 0}, {}, {}});
  ASSERT_EQ(s.create_bonds(params(kn, ks, 1e12, 1e12), 1e-7), 9);
  drive(s, 0, {});
  const real_t L = 9 * d;
  const real_t I = 0.25 * pi * R * R * R * R;
  const real_t E = kn * 2 * R;
  const real_t P = 1e-4;  // [N]: tip deflection about 1.2e-7 m, 7e-6 of L
  s.set_external_force(9, {0, 0, -P});
  const real_t beam = P * L * L * L / (3 * E * I) + 9 * P / (ks * A);
  const real_t chain = 969 * P * d * d / (4 * kn * I) + 9 * P / (ks * A);
  s.run(150000);
  const auto& p = s.particles();
  const auto tip = static_cast<std::size_t>(p.slot_of(9));
  const real_t delta = -p.x[tip].z;
  EXPECT_LT(std::fabs(p.v[tip].z) * 1e-3, 1e-3 * delta);  // at rest: |v| * 1 ms below 0.1 % of delta
  EXPECT_NEAR(delta, beam, 0.05 * beam);
  EXPECT_NEAR(delta, chain, 0.005 * chain);
  EXPECT_NEAR(s.bond_energy(), 0.5 * P * delta, 0.01 * 0.5 * P * delta);
  EXPECT_EQ(s.contact_count(), 0);
  EXPECT_EQ(s.bond_counts().intact, 9);
}

}  // namespace
