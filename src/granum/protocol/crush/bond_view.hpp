// What the crushing test reads about parallel bonds, in one place: the intact bond pairs, the
// broken counts by mode, the elastic energy in the bonds.
//
// They read the bond table (sim/bond_table.hpp); nothing else in protocol/crush/ names bonds.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

namespace granum::sim {
class Simulation;
}

namespace granum::protocol::crush {

struct BondCounts {
  std::int64_t intact = 0;
  std::int64_t broken_tension = 0;  // broken in tension since the start of the run [-]
  std::int64_t broken_shear = 0;    // broken in shear (or by the combined criterion) [-]
};

// (id_i, id_j) of every intact bond, id_i < id_j, in increasing order.
std::vector<std::pair<std::int64_t, std::int64_t>> intact_bonds(const sim::Simulation& sim);
BondCounts bond_counts(const sim::Simulation& sim);
// Elastic energy of the bond springs: normal, shear, bending and twisting [J].
double bond_energy(const sim::Simulation& sim);

}  // namespace granum::protocol::crush
