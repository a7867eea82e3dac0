// The bond adapter (bond_view.hpp). Main has no bond table yet: no bonds, nothing broken, no
// energy. At the merge of the bond work the lead replaces these bodies with reads of the bond
// table (its intact rows by id pair, its broken counts by mode, its elastic energy). With the
// bond work's API as it stands (sim/bond_table.hpp, Simulation::bonds, bond_counts, bond_energy):
//   intact_bonds: for each row r of sim.bonds() with intact[r]: (id_i[r], id_j[r]), then sort
//   bond_counts:  const auto c = sim.bond_counts(); return {c.intact, c.tension, c.shear};
//   bond_energy:  return sim.bond_energy();
#include "granum/protocol/crush/bond_view.hpp"

namespace granum::protocol::crush {

std::vector<std::pair<std::int64_t, std::int64_t>> intact_bonds(const sim::Simulation&) { return {}; }

BondCounts bond_counts(const sim::Simulation&) { return {}; }

double bond_energy(const sim::Simulation&) { return 0; }

}  // namespace granum::protocol::crush
