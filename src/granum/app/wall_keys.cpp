// The key tables of [[wall]] (case_keys.hpp): the common keys, one table per wall type, the
// motion keys (also of a [stage.walls.NAME]) and the motion's sub-tables (velocity_table, servo).
// wall_reader.cpp takes every key, range, unit and default from them.
#include "granum/app/case_keys.hpp"

namespace granum::app {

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
                               "one of: plane, disk, cylinder, sphere, box; each takes the keys of its table below"},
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

const KeyTable& wall_sphere_keys() {
  static const KeyTable t{"wall_sphere",
                          "[[wall]] type = \"sphere\"",
                          {
                              {"point", KeyType::vec3, "m", {}, {}, "required", "the centre of the sphere"},
                              {"radius",
                               KeyType::number,
                               "m",
                               Range::positive(),
                               {},
                               "required",
                               "the inner radius: a spherical container, grains must be inside it"},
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

}  // namespace granum::app
