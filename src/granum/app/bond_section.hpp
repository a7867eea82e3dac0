// The [bonds] section: parallel bonds (docs/models/parallel_bond.md) created at the start of a
// stage between every pair whose surface gap is within gap_tolerance. Its keys are declared once
// in bond_keys() (key_table.hpp); the reader fills a BondSpec that the runner applies.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "granum/app/case_config.hpp"
#include "granum/app/key_table.hpp"

namespace granum::sim {
class Simulation;
}

namespace granum::app {

const KeyTable& bond_keys();

// Reads [bonds] when present (stage names and the seed must be known). Throws InputError naming
// the file, line, key and value.
std::optional<BondSpec> read_bond_section(const toml::table& root, std::uint64_t seed,
                                          const std::vector<std::string>& stage_names, const std::string& first_stage);

// At the start of stage `stage`: creates the bonds when `spec` names it. Returns the number
// created, or -1 when the bonds belong to another stage.
std::int64_t create_stage_bonds(const std::optional<BondSpec>& spec, sim::Simulation& sim, const std::string& stage);

// Time scale of one bond on the smallest grain of radius r [m] and density rho [kg/m^3]:
// sqrt(m / (kb_n A)) [s], m = rho 4/3 pi r^3, A = pi (lambda r)^2. The Rayleigh step does not see
// the bonds; a step above about 0.3 of this one may blow up (a grain holds several bonds).
real_t bond_step(const sim::BondParams& p, real_t r, real_t rho);

// series.csv columns of a case with [bonds] (docs/output.md): intact bonds, bonds broken in
// tension and in shear (counts), elastic energy stored in intact bonds [J].
std::string bond_series_header();
std::string bond_series_columns(const sim::Simulation& sim);

}  // namespace granum::app
