// Google Benchmark kernels: the Hertz-Mindlin + cdt contact law on one contact, and the
// neighbour-list build of the lattice case.
#include <benchmark/benchmark.h>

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

BENCHMARK_MAIN();
