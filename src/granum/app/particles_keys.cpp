// The key tables of [[particles]] (case_keys.hpp): the source keys, the keys of each kind of
// source, the regions and the size distributions, each a table of its own. particles_reader.cpp
// takes every key, range, unit and default from them.
#include "granum/app/case_keys.hpp"

namespace granum::app {

namespace {
constexpr double big = 4.6e18;  // INT64_MAX / 2, as a range bound of counts
const std::string one_size = "one of radius, diameter (random: or a range or a distribution)";
}  // namespace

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
           "one source: file, dump, lattice, random or granule",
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
          {"granule",
           KeyType::table,
           "",
           {},
           {},
           "one source",
           "a bonded-granule agglomerate built by radius expansion in a sphere (docs/models/granule_builder.md)"},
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
           "this fraction of their radius, are an error; not given for a granule file: 1.5 x the max_overlap its "
           "header records (0.01 if none)"},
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

const KeyTable& particles_granule_keys() {
  static const KeyTable t{
      "particles_granule",
      "[[particles]] granule = ...",
      {
          {"material", KeyType::string, "", {}, {}, "required", "a [[material]] name (not a rigid one)"},
      },
      "particles"};
  return t;
}

const KeyTable& particles_granule_spec_keys() {
  static const KeyTable t{
      "particles_granule_spec",
      "granule = { ... }",
      {
          {"diameter",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "required",
           "the granule's (container's) diameter D"},
          {"porosity", KeyType::number, "-", Range::open(0, 1), 0.4, "",
           "target porosity 1 - V_primaries / (pi D^3 / 6); the primaries' sizes follow from it"},
          {"primaries",
           KeyType::integer,
           "-",
           Range::closed(2, 20000000),
           {},
           "one of primaries, diameter_distribution, or both",
           "number of primaries (equal ones, or drawn from diameter_distribution and scaled together)"},
          {"diameter_distribution",
           KeyType::table,
           "",
           {},
           {},
           "one of primaries, diameter_distribution, or both",
           "the primaries' size distribution { kind = ... } (its shape; scaled to the porosity); without primaries "
           "drawn until the solid volume is reached"},
          {"center", KeyType::vec3, "m", {}, {}, "[0, 0, 0]", "where the granule's centre is placed"},
          {"seed",
           KeyType::integer,
           "-",
           Range::closed(0, big),
           {},
           "[simulation] seed",
           "placement and size draws of the build"},
          {"gap_tolerance", KeyType::number, "-", Range::closed(0, 1), 0.01, "",
           "bond pairs reported: gap <= gap_tolerance min(r_i, r_j)"},
          {"growth_friction", KeyType::number, "-", Range::closed(0, 10), 0.5, "",
           "friction during growth at the start, halved at each jam (loose targets need more)"},
          {"overlap_bound", KeyType::number, "-", Range::open_closed(0, 0.05), 1e-3, "",
           "mean overlap / smaller radius the final relaxation reaches"},
          {"max_steps", KeyType::integer, "-", Range::closed(1, big), 2000000, "",
           "DEM steps of the build in all; beyond, the build fails"},
          {"strict",
           KeyType::boolean,
           "",
           {},
           {},
           "true",
           "an unreachable porosity is an error (false: a warning, the granule stays jammed)"},
          {"save",
           KeyType::string,
           "",
           {},
           {},
           "none",
           "write the built granule to this granule file (relative to the case file's folder), for file = ..."},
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

}  // namespace granum::app
