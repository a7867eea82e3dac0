// Wall-clock time spent in each phase of Simulation::step() [s], summed over the steps of this
// process (a restarted run starts again at zero). Read by the runner for run.json `timings.phases`
// and the last line of `granum run`, so that users see where the time goes. Measured with
// std::chrono::steady_clock: about 8 clock reads per step, some 0.2 us, against the 50 us or more
// of a step of a few hundred grains. Never feeds back into the simulation.
#pragma once
#include <chrono>
#include <cstdint>

namespace granum::sim {

struct PhaseTimes {
  double contacts = 0;     // particle-particle rows: pair_forces [s]
  double walls = 0;        // wall motion and particle-wall rows: update_walls, wall_forces [s]
  double bonds = 0;        // parallel-bond rows [s]
  double neighbor = 0;     // neighbour-list rebuilds, with their row and history remapping [s]
  double integration = 0;  // first half: half kick, drift, rotation, periodic wrap [s]
  double gather = 0;       // per-grain force and torque sums in fixed order, gravity, damping, and in
                           // the same pass the second half kick and the blow-up checks [s]
  std::int64_t steps = 0;  // steps timed
  std::int64_t rebuilds = 0;

  double total() const { return contacts + walls + bonds + neighbor + integration + gather; }
};

// The clock the phases are read with.
using PhaseClock = std::chrono::steady_clock;

inline double seconds_between(PhaseClock::time_point a, PhaseClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace granum::sim
