// Parallel bonds: objectivity, Newton's third law, thread-count independence, strength draws,
// creation by gap, and bad parameters (contact/bond/parallel_bond.hpp, sim/bond_table.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "granum/core/rng.hpp"
#include "helpers.hpp"

using namespace granum;

namespace {

constexpr real_t R = 1e-3;
constexpr real_t kn = 1e12, ks = 5e11;

sim::Simulation make_sim(real_t dt, Vec3 g = {0, 0, 0}, std::size_t parallel_min = 4096) {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500, 0.5, 0.5));
  mt.add(test::rigid(0.5, 0.5));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.dt = dt;
  cfg.gravity = g;
  cfg.parallel_min = parallel_min;
  return sim::Simulation(mt, cfg);
}

sim::BondParams params(real_t sigma_c = 1e12, real_t tau_c = 1e12) {
  sim::BondParams b;
  b.kn = kn;
  b.ks = ks;
  b.lambda = 0.8;
  b.tensile = {sim::StrengthKind::constant, sigma_c, 0};
  b.shear = {sim::StrengthKind::constant, tau_c, 0};
  return b;
}

Vec3 rotate(const Vec3& v, const Vec3& axis, real_t phi) { return contact::bond::rotate_about(v, axis, phi); }

// A bonded pair moved rigidly: translated at V and rotated at W about its centre, with the grains
// driven kinematically (inv_mass = inv_inertia = 0) so that their positions follow the exact
// rigid motion: each step the velocity is the chord x(t + dt) - x(t) over dt and the spin is W.
// Returns the bond row after `steps`. The pair starts with the loads `pre` (a bond already loaded
// by a stretch, a slip and a bend) or none.
struct Rigid {
  contact::bond::BondLoad before, after;
  Vec3 n0, n1;
};
Rigid rigid_motion(bool preload, int steps, real_t theta_step) {
  const real_t dt = 1e-7;
  sim::Simulation s = make_sim(dt);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, 1.2 * R, 0, {2.2 * R + 1e-9, 0, 0}, {}, {}});
  EXPECT_EQ(s.create_bonds(params(), 1e-8), 1);
  auto& p = s.particles();
  auto slot = [&](ident_t id) { return static_cast<std::size_t>(p.slot_of(id)); };
  for (ident_t id : {0, 1}) {
    p.inv_mass[slot(id)] = 0;
    p.inv_inertia[slot(id)] = 0;
  }
  if (preload) {  // stretch, slip sideways, twist and bend for 1000 steps
    p.v[slot(1)] = {1e-3, 2e-3, -1e-3};
    p.omega[slot(1)] = {0.5, 2.0, -1.0};
    s.run(1000);
    p.v[slot(1)] = {};
    p.omega[slot(1)] = {};
    s.run(1);
  }
  Rigid out;
  out.before = s.bonds().load[0];
  out.n0 = out.before.n;
  const Vec3 V{0.3, -0.2, 0.1};
  const Vec3 axis = Vec3{1, 2, 3} / norm(Vec3{1, 2, 3});
  const Vec3 W = (theta_step / dt) * axis;
  for (int k = 0; k < steps; ++k) {
    const Vec3 c = 0.5 * (p.x[slot(0)] + p.x[slot(1)]);
    for (ident_t id : {0, 1}) {
      const auto sl = slot(id);
      const Vec3 target = c + V * dt + rotate(p.x[sl] - c, axis, theta_step);
      p.v[sl] = (1.0 / dt) * (target - p.x[sl]);
      p.omega[sl] = W;
    }
    s.step();
  }
  out.after = s.bonds().load[0];
  out.n1 = s.bonds().load[0].n;
  return out;
}

// Zero loads stay zero under a rigid motion of 1 rad in 10^4 steps (1e-4 rad per step). The
// remaining time-discretisation residual (parallel_bond.hpp, bond_kinematics) is of order
// theta_total theta_step^2 = 1e-8 of kb A d; a scheme that forgot the w x r terms or used the
// end-of-step normal would leave 1e-4 resp. 1e-5 of it.
TEST(BondObjectivity, RigidMotionKeepsZeroForceAndMoment) {
  const Rigid r = rigid_motion(false, 10000, 1e-4);
  const real_t d = 2.2 * R, Rb = 0.8 * R;
  const real_t A = pi * Rb * Rb, I = 0.25 * pi * Rb * Rb * Rb * Rb;
  const real_t f_scale = kn * A * d, m_scale = kn * I;  // a stretch of d, a bend of 1 rad
  EXPECT_LT(std::fabs(r.after.fn), 1e-7 * f_scale);
  EXPECT_LT(norm(r.after.fs), 1e-7 * f_scale);
  EXPECT_LT(std::fabs(r.after.mn), 1e-7 * m_scale);
  EXPECT_LT(norm(r.after.ms), 1e-7 * m_scale);
  EXPECT_GT(norm(r.n1 - r.n0), 0.5);  // the pair really turned
}

// Loads carried through a rigid rotation keep their magnitudes and turn with the pair. The
// preload (a slip of 2e-7 m, 1e-4 of d) is far above the discretisation residual (1e-8 of d) and
// far below what a non-objective update would add (about 5e-5 of d).
TEST(BondObjectivity, RigidMotionTurnsCarriedLoads) {
  const Rigid r = rigid_motion(true, 10000, 1e-4);
  const auto& b = r.before;
  const auto& a = r.after;
  ASSERT_GT(norm(b.fs), 0);
  ASSERT_GT(norm(b.ms), 0);
  ASSERT_GT(std::fabs(b.mn), 0);
  EXPECT_NEAR(a.fn, b.fn, 1e-5 * std::fabs(b.fn));
  EXPECT_NEAR(norm(a.fs), norm(b.fs), 1e-5 * norm(b.fs));
  EXPECT_NEAR(a.mn, b.mn, 1e-5 * std::fabs(b.mn));
  EXPECT_NEAR(norm(a.ms), norm(b.ms), 1e-5 * norm(b.ms));
  const Vec3 axis = Vec3{1, 2, 3} / norm(Vec3{1, 2, 3});
  const Vec3 fs_rot = rotate(b.fs, axis, 1.0), ms_rot = rotate(b.ms, axis, 1.0);
  EXPECT_LT(norm(a.fs - fs_rot), 1e-4 * norm(b.fs));
  EXPECT_LT(norm(a.ms - ms_rot), 1e-4 * norm(b.ms));
  EXPECT_LT(norm(r.n1 - rotate(r.n0, axis, 1.0)), 1e-9);
}

// Newton's third law: forces on the two grains equal and opposite, torques balanced about a
// common point (the origin): x_i x F + T_i + x_j x (-F) + T_j = 0.
TEST(BondNewton, ForcesOppositeTorquesBalanced) {
  const real_t dt = 1e-7;
  sim::Simulation s = make_sim(dt);
  s.add_particle({0, R, 0, {1e-3, 2e-3, 3e-3}, {0.01, -0.02, 0.03}, {50, -20, 10}});
  // 2.9 um apart; they may touch later, the contact obeys the same balance
  s.add_particle({1, 0.7 * R, 0, {2.6e-3, 2.5e-3, 3.3e-3}, {-0.02, 0.01, 0}, {-30, 40, 5}});
  ASSERT_EQ(s.create_bonds(params(), 1e-3), 1);
  for (int k = 0; k < 200; ++k) {
    s.step();
    const auto& p = s.particles();
    const auto i = static_cast<std::size_t>(p.slot_of(0)), j = static_cast<std::size_t>(p.slot_of(1));
    EXPECT_EQ(p.force[i].x, -p.force[j].x);
    EXPECT_EQ(p.force[i].y, -p.force[j].y);
    EXPECT_EQ(p.force[i].z, -p.force[j].z);
    const Vec3 m = cross(p.x[i], p.force[i]) + p.torque[i] + cross(p.x[j], p.force[j]) + p.torque[j];
    const real_t scale = norm(p.force[i]) * norm(p.x[i]) + norm(p.torque[i]) + norm(p.torque[j]);
    ASSERT_GT(scale, 0);
    EXPECT_LT(norm(m), 1e-12 * scale);
  }
}

// A bonded pair farther apart than the skin still interacts (bond rows are not Verlet rows).
TEST(BondRows, BondActsBeyondTheSkin) {
  sim::Simulation s = make_sim(1e-7);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R + 0.5 * R, 0, 0}, {0.1, 0, 0}, {}});
  ASSERT_EQ(s.create_bonds(params(), 0.6 * R), 1);
  s.run(10);  // a quarter period of the pair's oscillation is about 35 steps
  ASSERT_GT(0.5 * R, s.skin());
  const auto& p = s.particles();
  EXPECT_LT(p.force[static_cast<std::size_t>(p.slot_of(1))].x, 0);  // pulled back
}

TEST(BondCreation, ByGapToleranceOnlyOnceAndNeverAgain) {
  sim::Simulation s = make_sim(1e-7);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R - 1e-6, 0, 0}, {}, {}});  // overlapping
  s.add_particle({2, R, 0, {0, 2 * R + 1e-5, 0}, {}, {}});  // gap 10 um
  s.add_particle({3, R, 0, {0, 0, 2 * R + 1e-4}, {}, {}});  // gap 100 um
  EXPECT_EQ(s.create_bonds(params(), 2e-5), 2);
  EXPECT_EQ(s.bonds().id_i[0], 0);
  EXPECT_EQ(s.bonds().id_j[0], 1);
  EXPECT_EQ(s.bonds().id_j[1], 2);
  EXPECT_EQ(s.create_bonds(params(), 2e-5), 0);  // already bonded
  EXPECT_EQ(s.create_bonds(params(), 2e-4), 1);  // only (0, 3) is new
  // Rb = lambda min(R_i, R_j)
  EXPECT_DOUBLE_EQ(s.bonds().rb[0], 0.8 * R);
}

// A bonded grain removed from the run: its bonds end (mode `removed`, not counted as broken in
// tension or shear) and the partner feels nothing more.
TEST(BondRows, RemovedGrainEndsItsBonds) {
  sim::Simulation s = make_sim(1e-7);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  s.add_particle({1, R, 0, {2 * R + 1e-9, 0, 0}, {0.1, 0, 0}, {}});
  s.add_particle({2, R, 0, {0, 2 * R + 1e-9, 0}, {}, {}});
  ASSERT_EQ(s.create_bonds(params(), 1e-8), 2);
  s.run(10);
  s.remove_particles({1});
  s.run(1);
  const sim::BondCounts c = s.bond_counts();
  EXPECT_EQ(c.intact, 1);
  EXPECT_EQ(c.removed, 1);
  EXPECT_EQ(c.tension + c.shear, 0);
  s.run(5);
  // only the bond (0, 2) acts now: the two forces cancel exactly
  const auto& p = s.particles();
  const Vec3 f0 = p.force[static_cast<std::size_t>(p.slot_of(0))], f2 = p.force[static_cast<std::size_t>(p.slot_of(2))];
  EXPECT_GT(norm(f0), 0);
  EXPECT_EQ(f0.x, -f2.x);
  EXPECT_EQ(f0.y, -f2.y);
  EXPECT_EQ(f0.z, -f2.z);
}

sim::BondParams weak_params() {
  sim::BondParams b = params();
  b.tensile = {sim::StrengthKind::weibull, 2e5, 3};
  b.shear = {sim::StrengthKind::normal, 4e5, 1e5};
  b.seed = 7;
  return b;
}

// A small bonded cluster (4 x 4 x 4 touching spheres) dropped on a floor and shaken apart:
// bitwise the same on 1 and 2 threads, with bonds breaking in both modes on the way.
struct ClusterRun {
  std::vector<Vec3> x, v, w;
  std::vector<contact::bond::BondLoad> loads;
  sim::BondCounts counts;
};
ClusterRun cluster(int threads) {
  omp_set_num_threads(threads);
  sim::Simulation s = make_sim(2e-7, {0, 0, -9.81}, 0);
  s.add_wall(test::plane({0, 0, 0}, {0, 0, 1}));
  CounterRng rng{3, 1, 0};
  int id = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) {
        const Vec3 x{a * 2 * R, b * 2 * R, R + 1e-4 + c * 2 * R};
        s.add_particle({id++, R, 0, x, {rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), -0.5}, {}});
      }
  EXPECT_EQ(s.create_bonds(weak_params(), 1e-9), 144);
  s.run(4000);
  ClusterRun out;
  const auto& p = s.particles();
  for (ident_t k = 0; k < id; ++k) {
    const auto sl = static_cast<std::size_t>(p.slot_of(k));
    out.x.push_back(p.x[sl]);
    out.v.push_back(p.v[sl]);
    out.w.push_back(p.omega[sl]);
  }
  out.loads = s.bonds().load;
  out.counts = s.bond_counts();
  return out;
}

TEST(BondThreads, ClusterBitwiseOnOneAndTwoThreads) {
  const ClusterRun a = cluster(1), b = cluster(2);
  EXPECT_GT(a.counts.tension + a.counts.shear, 0);
  EXPECT_GT(a.counts.intact, 0);
  EXPECT_EQ(a.counts.tension, b.counts.tension);
  EXPECT_EQ(a.counts.shear, b.counts.shear);
  ASSERT_EQ(a.x.size(), b.x.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.w.data(), b.w.data(), a.w.size() * sizeof(Vec3)), 0);
  ASSERT_EQ(a.loads.size(), b.loads.size());
  EXPECT_EQ(std::memcmp(a.loads.data(), b.loads.data(), a.loads.size() * sizeof(a.loads[0])), 0);
}

// Strength draws: a function of (seed, pair) only, with the distribution's mean.
TEST(BondStrengthDraw, DistributionsAndIndependenceOfOrder) {
  const sim::StrengthDistribution nrm{sim::StrengthKind::normal, 1e6, 2e5};
  const sim::StrengthDistribution wei{sim::StrengthKind::weibull, 1e6, 4};
  const int n = 40000;
  real_t sn = 0, sn2 = 0, sw = 0;
  int below_median = 0;
  const real_t scale = 1e6 / std::tgamma(1.0 + 0.25);
  const real_t median = scale * std::pow(std::log(2.0), 0.25);
  for (int k = 0; k < n; ++k) {
    const real_t a = sim::draw_strength(nrm, 11, sim::kTensileStream, k, k + 1);
    const real_t b = sim::draw_strength(wei, 11, sim::kShearStream, k, k + 1);
    ASSERT_GT(a, 0);
    ASSERT_GT(b, 0);
    sn += a;
    sn2 += a * a;
    sw += b;
    below_median += b < median;
  }
  const real_t mean = sn / n, sd = std::sqrt(sn2 / n - mean * mean);
  EXPECT_NEAR(mean, 1e6, 4 * 2e5 / std::sqrt(n));  // 4 standard errors
  EXPECT_NEAR(sd, 2e5, 0.02 * 2e5);
  EXPECT_NEAR(sw / n, 1e6, 0.01 * 1e6);
  EXPECT_NEAR(static_cast<real_t>(below_median) / n, 0.5, 4 * 0.5 / std::sqrt(n));
  // same pair, same value; another seed or pair, another value
  EXPECT_EQ(sim::draw_strength(wei, 11, sim::kShearStream, 5, 9), sim::draw_strength(wei, 11, sim::kShearStream, 5, 9));
  EXPECT_NE(sim::draw_strength(wei, 11, sim::kShearStream, 5, 9), sim::draw_strength(wei, 12, sim::kShearStream, 5, 9));
  EXPECT_NE(sim::draw_strength(wei, 11, sim::kShearStream, 5, 9),
            sim::draw_strength(wei, 11, sim::kShearStream, 5, 10));
}

void expect_rejected(const sim::BondParams& b, real_t gap, const std::string& word) {
  sim::Simulation s = make_sim(1e-7);
  s.add_particle({0, R, 0, {0, 0, 0}, {}, {}});
  try {
    s.create_bonds(b, gap);
    ADD_FAILURE() << "accepted, expected an error naming " << word;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(BondInput, BadParametersAreRejected) {
  sim::BondParams b = params();
  b.kn = -1;
  expect_rejected(b, 0, "normal_stiffness");
  b = params();
  b.ks = 0;
  expect_rejected(b, 0, "shear_stiffness");
  b = params();
  b.lambda = -0.5;
  expect_rejected(b, 0, "radius_multiplier");
  b = params();
  b.lambda = std::nan("");
  expect_rejected(b, 0, "radius_multiplier");
  b = params();
  b.tensile.mean = -1;
  expect_rejected(b, 0, "tensile_strength");
  b = params();
  b.shear.mean = 0;
  expect_rejected(b, 0, "shear_strength");
  b = params();
  b.shear = {sim::StrengthKind::normal, 1e6, -1};
  expect_rejected(b, 0, "standard deviation");
  b = params();
  b.tensile = {sim::StrengthKind::weibull, 1e6, 0};
  expect_rejected(b, 0, "Weibull shape");
  expect_rejected(params(), -1e-6, "gap_tolerance");
}

}  // namespace
