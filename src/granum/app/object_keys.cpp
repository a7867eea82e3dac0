// The key tables of [[wall]], [[particles]] and [[stage]] (case_keys.hpp), each section with its
// variants (a wall's type, a particle source's kind, a size distribution's kind) and sub-tables (a
// servo, a lattice, an end condition) as tables of their own: the readers (wall_reader.cpp,
// particles_reader.cpp, stage_reader.cpp) take every key, range, unit and default from here.
#include "granum/app/case_keys.hpp"

namespace granum::app {

namespace {
constexpr double big = 4.6e18;  // INT64_MAX / 2, as a range bound of counts
const std::string one_size = "one of radius, diameter (random: or a range or a distribution)";
const std::string one_end = "one end condition (or poured = true)";
}  // namespace

// ---- [[wall]] -------------------------------------------------------------------------------

const KeyTable& wall_keys() {
  static const KeyTable t{"wall",
                          "[[wall]]",
                          {
                              {"name",
                               KeyType::string,
                               "",
                               {},
                               {},
                               "required",
                               "unique; stages and lab tests refer to it (a box's faces: NAME_xlo, ..., NAME_zhi)"},
                              {"type",
                               KeyType::string,
                               "",
                               {},
                               {},
                               "required",
                               "one of: plane, disk, cylinder, box; each takes the keys of its table below"},
                              {"material",
                               KeyType::string,
                               "",
                               {},
                               {},
                               "required",
                               "a [[material]] name (rigid = true is the usual choice)"},
                          }};
  return t;
}

const KeyTable& wall_plane_keys() {
  static const KeyTable t{"wall_plane",
                          "[[wall]] type = \"plane\"",
                          {
                              {"point", KeyType::vec3, "m", {}, {}, "required", "a point of the plane"},
                              {"normal",
                               KeyType::vec3,
                               "-",
                               {},
                               {},
                               "required",
                               "points into the space the grains occupy (normalised; not the zero vector)"},
                          },
                          "wall"};
  return t;
}

const KeyTable& wall_disk_keys() {
  static const KeyTable t{
      "wall_disk",
      "[[wall]] type = \"disk\"",
      {
          {"point", KeyType::vec3, "m", {}, {}, "required", "the centre of the plate"},
          {"normal", KeyType::vec3, "-", {}, {}, "required", "the plate's normal (normalised; not the zero vector)"},
          {"radius",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "required",
           "the plate's radius; both faces and the rim touch grains"},
      },
      "wall"};
  return t;
}

const KeyTable& wall_cylinder_keys() {
  static const KeyTable t{
      "wall_cylinder",
      "[[wall]] type = \"cylinder\"",
      {
          {"point", KeyType::vec3, "m", {}, {}, "required", "the start of the axis"},
          {"axis", KeyType::vec3, "-", {}, {}, "required", "the axis direction (normalised; not the zero vector)"},
          {"radius",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "required",
           "the inner radius; grains must be inside it"},
          {"length", KeyType::number, "m", Range::positive(), {}, "required", "the length along the axis; open ends"},
      },
      "wall"};
  return t;
}

const KeyTable& wall_box_keys() {
  static const KeyTable t{"wall_box",
                          "[[wall]] type = \"box\"",
                          {
                              {"lo", KeyType::vec3, "m", {}, {}, "required", "lower corner"},
                              {"hi", KeyType::vec3, "m", {}, {}, "required", "upper corner; above lo on every axis"},
                              {"open",
                               KeyType::string_list,
                               "",
                               {},
                               {},
                               "none",
                               "faces left out, among xlo, xhi, ylo, yhi, zlo, zhi (open = [\"zhi\"]: no lid)"},
                          },
                          "wall"};
  return t;
}

const KeyTable& wall_motion_keys() {
  static const KeyTable t{
      "wall_motion",
      "the motion of a [[wall]] or of a [stage.walls.NAME]",
      {
          {"velocity", KeyType::vec3, "m/s", {}, {}, "none (fixed)", "constant translation velocity"},
          {"velocity_table",
           KeyType::table,
           "",
           {},
           {},
           "none (fixed)",
           "{ times, velocities }: piecewise linear in time, held at the ends"},
          {"servo",
           KeyType::table,
           "",
           {},
           {},
           "none (fixed)",
           "plane or disk only: drives the wall along its normal to a target load"},
          {"fixed", KeyType::boolean, "", {}, {}, "true", "fixed = true: no motion; false is an error"},
      },
      "wall"};
  return t;
}

const KeyTable& wall_velocity_table_keys() {
  static const KeyTable t{
      "wall_velocity_table",
      "velocity_table = { ... }",
      {
          {"times",
           KeyType::number_list,
           "s",
           Range::any(),
           {},
           "required",
           "strictly increasing; in [[wall]] from t = 0, in a stage from the stage start"},
          {"velocities", KeyType::vec3_list, "m/s", {}, {}, "required", "[vx, vy, vz], one per time"},
      },
      "wall"};
  return t;
}

const KeyTable& wall_servo_keys() {
  static const KeyTable t{
      "wall_servo",
      "servo = { ... }",
      {
          {"force",
           KeyType::number,
           "N",
           Range::positive(),
           {},
           "one of force, pressure",
           "target force (a stress on A = 1 m^2)"},
          {"pressure",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "one of force, pressure",
           "target stress on the loaded area"},
          {"area",
           KeyType::number,
           "m^2",
           Range::positive(),
           {},
           "the [oedometer] plate area for its top or bottom; a disk's pi r^2",
           "loaded area A (pressure only; required for another plane)"},
          {"alpha", KeyType::number, "-", Range::open(0, 1), 0.5, "",
           "gain factor alpha; below 1 the servo does not overshoot"},
          {"max_speed",
           KeyType::number,
           "m/s",
           Range::positive(),
           {},
           "required",
           "speed limit of the wall (also its approach speed)"},
          {"ramp_time", KeyType::number, "s", Range::non_negative(), 0, "",
           "> 0: the target goes linearly from the load at the stage start to the target over this time, then holds"},
      },
      "wall"};
  return t;
}

// ---- [[particles]] --------------------------------------------------------------------------

const KeyTable& particles_keys() {
  static const KeyTable t{
      "particles",
      "[[particles]]",
      {
          {"file",
           KeyType::string,
           "",
           {},
           {},
           "one source: file, dump, lattice or random",
           "granum's CSV, id,radius,material,x,y,z,vx,vy,vz[,wx,wy,wz] (relative to the case file's folder)"},
          {"dump",
           KeyType::string,
           "",
           {},
           {},
           "one source",
           "a LIGGGHTS/LAMMPS dump custom text file (its last timestep)"},
          {"lattice", KeyType::table, "", {}, {}, "one source", "a simple cubic lattice of equal grains"},
          {"random", KeyType::table, "", {}, {}, "one source", "random insertion without overlaps in a region"},
          {"stage",
           KeyType::string,
           "",
           {},
           {},
           "before the first stage",
           "insert these grains at the start of this [[stage]]"},
      }};
  return t;
}

const KeyTable& particles_import_keys() {
  static const KeyTable t{
      "particles_import",
      "[[particles]] file = ... or dump = ...",
      {
          {"overlap_tolerance", KeyType::number, "-", Range::non_negative(), 1e-6, "",
           "imported grains overlapping by more than this fraction of the smaller radius, or deeper in a wall than "
           "this fraction of their radius, are an error"},
      },
      "particles"};
  return t;
}

const KeyTable& particles_dump_keys() {
  static const KeyTable t{
      "particles_dump",
      "[[particles]] dump = ...",
      {
          {"types", KeyType::string_list, "", {}, {}, "required", "the [[material]] of atom type 1, 2, ..."},
      },
      "particles"};
  return t;
}

const KeyTable& particles_grains_keys() {
  static const KeyTable t{
      "particles_grains",
      "[[particles]] lattice = ... or random = ...",
      {
          {"material", KeyType::string, "", {}, {}, "required", "a [[material]] name (not a rigid one)"},
          {"radius", KeyType::number, "m", Range::positive(), {}, one_size, "the grains' radius"},
          {"diameter", KeyType::number, "m", Range::positive(), {}, one_size, "the grains' diameter"},
          {"velocity", KeyType::vec3, "m/s", {}, {}, "[0, 0, 0]", "initial velocity"},
          {"angular_velocity",
           KeyType::vec3,
           "rad/s",
           {},
           {},
           "[0, 0, 0]",
           "initial spin [wx, wy, wz], global frame, right-handed"},
      },
      "particles"};
  return t;
}

const KeyTable& particles_random_keys() {
  static const KeyTable t{
      "particles_random",
      "[[particles]] random = ...",
      {
          {"radius_range",
           KeyType::number_list,
           "m",
           Range::positive(),
           {},
           one_size,
           "[min, max], min <= max: radii uniform in between"},
          {"diameter_range",
           KeyType::number_list,
           "m",
           Range::positive(),
           {},
           one_size,
           "[min, max], min <= max: diameters uniform in between"},
          {"diameter_distribution",
           KeyType::table,
           "",
           {},
           {},
           one_size,
           "a size distribution { kind = ... } (a pour)"},
          {"count",
           KeyType::integer,
           "-",
           Range::closed(1, 50000000),
           {},
           "one of count, volume, mass",
           "number of grains"},
          {"volume", KeyType::number, "m^3", Range::positive(), {}, "one of count, volume, mass", "total grain volume"},
          {"mass",
           KeyType::number,
           "kg",
           Range::positive(),
           {},
           "one of count, volume, mass",
           "total grain mass; volume = mass / density of material (a pour)"},
          {"max_attempts",
           KeyType::integer,
           "-",
           Range::closed(1, big),
           {},
           "1000 per grain (a pour: 200)",
           "insertion tries in all (a pour: per grain and batch, at most 1e6)"},
          {"batch_every",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           "one batch",
           "interval between the batches of a pour (a pour)"},
      },
      "particles"};
  return t;
}

const KeyTable& particles_lattice_keys() {
  static const KeyTable t{"particles_lattice",
                          "lattice = { ... }",
                          {
                              {"origin", KeyType::vec3, "m", {}, {}, "required", "the centre of the first grain"},
                              {"spacing",
                               KeyType::vec3,
                               "m",
                               {},
                               {},
                               "required",
                               "> 0 on every axis, at least the diameter along an axis with more than one grain"},
                              {"counts",
                               KeyType::integer_triple,
                               "-",
                               Range::closed(1, 100000),
                               {},
                               "required",
                               "grains at origin + (i sx, j sy, k sz), at most 5e7 in all"},
                          },
                          "particles"};
  return t;
}

const KeyTable& particles_region_keys() {
  static const KeyTable t{
      "particles_region",
      "random = { ... }",
      {
          {"lo", KeyType::vec3, "m", {}, {}, "one of lo, cylinder", "the box region's lower corner"},
          {"hi", KeyType::vec3, "m", {}, {}, "required with lo", "the box region's upper corner; above lo"},
          {"cylinder", KeyType::table, "", {}, {}, "one of lo, cylinder", "a vertical cylinder region (a pour)"},
      },
      "particles"};
  return t;
}

const KeyTable& particles_cylinder_keys() {
  static const KeyTable t{
      "particles_cylinder",
      "random = { cylinder = { ... } }",
      {
          {"center", KeyType::number_list, "m", Range::any(), {}, "required", "[x, y]: the vertical axis"},
          {"radius", KeyType::number, "m", Range::positive(), {}, "required", "the region's radius"},
          {"z_min", KeyType::number, "m", Range::any(), {}, "required", "bottom of the region"},
          {"z_max", KeyType::number, "m", Range::any(), {}, "required", "top of the region; above z_min"},
      },
      "particles"};
  return t;
}

const KeyTable& distribution_keys() {
  static const KeyTable t{
      "particles_distribution",
      "diameter_distribution = { ... }",
      {
          {"kind",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "one of: uniform_number, uniform_volume, sieve, mixture; each takes the keys of its table below"},
          {"report_sizes",
           KeyType::number_list,
           "m",
           Range::positive(),
           {},
           "the sieve sizes, the fraction bounds, or five sizes from d_min to d_max",
           "strictly increasing; run.json reports the passing at these sizes"},
      },
      "particles"};
  return t;
}

const KeyTable& distribution_uniform_keys() {
  static const KeyTable t{
      "particles_uniform",
      "kind = \"uniform_number\" or \"uniform_volume\"",
      {
          {"d_min", KeyType::number, "m", Range::positive(), {}, "required", "smallest diameter"},
          {"d_max", KeyType::number, "m", Range::positive(), {}, "required", "largest diameter, >= d_min"},
      },
      "particles"};
  return t;
}

const KeyTable& distribution_sieve_keys() {
  static const KeyTable t{
      "particles_sieve",
      "kind = \"sieve\"",
      {
          {"sizes",
           KeyType::number_list,
           "m",
           Range::positive(),
           {},
           "required",
           "sieve sizes, at least 2, strictly increasing"},
          {"passing",
           KeyType::number_list,
           "-",
           Range::closed(0, 1),
           {},
           "required",
           "passing mass fraction P(d) at each size, non-decreasing from 0 to 1; linear in between"},
      },
      "particles"};
  return t;
}

const KeyTable& distribution_mixture_keys() {
  static const KeyTable t{"particles_mixture",
                          "kind = \"mixture\"",
                          {
                              {"fractions",
                               KeyType::table_list,
                               "",
                               {},
                               {},
                               "required",
                               "[{ d_min, d_max, mass_share }, ...]: fractions, each uniform by mass"},
                          },
                          "particles"};
  return t;
}

const KeyTable& distribution_fraction_keys() {
  static const KeyTable t{
      "particles_fraction",
      "fractions = [{ ... }, ...]",
      {
          {"d_min", KeyType::number, "m", Range::positive(), {}, "required", "the fraction's smallest diameter"},
          {"d_max", KeyType::number, "m", Range::positive(), {}, "required", "its largest, >= d_min"},
          {"mass_share",
           KeyType::number,
           "-",
           Range::positive(),
           {},
           "required",
           "its share of the mass (the shares are normalised)"},
      },
      "particles"};
  return t;
}

// ---- [[stage]] ------------------------------------------------------------------------------

const KeyTable& stage_keys() {
  static const KeyTable t{
      "stage",
      "[[stage]]",
      {
          {"name", KeyType::string, "", {}, {}, "required", "unique"},
          {"kind", KeyType::string, "", {}, {}, "\"\"", "free label (e.g. \"settle\"), shown in events and progress"},
          {"gravity", KeyType::vec3, "m/s^2", {}, {}, "unchanged", "gravity from this stage on"},
          {"walls",
           KeyType::table,
           "",
           {},
           {},
           "none",
           "motion changes from this stage on: [stage.walls.NAME], one motion key as in [[wall]]; NAME a wall, a box "
           "(all its faces) or a box face"},
          {"remove_above",
           KeyType::number,
           "m",
           Range::any(),
           {},
           "none",
           "leveling at the stage start (before its grains are inserted): remove every grain above this height z"},
          {"remove_by",
           KeyType::string,
           "",
           {},
           {},
           "center",
           "with remove_above: center (grains whose centre is above) or top (whose top z + r is above)"},
      }};
  return t;
}

const KeyTable& stage_end_keys() {
  static const KeyTable t{
      "stage_end",
      "the end condition of a [[stage]]",
      {
          {"time",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           one_end,
           "the stage has lasted this long (within half a step)"},
          {"steps",
           KeyType::integer,
           "steps",
           Range::closed(1, big),
           {},
           one_end,
           "the stage has made this many steps"},
          {"kinetic_energy_below",
           KeyType::number,
           "J",
           Range::positive(),
           {},
           one_end,
           "translational + rotational kinetic energy below the value"},
          {"wall_force_above",
           KeyType::table,
           "",
           {},
           {},
           one_end,
           "{ wall, value, component }: the grains' force on the wall exceeds the value"},
          {"wall_pressure_above",
           KeyType::table,
           "",
           {},
           {},
           one_end,
           "{ wall, value, area }: the compressive normal load on a plane or disk / area exceeds the value"},
          {"wall_displacement",
           KeyType::table,
           "",
           {},
           {},
           one_end,
           "{ wall, value }: the wall has moved this far (|dx|) since the stage start"},
          {"kinetic_energy_per_grain_below",
           KeyType::number,
           "J",
           Range::positive(),
           {},
           one_end,
           "kinetic energy / N below the value"},
          {"poured",
           KeyType::boolean,
           "",
           {},
           {},
           "false",
           "poured = true: alone, every pour has inserted all its grains; with a condition, the condition counts only "
           "once they have"},
      },
      "stage"};
  return t;
}

const KeyTable& stage_condition_keys() {
  static const KeyTable t{
      "stage_condition",
      "a [[stage]] that ends on a condition (all ends but time and steps)",
      {
          {"min_time", KeyType::number, "s", Range::non_negative(), 0, "", "the condition is not tested before"},
          {"max_time",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           "none",
           "the stage ends then, with a warning in events.csv (without it, a condition never met runs forever); >= "
           "min_time"},
          {"check_every", KeyType::integer, "steps", Range::closed(1, 1000000000), 100, "",
           "kinetic_energy_below, kinetic_energy_per_grain_below: steps between the tests"},
      },
      "stage"};
  return t;
}

const KeyTable& stage_wall_force_keys() {
  static const KeyTable t{"stage_wall_force",
                          "wall_force_above = { ... }",
                          {
                              {"wall", KeyType::string, "", {}, {}, "required", "a wall or a box face"},
                              {"value", KeyType::number, "N", Range::positive(), {}, "required", "the force to exceed"},
                              {"component",
                               KeyType::string,
                               "",
                               {},
                               {},
                               "normal",
                               "normal (the compressive normal load -F.n), x, y, z (absolute value) or magnitude"},
                          },
                          "stage"};
  return t;
}

const KeyTable& stage_wall_pressure_keys() {
  static const KeyTable t{
      "stage_wall_pressure",
      "wall_pressure_above = { ... }",
      {
          {"wall", KeyType::string, "", {}, {}, "required", "a plane or disk wall, or a box face"},
          {"value", KeyType::number, "Pa", Range::positive(), {}, "required", "the pressure to exceed"},
          {"area",
           KeyType::number,
           "m^2",
           Range::positive(),
           {},
           "a disk's pi r^2; the [oedometer] plate area for its top or bottom",
           "the loaded area; required otherwise"},
      },
      "stage"};
  return t;
}

const KeyTable& stage_wall_displacement_keys() {
  static const KeyTable t{
      "stage_wall_displacement",
      "wall_displacement = { ... }",
      {
          {"wall", KeyType::string, "", {}, {}, "required", "a wall or a box face that moves"},
          {"value", KeyType::number, "m", Range::positive(), {}, "required", "the distance to move"},
      },
      "stage"};
  return t;
}

}  // namespace granum::app
