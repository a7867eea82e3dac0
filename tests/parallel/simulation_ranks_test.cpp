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

#include "granum/measure/contact_energy.hpp"
#include "granum/measure/wall_load.hpp"
#include "granum/parallel/local_comm.hpp"
#include "granum/protocol/pressure_servo.hpp"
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
        fails.push_back(me + " has other statistics at sample " + std::to_string(k + 1));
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
      if (c.crosses_cuts) {
        EXPECT_GT(got.migrated, 0) << c.name << ": no grain crossed a cut on " << ranks << " ranks";
      }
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
  // With an act, the series has two samples a 100 steps: before the act and after it. Adding grains
  // (step 2500) leaves the contacts as they are until the next step; removing grains (step 2000)
  // ends theirs. This holds the serial run itself to the physics, not only to the decomposed one.
  ASSERT_GE(ref.series.size(), 50u);
  EXPECT_GT(ref.series[48].contacts, 0);
  EXPECT_EQ(ref.series[49].contacts, ref.series[48].contacts) << "grains added without a step changed the contacts";
  EXPECT_EQ(ref.series[49].wall_contacts, ref.series[48].wall_contacts);
  EXPECT_EQ(ref.series[49].grains, ref.series[48].grains + 30);
  EXPECT_LT(ref.series[39].contacts, ref.series[38].contacts) << "removed grains kept their contacts";
  EXPECT_EQ(ref.series[39].grains, ref.series[38].grains - 44);
}

TEST(DecomposedSimulation, ACollidingPeriodicGasIsTheSerialRunOnOneToFourRanks) {
  const Outcome ref = check_on_ranks(test::simulation_cases()[1]);
  std::int64_t sampled = 0;
  for (const auto& st : ref.series) sampled += st.contacts;
  EXPECT_GT(sampled, 100) << "too few collisions to test anything";
}

TEST(DecomposedSimulation, AGasInAShortPeriodicBoxIsTheSerialRunOnOneToFourRanks) {
  const Outcome ref = check_on_ranks(test::simulation_cases()[4]);
  std::int64_t sampled = 0;
  for (const auto& st : ref.series) sampled += st.contacts;
  EXPECT_GT(sampled, 10) << "too few collisions to test anything";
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

TEST(DecomposedSimulation, BondsMadeWhileItRunsAreTheSerialRunsOnOneToFourRanks) {
  const Outcome ref = check_on_ranks(test::simulation_cases()[3]);
  // samples 2k and 2k + 1: before and after the act at step 100 (k + 1)
  const test::Stats &before = ref.series[0], &made = ref.series[1], &more = ref.series[22], &again = ref.series[23],
                    &late = ref.series[48];
  EXPECT_EQ(before.bonds.intact, 0) << "the bar had bonds before its first creation";
  EXPECT_GT(made.bonds.intact, 100) << "the first creation bonded too few pairs";
  EXPECT_GT(again.bonds.intact, more.bonds.intact) << "the second creation at step 1200 added no bond";
  EXPECT_GT(late.bonds.tension + late.bonds.shear, 0) << "no bond broke before the third creation";
  EXPECT_LT(made.critical_dt, before.critical_dt) << "the bonds did not lower the critical step";
  std::printf(
      "bar bonded while it runs: %lld bonds at step 100, %lld more at step 1200, %lld more at step 2500 after "
      "%lld broke; critical step %.4g s with bonds, %.4g s before\n",
      static_cast<long long>(made.bonds.intact), static_cast<long long>(again.bonds.intact - more.bonds.intact),
      static_cast<long long>(ref.series[49].bonds.intact - late.bonds.intact),
      static_cast<long long>(late.bonds.tension + late.bonds.shear), made.critical_dt, before.critical_dt);
}

namespace {

// What the replica of a decomposed run must hold: the serial run's grains, touching rows with
// their forces and histories, wall rows, bonds, and so every measurement read from them.
void expect_replica_is(const sim::Simulation& ref, const sim::Simulation& r, const std::string& what) {
  const auto& p = ref.particles();
  const auto& q = r.particles();
  ASSERT_EQ(q.n_owned(), p.n_owned()) << what;
  ASSERT_EQ(q.n_ghosts(), 0u) << what;
  int bad = 0;
  for (std::size_t k = 0; k < q.n_owned(); ++k) {
    ASSERT_TRUE(k == 0 || q.id[k - 1] < q.id[k]) << what << ": replica slots not in id order";
    const index_t s = p.slot_of(q.id[k]);
    ASSERT_GE(s, 0) << what << ": grain " << q.id[k] << " is not in the serial run";
    const state::GrainRecord a = p.record(static_cast<std::size_t>(s)), b = q.record(k);
    bad += !(test::same_bits(a.x, b.x) && test::same_bits(a.v, b.v) && test::same_bits(a.omega, b.omega) &&
             test::same_bits(a.q, b.q) && test::same_bits(a.force, b.force) && test::same_bits(a.torque, b.torque));
  }
  EXPECT_EQ(bad, 0) << what << ": grains that differ";

  // touching pair rows by key: history, force on i, torque on j
  auto rows = [](const sim::Simulation& s) {
    std::map<std::pair<ident_t, ident_t>, std::pair<Vec3, Vec3>> out;
    const auto& pc = s.pair_contacts();
    const auto& ps = s.particles();
    for (std::size_t k = 0; k + 1 < pc.first.size() && k < ps.n_owned(); ++k)
      for (auto x = static_cast<std::size_t>(pc.first[k]); x < static_cast<std::size_t>(pc.first[k + 1]); ++x)
        if (pc.touching[x]) out[{ps.id[k], ps.id[static_cast<std::size_t>(pc.j[x])]}] = {pc.f[x], pc.t_j[x]};
    return out;
  };
  const auto ra = rows(ref), rb = rows(r);
  ASSERT_EQ(ra.size(), rb.size()) << what << ": touching pair rows";
  for (const auto& [key, v] : ra) {
    const auto it = rb.find(key);
    ASSERT_NE(it, rb.end()) << what << ": row " << key.first << "-" << key.second << " missing";
    EXPECT_TRUE(test::same_bits(v.first, it->second.first) && test::same_bits(v.second, it->second.second))
        << what << ": forces of row " << key.first << "-" << key.second;
  }
  const auto ha = ref.saved_pair_history(), hb = r.saved_pair_history();
  ASSERT_EQ(ha.size(), hb.size()) << what;
  for (std::size_t k = 0; k < ha.size(); ++k)
    EXPECT_TRUE(ha[k].a == hb[k].a && ha[k].b == hb[k].b && test::same_bits(ha[k].h, hb[k].h))
        << what << ": history of row " << ha[k].a << "-" << ha[k].b;
  const auto wa = ref.saved_wall_history(), wb = r.saved_wall_history();
  ASSERT_EQ(wa.size(), wb.size()) << what;
  for (std::size_t k = 0; k < wa.size(); ++k)
    EXPECT_TRUE(wa[k].a == wb[k].a && wa[k].w == wb[k].w && test::same_bits(wa[k].h, wb[k].h))
        << what << ": history of wall row " << wa[k].a << " on " << wa[k].w;

  // measurements of one process, read from the replica
  for (int w = 0; w < static_cast<int>(ref.walls().size()); ++w) {
    const measure::WallLoad la = measure::wall_load(ref, w), lb = measure::wall_load(r, w);
    EXPECT_TRUE(test::same_bits(la.normal, lb.normal) && test::same_bits(la.total, lb.total) &&
                la.contacts == lb.contacts)
        << what << ": load on wall " << w;
    const protocol::WallStiffness sa = protocol::wall_contact_stiffness(ref, w),
                                  sb = protocol::wall_contact_stiffness(r, w);
    EXPECT_TRUE(test::same_bits(sa.k, sb.k) && test::same_bits(sa.c, sb.c)) << what << ": stiffness on wall " << w;
  }
  const measure::ContactEnergy ea = measure::contact_energy(ref), eb = measure::contact_energy(r);
  EXPECT_TRUE(test::same_bits(ea.normal, eb.normal) && test::same_bits(ea.tangential, eb.tangential) &&
              test::same_bits(ea.pairs, eb.pairs) && test::same_bits(ea.walls, eb.walls))
      << what << ": contact energy " << eb.total() << " instead of " << ea.total();
  EXPECT_TRUE(test::same_bits(ref.kinetic_energy(), r.kinetic_energy())) << what;
  EXPECT_TRUE(test::same_bits(ref.bond_energy(), r.bond_energy())) << what;
  const sim::BondTable& ba = ref.bonds();
  const sim::BondTable& bb = r.bonds();
  ASSERT_EQ(ba.size(), bb.size()) << what << ": bond rows";
  for (std::size_t k = 0; k < ba.size(); ++k)
    EXPECT_TRUE(ba.id_i[k] == bb.id_i[k] && ba.id_j[k] == bb.id_j[k] && ba.intact[k] == bb.intact[k] &&
                ba.mode[k] == bb.mode[k] && ba.break_step[k] == bb.break_step[k] &&
                test::same_bits(ba.load[k], bb.load[k]) && test::same_bits(ba.f[k], bb.f[k]))
        << what << ": bond " << ba.id_i[k] << "-" << ba.id_j[k];
  EXPECT_EQ(r.time(), ref.time());
  EXPECT_EQ(r.step_count(), ref.step_count());
  EXPECT_TRUE(test::same_bits(r.diagnostics().max_overlap_ratio, ref.diagnostics().max_overlap_ratio)) << what;
}

// At `at` steps (just after the case's own act there) and at the end.
void check_replica(const test::SimulationCase& c, int at) {
  omp_set_num_threads(1);
  auto ref = c.build();
  auto ref_mid = c.build();
  test::run_sampled(*ref, c.steps, c.act);
  test::run_sampled(*ref_mid, at, c.act);
  expect_replica_is(*ref, *ref->replica(), std::string(c.name) + ", serial replica");
  for (int ranks : {1, 3}) {
    std::mutex m;
    parallel::LocalComm::run(ranks, [&](parallel::Comm& comm) {
      omp_set_num_threads(1);
      auto s = c.build();
      s->set_comm(&comm);
      test::run_sampled(*s, at, c.act);  // the case's acts are at or before `at`
      const auto mid = s->replica();
      test::run_sampled(*s, c.steps - at, nullptr);
      const auto r = s->replica();
      const std::lock_guard<std::mutex> lock(m);
      const std::string who = ", rank " + std::to_string(comm.rank()) + " of " + std::to_string(ranks);
      expect_replica_is(*ref_mid, *mid, std::string(c.name) + " at step " + std::to_string(at) + who);
      expect_replica_is(*ref, *r, std::string(c.name) + who);
    });
  }
}

}  // namespace

// just after grains were added (the pour at step 2500) or removed (the bar at step 1500), and at the end
TEST(DecomposedSimulation, TheReplicaOfAPourIsTheSerialRun) { check_replica(test::simulation_cases()[0], 2500); }

TEST(DecomposedSimulation, TheReplicaOfABondedBarIsTheSerialRun) { check_replica(test::simulation_cases()[2], 1500); }
