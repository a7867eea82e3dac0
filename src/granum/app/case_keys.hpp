// The key tables of the program's own case-file sections (key_table.hpp); the lab tests declare
// theirs in their modules (protocol/).
#pragma once
#include <vector>

#include "granum/app/key_table.hpp"

namespace granum::app {

const KeyTable& simulation_keys();
const KeyTable& domain_keys();
const KeyTable& contact_keys();
const KeyTable& material_keys();
const KeyTable& material_pair_keys();
const KeyTable& output_keys();
const KeyTable& track_keys();

// [[wall]] (wall_keys.cpp): the common keys, one table per type, the motion keys (also of a
// stage's [stage.walls.NAME]) and the motion's sub-tables.
const KeyTable& wall_keys();
const KeyTable& wall_plane_keys();
const KeyTable& wall_disk_keys();
const KeyTable& wall_cylinder_keys();
const KeyTable& wall_sphere_keys();
const KeyTable& wall_box_keys();
const KeyTable& wall_motion_keys();
const KeyTable& wall_velocity_table_keys();
const KeyTable& wall_servo_keys();

// [[particles]] (particles_keys.cpp): the source keys, the keys of each kind of source, and the
// sub-tables.
const KeyTable& particles_keys();
const KeyTable& particles_import_keys();  // file and dump
const KeyTable& particles_dump_keys();
const KeyTable& particles_grains_keys();  // lattice and random
const KeyTable& particles_random_keys();
const KeyTable& particles_granule_keys();       // granule: the [[particles]] keys
const KeyTable& particles_granule_spec_keys();  // granule = { ... }
const KeyTable& particles_lattice_keys();       // lattice = { ... }
const KeyTable& particles_region_keys();        // random = { ... }
const KeyTable& particles_cylinder_keys();      // random = { cylinder = { ... } }
const KeyTable& distribution_keys();            // diameter_distribution = { ... }
const KeyTable& distribution_uniform_keys();
const KeyTable& distribution_sieve_keys();
const KeyTable& distribution_mixture_keys();
const KeyTable& distribution_fraction_keys();  // fractions = [{ ... }, ...]

// [[stage]] (stage_keys.cpp): the common keys, the end conditions, the keys of a conditional end
// and the end conditions' sub-tables.
const KeyTable& stage_keys();
const KeyTable& stage_end_keys();
const KeyTable& stage_condition_keys();
const KeyTable& stage_wall_force_keys();
const KeyTable& stage_wall_pressure_keys();
const KeyTable& stage_wall_displacement_keys();

// Every table `granum keys` prints, in the order of docs/case-file.md: the program's, then each
// lab test's. `granum keys SECTION` prints the section's table and those of its group.
std::vector<const KeyTable*> all_key_tables();

}  // namespace granum::app
