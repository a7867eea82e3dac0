// Elastic energy stored in all contacts of a simulation [J] (contact/energy.hpp for the closed
// forms): the normal springs of the configured normal model and the tangential springs of the
// configured tangential model, over the touching particle-particle and particle-wall rows. The
// rolling springs (epsd) and the dashpots are not counted. Summed in (id_i, id_j) then (id, wall)
// order, so the value does not depend on the store order, the rebuild timing or the thread count.
// Called per output row, never per step.
#pragma once
#include "granum/core/types.hpp"

namespace granum::sim {
class Simulation;
}

namespace granum::measure {

struct ContactEnergy {
  double normal = 0, tangential = 0;  // [J]
  double pairs = 0, walls = 0;        // the same split by partner [J]
  double total() const { return normal + tangential; }
};

ContactEnergy contact_energy(const sim::Simulation& sim);

}  // namespace granum::measure
