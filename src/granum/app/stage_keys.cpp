// The key tables of [[stage]] (case_keys.hpp): the common keys, the end conditions, the keys of
// a conditional end and the end conditions' sub-tables. stage_reader.cpp takes every key, range,
// unit and default from them.
#include "granum/app/case_keys.hpp"

namespace granum::app {

namespace {
constexpr double big = 4.6e18;  // INT64_MAX / 2, as a range bound of counts
const std::string one_end = "one end condition (or poured = true)";
}  // namespace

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
          {"hold_time", KeyType::number, "s", Range::non_negative(), 0, "",
           "kinetic_energy_below, kinetic_energy_per_grain_below: the stage ends only when the condition has held at "
           "every test over this time (a settling sample is quiet for moments between its slips)"},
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
