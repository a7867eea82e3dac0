// The cases of the decomposed-Simulation tests (verify_decomposed_simulation on in-process ranks,
// mpi_decomposed_simulation on MPI ranks): each builds the same Simulation on every rank; its
// outcome (every grain's record by id, the walls, the contact and bond counts) is compared bit for
// bit with the serial run of the same case.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "granum/core/rng.hpp"
#include "granum/measure/wall_load.hpp"
#include "granum/protocol/pressure_servo.hpp"
#include "helpers.hpp"

namespace granum::test {

// The run's statistics, which are over all ranks (collective) in a decomposed run: every rank must
// hold the serial bits.
struct Stats {
  std::int64_t grains = 0, contacts = 0, wall_contacts = 0;
  real_t kinetic = 0, rotational = 0, bond_energy = 0, coordination = 0, max_speed = 0, rayleigh = 0;
  real_t max_overlap = 0;  // the diagnostics' largest overlap ratio
  // the first wall's load and contact stiffness (measure/wall_load.hpp, protocol/pressure_servo.hpp):
  // over every rank's rows in a decomposed run
  real_t wall_normal = 0, wall_stiffness = 0, wall_damping = 0;
  sim::BondCounts bonds;
  // Simulation::critical_step (a replica's in a decomposed run)
  real_t critical_dt = 0, critical_mean_springs = 0;
  std::int64_t critical_id = 0, critical_springs = 0;
};

inline Stats stats_of(sim::Simulation& s) {
  Stats t;
  t.grains = s.grain_count();
  t.contacts = s.contact_count();
  t.wall_contacts = s.wall_contact_count();
  t.kinetic = s.kinetic_energy();
  t.rotational = s.rotational_energy();
  t.bond_energy = s.bond_energy();
  t.coordination = s.coordination_number();
  t.max_speed = s.max_speed();
  t.rayleigh = s.rayleigh_step();
  t.max_overlap = s.diagnostics().max_overlap_ratio;
  if (!s.walls().empty()) {
    t.wall_normal = measure::wall_load(s, 0).normal;
    const protocol::WallStiffness k = protocol::wall_contact_stiffness(s, 0);
    t.wall_stiffness = k.k;
    t.wall_damping = k.c;
  }
  t.bonds = s.bond_counts();
  const sim::CriticalStep cs = s.critical_step();
  t.critical_dt = cs.dt;
  t.critical_mean_springs = cs.mean_springs;
  t.critical_id = cs.id;
  t.critical_springs = cs.springs;
  return t;
}

struct Outcome {
  std::map<ident_t, state::GrainRecord> grains;  // every rank's owned grains
  std::vector<walls::Wall> walls;
  Stats stats;                // at the end
  std::vector<Stats> series;  // every 100 steps
  std::int64_t migrated = 0, ghosts = 0;
};

using Build = std::unique_ptr<sim::Simulation> (*)();
// What a case does to its simulation after `step` steps (every 100), the same call on every rank.
using Act = void (*)(sim::Simulation&, int step);

// This rank's grains, and its share of the migration and ghost counts.
inline void collect(const sim::Simulation& s, Outcome& o) {
  const auto& p = s.particles();
  for (std::size_t k = 0; k < p.n_owned(); ++k) o.grains[p.id[k]] = p.record(k);
  o.migrated += s.decomposition().migrated;
  o.ghosts += static_cast<std::int64_t>(p.n_ghosts());
}

// steps, with the statistics every 100 steps
inline std::vector<Stats> run_sampled(sim::Simulation& s, int steps, Act act) {
  std::vector<Stats> series;
  for (int k = 0; k < steps; k += 100) {
    s.run(std::min(100, steps - k));
    series.push_back(stats_of(s));
    if (act) {  // and again right after it: the statistics of grains just added or removed
      act(s, k + 100);
      series.push_back(stats_of(s));
    }
  }
  return series;
}

inline Outcome serial(Build build, int steps, Act act) {
  omp_set_num_threads(1);
  auto s = build();
  Outcome o;
  o.series = run_sampled(*s, steps, act);
  o.stats = stats_of(*s);
  collect(*s, o);
  o.walls = s->walls();
  return o;
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// What differs between the serial outcome and a decomposed one (empty: bitwise the same).
inline std::vector<std::string> differences(const Outcome& ref, const Outcome& got) {
  std::vector<std::string> out;
  auto differ = [&](bool same, const std::string& what) {
    if (!same) out.push_back(what);
  };
  differ(got.grains.size() == ref.grains.size(), "grains lost or doubled: " + std::to_string(got.grains.size()) +
                                                     " instead of " + std::to_string(ref.grains.size()));
  int bad = 0;
  for (const auto& [id, g] : ref.grains) {
    const auto it = got.grains.find(id);
    if (it == got.grains.end()) {
      if (bad++ < 3) out.push_back("grain " + std::to_string(id) + " is missing");
      continue;
    }
    const state::GrainRecord& h = it->second;
    const bool ok = same_bits(g.x, h.x) && same_bits(g.v, h.v) && same_bits(g.omega, h.omega) && same_bits(g.q, h.q) &&
                    same_bits(g.force, h.force) && same_bits(g.torque, h.torque) && g.contacts == h.contacts;
    if (!ok && bad++ < 3) {
      std::ostringstream s;
      s.precision(17);
      s << "grain " << id << " differs: x " << g.x.x << " " << g.x.y << " " << g.x.z << " vs " << h.x.x << " " << h.x.y
        << " " << h.x.z << ", |dF| " << norm(g.force - h.force);
      out.push_back(s.str());
    }
  }
  differ(bad == 0, std::to_string(bad) + " grains differ");
  differ(got.walls.size() == ref.walls.size(), "another wall count");
  for (std::size_t w = 0; w < ref.walls.size() && w < got.walls.size(); ++w) {
    differ(same_bits(ref.walls[w].force, got.walls[w].force), "force on wall " + std::to_string(w));
    differ(same_bits(ref.walls[w].torque, got.walls[w].torque), "torque on wall " + std::to_string(w));
    differ(ref.walls[w].contacts == got.walls[w].contacts, "contacts on wall " + std::to_string(w));
  }
  auto stats = [&](const Stats& x, const Stats& y, const std::string& when) {
    auto count = [&](std::int64_t u, std::int64_t v, const char* what) {
      differ(u == v, std::string(what) + when + ": " + std::to_string(v) + " instead of " + std::to_string(u));
    };
    auto value = [&](real_t u, real_t v, const char* what) {
      std::ostringstream m;
      m.precision(17);
      m << what << when << ": " << v << " instead of " << u;
      differ(same_bits(u, v), m.str());
    };
    count(x.grains, y.grains, "grains");
    count(x.contacts, y.contacts, "pair contacts");
    count(x.wall_contacts, y.wall_contacts, "wall contacts");
    count(x.bonds.intact, y.bonds.intact, "intact bonds");
    count(x.bonds.tension, y.bonds.tension, "bonds broken in tension");
    count(x.bonds.shear, y.bonds.shear, "bonds broken in shear");
    count(x.bonds.removed, y.bonds.removed, "bonds of removed grains");
    value(x.kinetic, y.kinetic, "kinetic energy");
    value(x.rotational, y.rotational, "rotational energy");
    value(x.bond_energy, y.bond_energy, "bond energy");
    value(x.coordination, y.coordination, "coordination number");
    value(x.max_speed, y.max_speed, "largest speed");
    value(x.rayleigh, y.rayleigh, "Rayleigh step");
    value(x.max_overlap, y.max_overlap, "largest overlap ratio");
    value(x.wall_normal, y.wall_normal, "normal load on the first wall");
    value(x.wall_stiffness, y.wall_stiffness, "contact stiffness on the first wall");
    value(x.wall_damping, y.wall_damping, "contact damping on the first wall");
    value(x.critical_dt, y.critical_dt, "critical step");
    value(x.critical_mean_springs, y.critical_mean_springs, "springs a grain (critical step)");
    count(x.critical_id, y.critical_id, "grain of the critical step");
    count(x.critical_springs, y.critical_springs, "springs of the critical step's grain");
  };
  stats(ref.stats, got.stats, " at the end");
  differ(ref.series.size() == got.series.size(), "another number of samples");
  for (std::size_t k = 0; k < ref.series.size() && k < got.series.size() && out.size() < 12; ++k)
    stats(ref.series[k], got.series[k], " at sample " + std::to_string(k + 1));
  return out;
}

// Random grains without overlap in [lo, hi], radii in [r0, r1], random velocity and spin.
inline void scatter(sim::Simulation& s, int n, Vec3 lo, Vec3 hi, real_t r0, real_t r1, real_t speed,
                    std::uint64_t seed) {
  CounterRng rng{seed, 1, 0};
  std::vector<Vec3> xs;
  std::vector<real_t> rs;
  while (static_cast<int>(xs.size()) < n) {
    const real_t r = rng.uniform(r0, r1);
    const Vec3 x{rng.uniform(lo.x + r, hi.x - r), rng.uniform(lo.y + r, hi.y - r), rng.uniform(lo.z + r, hi.z - r)};
    bool free = true;
    for (std::size_t k = 0; k < xs.size() && free; ++k) free = norm(x - xs[k]) > r + rs[k];
    if (!free) continue;
    xs.push_back(x);
    rs.push_back(r);
    const Vec3 v{rng.uniform(-speed, speed), rng.uniform(-speed, speed), rng.uniform(-speed, speed)};
    const Vec3 w{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)};
    s.add_particle({static_cast<ident_t>(xs.size() - 1), r, 0, x, v, w});
  }
}

// 400 grains of 1 to 1.5 mm fall into a box of five planes, 20 x 20 mm: Hertz-Mindlin + cdt (the
// vector kernel), cut along the height, through which the grains fall and settle.
inline std::unique_ptr<sim::Simulation> pour() {
  state::MaterialTable mt;
  mt.add(test::material(5e7, 0.3, 2500, 0.5, 0.5, 0.05));
  mt.add(test::rigid(0.5, 0.5, 0.05));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("hertz_mindlin");
  cfg.dt = 1e-5;
  cfg.parallel_min = 0;
  auto s = std::make_unique<sim::Simulation>(mt, cfg);
  constexpr real_t L = 0.02;
  s->add_wall(test::plane({0, 0, 0}, {0, 0, 1}));
  s->add_wall(test::plane({0, 0, 0}, {1, 0, 0}));
  s->add_wall(test::plane({L, 0, 0}, {-1, 0, 0}));
  s->add_wall(test::plane({0, 0, 0}, {0, 1, 0}));
  s->add_wall(test::plane({0, L, 0}, {0, -1, 0}));
  scatter(*s, 400, {0, 0, 0}, {L, L, 0.07}, 1e-3, 1.5e-3, 0.5, 7);
  for (std::size_t k = 0; k < s->particles().n_owned(); ++k) s->particles().v[k].z -= 1.0;
  return s;
}

// n colliding grains of r0 to r1 scattered at speeds up to `speed` in a box from the origin to hi,
// periodic along x, y and z, without gravity: the linear law (the scalar rows).
inline std::unique_ptr<sim::Simulation> periodic_box_gas(Vec3 hi, int n, real_t r0, real_t r1, real_t speed,
                                                         std::uint64_t seed) {
  state::MaterialTable mt;
  mt.add(test::material(1e7, 0.3, 2500, 0.3, 0.4, 0.02));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.dt = 1e-5;
  cfg.gravity = {};
  cfg.parallel_min = 0;
  cfg.domain.lo = {0, 0, 0};
  cfg.domain.hi = hi;
  cfg.domain.periodic[0] = cfg.domain.periodic[1] = cfg.domain.periodic[2] = true;
  auto s = std::make_unique<sim::Simulation>(mt, cfg);
  scatter(*s, n, {0, 0, 0}, hi, r0, r1, speed, seed);
  return s;
}

// 520 grains (solid fraction 0.35) in a box periodic along x, y and z, 40 x 16 x 16 mm, cut along
// the periodic x, so pairs and ghosts cross the seam.
inline std::unique_ptr<sim::Simulation> periodic_gas() {
  return periodic_box_gas({0.04, 0.016, 0.016}, 520, 1e-3, 1.4e-3, 1.5, 11);
}

// 40 grains of 0.5 to 0.7 mm in a box periodic along x, y and z of 6 x 4 x 4 mm, a period only a
// little longer than twice the interaction range (2 R_max + skin): on one rank most grains pair
// through their own images; on 2 ranks a slab of 3 mm sees the other's grains through both of
// their images, on 3 and 4 the slabs are thinner than the halo and a rank's own grains come within
// reach across the seam (cases the halo once refused).
inline std::unique_ptr<sim::Simulation> short_periodic_gas() {
  return periodic_box_gas({0.006, 0.004, 0.004}, 40, 0.5e-3, 0.7e-3, 2.0, 17);
}

// A bonded bar of 12 x 3 x 3 touching grains (1 mm), spun and stretched so that bonds break, in
// free space, cut along its length: bonds span the cuts, break on the ranks of both grains, and
// their grains fly apart across them.
inline std::unique_ptr<sim::Simulation> unbonded_bar() {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500, 0.5, 0.3, 0));
  sim::SimulationConfig cfg;
  cfg.law = contact::ContactLawConfig::preset("linear");
  cfg.dt = 5e-7;
  cfg.gravity = {};
  cfg.parallel_min = 0;
  auto s = std::make_unique<sim::Simulation>(mt, cfg);
  constexpr real_t R = 1e-3;
  ident_t id = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        const Vec3 x{2 * R * i, 2 * R * j, 2 * R * k};
        // stretched along x and spun about z: the ends pull apart
        const Vec3 v{1.6 * (i - 5.5) / 5.5, -0.6 * (i - 5.5) / 5.5, 0.1 * (j - 1)};
        s->add_particle({id++, R, 0, x, v, {0, 0, 40.0 * (k - 1)}});
      }
  return s;
}

inline sim::BondParams bar_bonds() {
  sim::BondParams b;
  b.kn = 2e11;
  b.ks = 1e11;
  b.lambda = 0.8;
  b.tensile = {sim::StrengthKind::weibull, 1.5e6, 3};
  b.shear = {sim::StrengthKind::weibull, 2e6, 3};
  b.seed = 5;
  return b;
}

inline std::unique_ptr<sim::Simulation> bonded_bar() {
  auto s = unbonded_bar();
  s->create_bonds(bar_bonds(), 1e-6);
  return s;
}

// The pour loses every ninth grain at step 2000 and gains 30 grains above the box at step 2500.
inline void pour_act(sim::Simulation& s, int step) {
  if (step == 2000) {
    std::vector<ident_t> ids;
    for (ident_t id = 4; id < 400; id += 9) ids.push_back(id);
    s.remove_particles(ids);
  }
  if (step == 2500) {
    CounterRng rng{13, 2, 0};
    for (int k = 0; k < 30; ++k) {
      const Vec3 x{0.002 + 0.004 * (k % 5), 0.003 + 0.007 * ((k / 5) % 3), 0.08 + 0.005 * (k / 15)};
      s.add_particle({-1, rng.uniform(1e-3, 1.5e-3), 0, x, {0, 0, -0.5}, {}});
    }
  }
}

// The bar loses every tenth grain at step 1500: their bonds end as removed.
inline void bar_act(sim::Simulation& s, int step) {
  if (step != 1500) return;
  std::vector<ident_t> ids;
  for (ident_t id = 3; id < 108; id += 10) ids.push_back(id);
  s.remove_particles(ids);
}

// The bar of the bonded case, bonded while it runs (on every rank in a decomposed run, Runner's
// [bonds] at_stage): at step 100 its pairs within 10 um, those across its width and height (its
// neighbours along it pull apart at 0.29 m/s, 15 um by then), at step 1200 again within 400 um,
// which bonds the neighbours along it, apart by then; every tenth grain removed at step 1500; at
// step 2500 within 400 um once more, after bonds broke (one that broke is never made again).
inline void bar_bond_act(sim::Simulation& s, int step) {
  if (step == 100) s.create_bonds(bar_bonds(), 1e-5);
  if (step == 1200 || step == 2500) s.create_bonds(bar_bonds(), 4e-4);
  bar_act(s, step);
}

struct SimulationCase {
  const char* name;
  Build build;
  int steps;
  Act act;
  bool crosses_cuts = true;  // its grains cross the cuts on 2 ranks (the bar bonded as it runs flies apart from them)
};

inline const std::vector<SimulationCase>& simulation_cases() {
  static const std::vector<SimulationCase> v{{"pour", &pour, 4000, &pour_act},
                                             {"periodic gas", &periodic_gas, 3000, nullptr},
                                             {"bonded bar", &bonded_bar, 3000, &bar_act},
                                             {"bar bonded while it runs", &unbonded_bar, 3000, &bar_bond_act, false},
                                             {"short periodic gas", &short_periodic_gas, 3000, nullptr}};
  return v;
}

}  // namespace granum::test
