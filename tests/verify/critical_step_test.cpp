// The critical time step of a bonded packing (sim/critical_step.cpp):
//  - for two bonded spheres apart (no contact) it is the rule's closed form,
//    min( sqrt(m / ((kb_n + kb_s) A)), sqrt(0.4 m R^2 / (kb_s A R^2 + kb_n I)) );
//  - brute force: a 4 x 4 x 4 simple-cubic block of bonded spheres, shaken with random velocities
//    and spins and integrated without damping at 0.95 of the estimate, keeps its total energy
//    (kinetic + rotational + bond) bounded over 20,000 steps: the estimate is a stable step,
//    though each grain is held by up to 6 bonds, which the single-bond time scale does not see;
//  - the same block at 2.5 times the single-bond step sqrt(m / (kb_n A)) blows up, which the
//    estimate predicts (it is below that step by more than 2.5).
#include <gtest/gtest.h>

#include <cmath>

#include "granum/core/rng.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {

constexpr real_t R = 1e-3, rho = 2500;              // [m], [kg/m^3]
constexpr real_t kn = 1e12, ks = 4e11;              // [Pa/m]
constexpr real_t lambda = 0.5;                      // bond radius multiplier
const real_t m = rho * 4.0 / 3.0 * pi * R * R * R;  // [kg]

sim::Simulation make_sim(real_t dt) {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, rho));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.dt = dt;
  cfg.gravity = {0, 0, 0};
  cfg.domain.lo = {-0.02, -0.02, -0.02};
  cfg.domain.hi = {0.02, 0.02, 0.02};
  return sim::Simulation(mt, cfg);
}

sim::BondParams params() {
  sim::BondParams b;
  b.kn = kn;
  b.ks = ks;
  b.lambda = lambda;
  b.tensile = {sim::StrengthKind::constant, INFINITY, 0};
  b.shear = {sim::StrengthKind::constant, INFINITY, 0};
  return b;
}

// A 4 x 4 x 4 block, spacing 2R + gap (no contacts), bonded, shaken.
sim::Simulation block(real_t dt) {
  sim::Simulation s = make_sim(dt);
  const real_t a = 2 * R + 1e-9;
  ident_t id = 0;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const auto u = [&](std::uint64_t k) { return 2 * uniform01(7, static_cast<std::uint64_t>(id), k) - 1; };
        s.add_particle({id,
                        R,
                        0,
                        {x * a, y * a, z * a},
                        {1e-3 * u(0), 1e-3 * u(1), 1e-3 * u(2)},
                        {1e-3 / R * u(3), 1e-3 / R * u(4), 1e-3 / R * u(5)}});
        ++id;
      }
  EXPECT_EQ(s.create_bonds(params(), 1e-8), 3 * 4 * 4 * 3);
  return s;
}

real_t energy(const sim::Simulation& s) { return s.kinetic_energy() + s.rotational_energy() + s.bond_energy(); }

}  // namespace

TEST(CriticalStep, BondedPairIsTheRulesClosedForm) {
  sim::Simulation s = make_sim(1e-9);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R + 1e-9, 0, 0}, {}, {}});
  ASSERT_EQ(s.create_bonds(params(), 1e-8), 1);
  const sim::CriticalStep cs = s.critical_step();
  const real_t rb = lambda * R, A = pi * rb * rb, I = pi * rb * rb * rb * rb / 4;
  const real_t t_tran = std::sqrt(m / ((kn + ks) * A)), t_rot = std::sqrt(0.4 * m * R * R / (ks * A * R * R + kn * I));
  EXPECT_NEAR(cs.dt, std::min(t_tran, t_rot), 1e-12 * cs.dt);
  EXPECT_EQ(cs.springs, 1);
  EXPECT_EQ(cs.rotational, t_rot < t_tran);
  EXPECT_DOUBLE_EQ(cs.mean_springs, 1.0);
}

TEST(CriticalStep, BondedBlockIsStableBelowTheEstimate) {
  sim::Simulation probe = block(1e-9);
  const sim::CriticalStep cs = probe.critical_step();
  EXPECT_EQ(cs.springs, 6);  // an inner grain
  sim::Simulation s = block(0.95 * cs.dt);
  const real_t e0 = energy(s);
  // Velocity Verlet conserves a shadow energy: near the stability limit the energy oscillates by
  // O((omega dt)^2) but does not grow; an unstable step grows without bound.
  real_t worst_first = 0, worst_last = 0;
  for (int k = 0; k < 20000; ++k) {
    s.step();
    const real_t err = std::fabs(energy(s) - e0) / e0;
    (k < 10000 ? worst_first : worst_last) = std::max(k < 10000 ? worst_first : worst_last, err);
  }
  EXPECT_LT(worst_first, 0.25);
  EXPECT_LT(worst_last, 1.2 * worst_first);
}

TEST(CriticalStep, BondedBlockBlowsUpWhereTheSingleBondStepWouldAllow) {
  const real_t rb = lambda * R, t_bond = std::sqrt(m / (kn * pi * rb * rb));
  sim::Simulation probe = block(1e-9);
  EXPECT_LT(probe.critical_step().dt, t_bond / 2.5);
  sim::Simulation s = block(2.5 * probe.critical_step().dt);
  const real_t e0 = energy(s);
  bool grew = false;
  for (int k = 0; k < 2000 && !grew; ++k) {
    s.step();
    grew = !(energy(s) < 1e3 * e0);
  }
  EXPECT_TRUE(grew);
}
