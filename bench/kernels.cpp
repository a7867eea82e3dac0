// Google Benchmark kernels: the Hertz-Mindlin + cdt contact law on one contact, the parallel bond
// on one bond row, the neighbour-list build of the lattice case, and whole steps of the lattice
// case with and without parallel bonds between all lattice neighbours (bond rows per second).
#include <benchmark/benchmark.h>

#include "granum/contact/bond/parallel_bond.hpp"
#include "granum/contact/contact_law.hpp"
#include "granum/neighbor/neighbor_list.hpp"
#include "lattice_case.hpp"

using namespace granum;

static void BM_HertzMindlinCdt(benchmark::State& st) {
  state::MaterialTable mt;
  mt.add(bench::sand_material());
  state::PairParams pp = mt.mix(0, 0);
  auto cfg = contact::ContactLawConfig::preset("hertz_mindlin");
  contact::prepare_pair(cfg, pp);
  const real_t r = 0.00025, mass = 2650 * 4.0 / 3.0 * pi * r * r * r, inv_i = 1 / (0.4 * mass * r * r);
  contact::ContactHistory h{};
  real_t dist = 2 * r * (1 - 1e-4);
  using Law = contact::Law<contact::Hertz, contact::MindlinTangential, contact::CdtRolling>;
  for (auto _ : st) {
    benchmark::DoNotOptimize(dist);
    const auto g =
        contact::pair_geometry({dist, 0, 0}, dist, r, r, mass, mass, inv_i, inv_i, {0, 1e-3, 0}, {}, {0, 0, 1}, {});
    auto f = Law::evaluate(g, pp, h, 1e-7);
    benchmark::DoNotOptimize(f);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_HertzMindlinCdt);

static void BM_NeighborBuild(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  sim::Simulation s = bench::lattice_case(n, n, n);
  neighbor::CellList cl;
  neighbor::PairList pl;
  for (auto _ : st) {
    cl.build(s.particles(), s.config().domain, 0.0001, pl);
    benchmark::DoNotOptimize(pl.i.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(s.particles().size()));
}
BENCHMARK(BM_NeighborBuild)->Arg(22)->Arg(46)->Unit(benchmark::kMillisecond);

// One bond row as bond_forces() does it: kinematics, rotation and increment, stresses, breakage
// test, forces and torques.
static void BM_ParallelBondRow(benchmark::State& st) {
  namespace bb = contact::bond;
  const real_t r = 0.00025;
  bb::BondLoad ld{};
  const bb::Section sec = bb::section_of(r);
  real_t dist = 2 * r * (1 - 1e-4);
  for (auto _ : st) {
    benchmark::DoNotOptimize(dist);
    const bb::BondKinematics k =
        bb::bond_kinematics({dist, 1e-9, 0}, dist, r, r, {0, 1e-3, 0}, {}, {0, 0, 1}, {1, 0, 0}, 1e-7);
    bb::update(ld, k, sec, 1e14, 5e13, 1e-7);
    const bb::BreakMode m = bb::breakage(bb::stress(ld, sec), 1e30, 1e30, bb::Criterion::tension_shear);
    benchmark::DoNotOptimize(m);
    auto f = bb::forces(ld, k);
    benchmark::DoNotOptimize(f);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ParallelBondRow);

// Whole steps of the lattice case (n^3 grains); with bonds = 1 every lattice neighbour pair is
// bonded (3 n^3 - 3 n^2 bonds, unbreakable, kb_n = 1e13 Pa/m). Items: grains x steps without
// bonds, bond rows x steps with them; the difference of the two times per step is the bond cost.
static void BM_LatticeStep(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const bool bonded = st.range(1) != 0;
  sim::Simulation s = bench::lattice_case(n, n, n);
  if (bonded) {
    sim::BondParams bp;
    bp.kn = 1e13;
    bp.ks = 5e12;
    bp.lambda = 0.5;
    bp.tensile = {sim::StrengthKind::constant, 1e300, 0};
    bp.shear = {sim::StrengthKind::constant, 1e300, 0};
    s.create_bonds(bp, 1e-9);
  }
  s.compute_forces();
  for (auto _ : st) s.step();
  st.counters["bonds"] = static_cast<double>(s.bonds().size());
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(bonded ? s.bonds().size() : s.particles().size()));
}
BENCHMARK(BM_LatticeStep)->Args({22, 0})->Args({22, 1})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
