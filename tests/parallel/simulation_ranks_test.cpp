// A decomposed Simulation (set_comm) on 1 to 4 in-process ranks (LocalComm) against the serial run
// of the same case (tests/parallel/simulation_cases.hpp): every grain's position, velocity, spin,
// orientation, force and torque, every wall's force, torque and contact count, and the contact and
// bond counts must be bitwise those of the serial run (docs/parallel.md "Why the answer will not
// depend on the rank count"). The serial run is the reference: a sum taken in rank order, a
// history lost at a migration, a pair missed or doubled across a cut or seam would show as a
// last-bit difference that then grows.
#include <gtest/gtest.h>

#include <cstdio>
#include <mutex>

#include "granum/parallel/local_comm.hpp"
#include "parallel/simulation_cases.hpp"

using namespace granum;
using test::Outcome;

namespace {

// ranks in-process ranks of `threads` threads each; the walls and statistics of every rank must
// agree (they are over all ranks).
Outcome decomposed(const test::SimulationCase& c, int ranks, int threads, std::vector<std::string>& fails) {
  Outcome o;
  std::mutex m;
  parallel::LocalComm::run(ranks, [&](parallel::Comm& comm) {
    omp_set_num_threads(threads);
    auto s = c.build();
    s->set_comm(&comm);
    const std::vector<test::Stats> series = test::run_sampled(*s, c.steps, c.act);
    const test::Stats end = test::stats_of(*s);
    const std::lock_guard<std::mutex> lock(m);
    test::collect(*s, o);
    if (o.walls.empty()) {
      o.walls = s->walls();
      o.stats = end;
      o.series = series;
    }
    const std::string me = "rank " + std::to_string(comm.rank());
    for (std::size_t w = 0; w < o.walls.size(); ++w)
      if (!test::same_bits(o.walls[w].force, s->walls()[w].force))
        fails.push_back(me + " has another force on wall " + std::to_string(w));
    if (!test::same_bits(o.stats, end)) fails.push_back(me + " has other statistics at the end");
    for (std::size_t k = 0; k < series.size() && k < o.series.size(); ++k)
      if (!test::same_bits(o.series[k], series[k])) {
        fails.push_back(me + " has other statistics at step " + std::to_string(100 * (k + 1)));
        break;
      }
  });
  return o;
}

// Every rank count from 1 to 4 on one thread, and 2 ranks of 2 threads with every loop shared.
Outcome check_on_ranks(const test::SimulationCase& c) {
  const Outcome ref = test::serial(c.build, c.steps, c.act);
  auto check = [&](int ranks, int threads) {
    std::vector<std::string> fails;
    const Outcome got = decomposed(c, ranks, threads, fails);
    for (const auto& f : test::differences(ref, got)) fails.push_back(f);
    for (const auto& f : fails) ADD_FAILURE() << c.name << ", " << ranks << " ranks x " << threads << " threads: " << f;
    if (ranks > 1) {
      EXPECT_GT(got.migrated, 0) << c.name << ": no grain crossed a cut on " << ranks << " ranks";
      EXPECT_GT(got.ghosts, 0) << c.name << ": no ghosts on " << ranks << " ranks";
    }
  };
  for (int ranks = 1; ranks <= 4; ++ranks) check(ranks, 1);
  check(2, 2);
  return ref;
}

}  // namespace

TEST(DecomposedSimulation, APourIntoABoxIsTheSerialRunOnOneToFourRanks) {
  const Outcome ref = check_on_ranks(test::simulation_cases()[0]);
  EXPECT_GT(ref.stats.wall_contacts, 20) << "the pour never reached the floor";
  EXPECT_GT(ref.stats.contacts, 100) << "too few contacts to test anything";
  EXPECT_EQ(ref.grains.size(), 400u - 44u + 30u) << "grains removed and added";
}

TEST(DecomposedSimulation, ACollidingPeriodicGasIsTheSerialRunOnOneToFourRanks) {
  const Outcome ref = check_on_ranks(test::simulation_cases()[1]);
  std::int64_t sampled = 0;
  for (const auto& st : ref.series) sampled += st.contacts;
  EXPECT_GT(sampled, 100) << "too few collisions to test anything";
}

TEST(DecomposedSimulation, ABondedBarThatBreaksIsTheSerialRunOnOneToFourRanks) {
  const Outcome ref = check_on_ranks(test::simulation_cases()[2]);
  std::printf("bonded bar: %lld intact, %lld broken in tension, %lld in shear, %lld removed\n",
              static_cast<long long>(ref.stats.bonds.intact), static_cast<long long>(ref.stats.bonds.tension),
              static_cast<long long>(ref.stats.bonds.shear), static_cast<long long>(ref.stats.bonds.removed));
  EXPECT_GT(ref.stats.bonds.intact, 10) << "the bar fell apart entirely";
  EXPECT_GT(ref.stats.bonds.tension + ref.stats.bonds.shear, 10) << "too few bonds broke to test breakage across ranks";
  EXPECT_GT(ref.stats.bonds.removed, 5) << "the removed grains took no bonds with them";
}

TEST(DecomposedSimulation, BondsAreMadeBeforeTheRunIsDecomposed) {
  parallel::LocalComm::run(2, [](parallel::Comm& comm) {
    auto s = test::bonded_bar();
    s->set_comm(&comm);
    sim::BondParams b;
    b.kn = b.ks = 1e11;
    b.tensile.mean = b.shear.mean = 1e6;
    try {
      s->create_bonds(b, 1e-6);
      ADD_FAILURE() << "no error";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("before the run is decomposed"), std::string::npos) << e.what();
    }
  });
}
