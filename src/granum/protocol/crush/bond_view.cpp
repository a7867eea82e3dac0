// The bond adapter (bond_view.hpp): reads of the bond table (sim/bond_table.hpp). Bonds whose
// grain was removed are neither intact nor counted as broken.
#include "granum/protocol/crush/bond_view.hpp"

#include <algorithm>

#include "granum/sim/simulation.hpp"

namespace granum::protocol::crush {

std::vector<std::pair<std::int64_t, std::int64_t>> intact_bonds(const sim::Simulation& sim) {
  const auto& b = sim.bonds();
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t r = 0; r < b.size(); ++r)
    if (b.intact[r]) out.emplace_back(b.id_i[r], b.id_j[r]);
  std::sort(out.begin(), out.end());
  return out;
}

BondCounts bond_counts(const sim::Simulation& sim) {
  const auto c = sim.bond_counts();
  return {c.intact, c.tension, c.shear};
}

double bond_energy(const sim::Simulation& sim) { return sim.bond_energy(); }

}  // namespace granum::protocol::crush
