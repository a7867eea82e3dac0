// Phase timers of Simulation::step() (sim/phase_times.hpp): every step is counted, every phase is
// non-negative, and the phases together account for the wall-clock time of the steps (measured
// around sim.run() here, independently of the timers): no phase is lost and none counted twice.
#include <gtest/gtest.h>

#include <chrono>

#include "helpers.hpp"

using namespace granum;

TEST(PhaseTimes, PhasesAccountForTheSteppingTime) {
  state::MaterialTable mt;
  mt.add(test::material(1e8, 0.3, 2500, 0.5, 0.3));
  mt.add(test::rigid(0.5, 0.3));
  sim::SimulationConfig cfg;
  cfg.dt = 2e-6;
  cfg.parallel_min = 0;
  sim::Simulation s(mt, cfg);
  s.add_wall(test::plane({0, 0, 0}, {0, 0, 1}));
  ident_t id = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
        s.add_particle({id++, 1e-3, 0, {2.1e-3 * i, 2.1e-3 * j, 1.05e-3 + 2.1e-3 * k}, {}, {}});
  s.compute_forces();
  const auto t0 = std::chrono::steady_clock::now();
  s.run(3000);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sim::PhaseTimes& ph = s.phase_times();
  EXPECT_EQ(ph.steps, 3000);
  EXPECT_GT(ph.rebuilds, 0);  // the lattice falls onto the plane: the list is rebuilt
  for (double x : {ph.contacts, ph.walls, ph.bonds, ph.neighbor, ph.integration, ph.gather}) EXPECT_GE(x, 0);
  EXPECT_GT(ph.contacts, 0);
  EXPECT_GT(ph.integration, 0);
  EXPECT_LE(ph.total(), wall);
  // the clock reads between the phases are all that is not in a phase
  EXPECT_GT(ph.total(), 0.8 * wall);
}
