// The readers of the case file's sections, one TOML table each (section_readers.cpp,
// wall_reader.cpp, particles_reader.cpp, stage_reader.cpp); the parser (case_parser.cpp) calls
// them in order and checks what refers across sections. Each reads through its section's key
// tables (case_keys.hpp).
#pragma once
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "granum/app/case_config.hpp"
#include "granum/app/key_table.hpp"
#include "granum/app/toml_reader.hpp"

namespace granum::app::readers {

inline const std::vector<std::string> box_faces{"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
// The key tables whose keys a [[wall]], a [[particles]] block and a [[stage]] may hold (a reader
// made with them rejects any other key).
std::vector<const KeyTable*> wall_tables();
std::vector<const KeyTable*> particles_tables();
std::vector<const KeyTable*> stage_tables();
// The keys of a stage's wall_force_above, wall_pressure_above or wall_displacement table.
const KeyTable& stage_end_table_keys(EndKind e);

void read_simulation(const TableReader& r, SimulationSpec& s);
void read_domain(const TableReader& r, CaseConfig& c);
void read_contact(const TableReader& r, CaseConfig& c);
MaterialSpec read_material(const TableReader& r);
PairSpec read_pair(const TableReader& r);
// velocity | velocity_table | servo of a wall or a [stage.walls.NAME] (a reader with the
// wall_motion key table); none: fixed.
MotionSpec read_motion(const TableReader& r, bool servo_allowed);
WallSpec read_wall(const TableReader& r);
ParticleSourceSpec read_source(const toml::table& t, const std::string& path, std::uint64_t seed);
StageSpec read_stage(const TableReader& r, const CaseConfig& c);
OutputSpec read_output(const TableReader& r);

}  // namespace granum::app::readers
