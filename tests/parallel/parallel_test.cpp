// Migration, halo and balance of the slab decomposition on 1 to 4 in-process ranks (LocalComm),
// against a brute-force reference (tests/parallel/decomposition_scenario.hpp).
#include <gtest/gtest.h>

#include <cstring>

#include "granum/parallel/local_comm.hpp"
#include "parallel/decomposition_scenario.hpp"

namespace {
using granum::test::DecompositionCase;

void on_ranks(const DecompositionCase& c) {
  for (int ranks = 1; ranks <= 4; ++ranks) {
    std::vector<std::vector<std::string>> fails(static_cast<std::size_t>(ranks));
    granum::parallel::LocalComm::run(ranks, [&](granum::parallel::Comm& comm) {
      fails[static_cast<std::size_t>(comm.rank())] = granum::test::run_decomposition(comm, c);
    });
    for (const auto& f : fails)
      for (const auto& s : f) ADD_FAILURE() << ranks << " ranks, " << s;
  }
}
}  // namespace

TEST(Decomposition, WallBoundedBox) { on_ranks(granum::test::decomposition_cases()[0]); }

TEST(Decomposition, PeriodicAlongTheCutAxis) { on_ranks(granum::test::decomposition_cases()[1]); }

TEST(Decomposition, PeriodicEverywhere) { on_ranks(granum::test::decomposition_cases()[2]); }

TEST(Decomposition, SlabsThinnerThanTheHalo) { on_ranks(granum::test::decomposition_cases()[3]); }

// Once refused ("too short for 2 slabs"): a rank needed two images of one grain, or its own grains
// across the seam. The images are now made by the neighbour search, on one rank as on several.
TEST(Decomposition, APeriodShorterThanASlabAndTwoHalos) { on_ranks(granum::test::decomposition_cases()[4]); }

TEST(Decomposition, ExactReductionsInRankOrder) {
  granum::parallel::LocalComm::run(3, [](granum::parallel::Comm& comm) {
    const int r = comm.rank();
    EXPECT_EQ(comm.sum(std::int64_t{r + 1}), 6);
    EXPECT_EQ(comm.max(0.5 * r), 1.0);
    EXPECT_EQ(comm.min(-0.25 * r), -0.5);
    const std::vector<std::int64_t> v{r, 10 * r};
    EXPECT_EQ(comm.sum(v), (std::vector<std::int64_t>{3, 30}));
  });
}

TEST(Decomposition, AGrainRecordCarriesEveryArray) {
  granum::state::ParticleStore a, b;
  for (int k = 0; k < 3; ++k) {
    granum::state::ParticleInit g;
    g.radius = 1e-3 * (k + 1);
    g.material = k;
    g.x = {0.1 * k, 0.2, 0.3};
    g.v = {1, 2, 3.0 + k};
    g.omega = {4, 5, 6.0 + k};
    a.add(g, 2500);
    a.force[static_cast<std::size_t>(k)] = {7, 8, 9.0 + k};
    a.torque[static_cast<std::size_t>(k)] = {10, 11, 12.0 + k};
    a.q[static_cast<std::size_t>(k)] = {0.5, 0.5, 0.5, 0.5};
    a.contacts[static_cast<std::size_t>(k)] = 3 + k;
  }
  const auto r = a.record(1);
  b.add_record(r);
  const auto back = b.record(0);
  EXPECT_EQ(std::memcmp(&r, &back, sizeof r), 0) << "a field was lost between record() and add_record()";
  b.add_ghost(a.record(2));
  EXPECT_EQ(b.n_owned(), 1u);
  EXPECT_EQ(b.n_ghosts(), 1u);
  EXPECT_EQ(b.slot_of(a.id[2]), -1) << "a ghost is not an owned grain";
  EXPECT_THROW(b.permute({0, 1}), std::logic_error);
  b.add_record(a.record(0));  // an owned grain goes before the ghosts: they are dropped
  EXPECT_EQ(b.n_owned(), 2u);
  EXPECT_EQ(b.n_ghosts(), 0u);
  EXPECT_THROW(b.add_records({a.record(2), a.record(2)}), std::invalid_argument) << "an id twice";
  EXPECT_EQ(b.n_owned(), 2u) << "a refused batch leaves the store as it was";
}

TEST(Decomposition, ASumByIdHasTheSerialBitsOnAnyRankCount) {
  for (int ranks = 1; ranks <= 4; ++ranks) {
    std::vector<std::vector<std::string>> fails(static_cast<std::size_t>(ranks));
    granum::parallel::LocalComm::run(ranks, [&](granum::parallel::Comm& comm) {
      fails[static_cast<std::size_t>(comm.rank())] = granum::test::run_sum_by_id(comm);
    });
    for (const auto& f : fails)
      for (const auto& m : f) ADD_FAILURE() << ranks << " ranks, " << m;
  }
}
