#include "granum/app/case_keys.hpp"
#include "granum/app/bond_section.hpp"

#include <cstdint>

#include "granum/contact/contact_law.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

namespace {
constexpr double big = 4.6e18;  // INT64_MAX / 2, as a range bound of step counts
}

const KeyTable& simulation_keys() {
  static const KeyTable t{
      "simulation",
      "[simulation]",
      {
          {"dt",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           "one of dt, dt_rayleigh_fraction",
           "the time step; exactly one of dt and dt_rayleigh_fraction is required"},
          {"dt_rayleigh_fraction",
           KeyType::number,
           "-",
           Range::open_closed(0, 1),
           {},
           "one of dt, dt_rayleigh_fraction",
           "dt = f dt_R, the Rayleigh step of the smallest grain of all sources"},
          {"gravity", KeyType::vec3, "m/s^2", {}, {}, "[0, 0, -9.81]", "gravitational acceleration"},
          {"skin", KeyType::number, "m", Range::non_negative(), 0, "0 (= 0.2 R_min)",
           "neighbour-list skin; sets only the speed: results are bitwise the same for any skin"},
          {"local_damping", KeyType::number, "-", Range::closed_open(0, 1), 0, "",
           "PFC local non-viscous damping alpha (0.7 in Potyondy & Cundall (2004), Int. J. Rock Mech. Min. Sci., for "
           "quasi-static loading; docs/references.md)"},
          {"max_overlap", KeyType::number, "-", Range::open_closed(0, 1), 0.1, "",
           "blow-up when an overlap exceeds this fraction of the smaller radius"},
          {"seed", KeyType::integer, "-", Range::closed(0, 9.2e18), 1, "",
           "seed of every random draw; --seed replaces it"},
          {"threads", KeyType::integer, "-", Range::closed(0, 4096), 0, "0 (OpenMP default)",
           "OpenMP threads; --threads replaces it"},
      }};
  return t;
}

const KeyTable& domain_keys() {
  static const KeyTable t{
      "domain",
      "[domain]",
      {
          {"lo",
           KeyType::vec3,
           "m",
           {},
           {},
           "required",
           "lower corner of the box; grains of every source must lie inside it"},
          {"hi", KeyType::vec3, "m", {}, {}, "required", "upper corner; above lo on every axis"},
          {"periodic",
           KeyType::table,
           "",
           {},
           {},
           "[false, false, false]",
           "three booleans: the periodic axes (the box must then be longer than twice the interaction range)"},
      }};
  return t;
}

const KeyTable& output_keys() {
  static const KeyTable t{
      "output",
      "[output]",
      {
          {"dir", KeyType::string, "", {}, {}, "runs/<case name>", "the run folder; --out replaces it"},
          {"series_every",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           "every 100 steps",
           "simulated time between series.csv rows (at most one of series_every, series_steps); a row is also written "
           "at step 0, at every stage end and at the end"},
          {"series_steps",
           KeyType::integer,
           "steps",
           Range::closed(1, big),
           {},
           "100",
           "steps between series.csv rows"},
          {"vtk", KeyType::boolean, "", {}, {}, "true", "write ParaView frames (vtk/)"},
          {"vtk_every",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           "every 5000 steps",
           "simulated time between frames (at most one of vtk_every, vtk_steps); also at step 0 and the end"},
          {"vtk_steps", KeyType::integer, "steps", Range::closed(1, big), {}, "5000", "steps between frames"},
          {"vtk_contacts", KeyType::boolean, "", {}, {}, "false", "also the contact network (contacts.pvd)"},
          {"vtk_binary", KeyType::boolean, "", {}, {}, "false", "appended raw binary instead of ASCII arrays"},
          {"checkpoint_every",
           KeyType::number,
           "s",
           Range::positive(),
           {},
           "none",
           "wall-clock seconds between checkpoints (both cadences may be given)"},
          {"checkpoint_steps",
           KeyType::integer,
           "steps",
           Range::closed(1, big),
           {},
           "none",
           "steps between checkpoints"},
          {"checkpoint_keep", KeyType::integer, "-", Range::closed(1, 1000), 3, "",
           "periodic checkpoints kept (older ones are deleted)"},
          {"progress_every", KeyType::number, "s", Range::positive(), 5, "",
           "wall-clock seconds between plain progress lines (when not on a terminal)"},
      }};
  return t;
}

const KeyTable& track_keys() {
  static const KeyTable t{
      "track",
      "[[track]]",
      {
          {"name", KeyType::string, "", {}, {}, "tracked, tracked_2, ...", "output file stem, unique: NAME.csv"},
          {"ids",
           KeyType::number_list,
           "-",
           Range::non_negative(),
           {},
           "one of ids, nearest",
           "the grains' ids (as in particles_final.csv)"},
          {"nearest",
           KeyType::vec3,
           "m",
           {},
           {},
           "one of ids, nearest",
           "pick the grain nearest this point, then its neighbours nearest grains (ties by id)"},
          {"neighbours", KeyType::integer, "-", Range::closed(0, 1000), 4, "",
           "with nearest: how many neighbours of the picked grain are tracked too (the paper's L, T, R, B around C)"},
          {"stage",
           KeyType::string,
           "",
           {},
           {},
           "the first stage",
           "pick the grains at the start of this stage (after its leveling and insertion)"},
      }};
  return t;
}

namespace {
std::string one_of(const std::vector<std::string>& v) {
  std::string s = "one of: ";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
  return s;
}
}  // namespace

const KeyTable& contact_keys() {
  static const KeyTable t{
      "contact",
      "[contact]",
      {
          {"preset",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "the law's slots filled by a preset, " + one_of(contact::preset_names()) +
               ": hertz_mindlin = hertz + tsuji + mindlin + cdt (EDEM's default), linear = linear + viscous + linear + "
               "none (PFC's linear model)"},
          {"normal", KeyType::string, "", {}, {}, "the preset's", "normal force; " + one_of(contact::normal_names())},
          {"damping",
           KeyType::string,
           "",
           {},
           {},
           "the preset's",
           "damping from the restitution coefficient (none for elastic benchmarks); " +
               one_of(contact::damping_names())},
          {"tangential",
           KeyType::string,
           "",
           {},
           {},
           "the preset's",
           "tangential force with its Coulomb cap; " + one_of(contact::tangential_names()) +
               ": mindlin the total-form no-slip law of EDEM and LIGGGHTS (the preset's), mindlin_rescale the "
               "incremental form with rescaling on unloading, thornton_yin Mindlin-Deresiewicz partial slip "
               "(docs/models/tangential-*.md)"},
          {"rolling",
           KeyType::string,
           "",
           {},
           {},
           "the preset's",
           "rolling resistance (epsd for quasi-static compression); " + one_of(contact::rolling_names())},
          {"limit_damping",
           KeyType::boolean,
           "",
           {},
           {},
           "false",
           "keep the total normal force >= 0 (no dashpot attraction at the end of a contact) and cap friction with it; "
           "the tsuji (and, with the linear spring, viscous) calibration then keeps e exact "
           "(docs/models/damping-limit.md)"},
      }};
  return t;
}

const KeyTable& material_keys() {
  static const KeyTable t{
      "material",
      "[[material]]",
      {
          {"name", KeyType::string, "", {}, {}, "required", "non-empty, unique; grains, walls and pairs refer to it"},
          {"density",
           KeyType::number,
           "kg/m^3",
           Range::positive(),
           {},
           "required (a rigid material: 0)",
           "grain density rho"},
          {"youngs_modulus",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "required (a rigid material: unused)",
           "Young's modulus E"},
          {"poisson_ratio",
           KeyType::number,
           "-",
           Range::open(-1, 0.5),
           {},
           "required (a rigid material: unused)",
           "Poisson's ratio nu"},
          {"shear_modulus",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "E / (2 (1 + nu))",
           "G when it is not derived from E and nu: enters G* of the Mindlin-type tangential models, 1/G* = (2 - "
           "nu_i)/G_i + (2 - nu_j)/G_j, and the Rayleigh step; an error with tangential = linear and a fixed dt "
           "(nothing would read it)"},
          {"restitution",
           KeyType::number,
           "-",
           Range::open_closed(0, 1),
           {},
           "required",
           "normal coefficient of restitution e_n"},
          {"friction", KeyType::number, "-", Range::non_negative(), {}, "required", "Coulomb friction coefficient mu"},
          {"rolling_friction", KeyType::number, "-", Range::non_negative(), 0, "", "rolling friction coefficient mu_r"},
          {"rigid",
           KeyType::boolean,
           "",
           {},
           {},
           "false",
           "infinitely stiff (walls): drops out of E* and G*; grains may not be rigid"},
          {"k_n",
           KeyType::number,
           "N/m",
           Range::positive(),
           {},
           "derived from E",
           "linear model: normal stiffness (an error unless normal = linear)"},
          {"k_t",
           KeyType::number,
           "N/m",
           Range::positive(),
           {},
           "k_n / kappa",
           "linear model: tangential stiffness (an error unless tangential = linear)"},
          {"kappa", KeyType::number, "-", Range::positive(), 1, "",
           "linear tangential model: stiffness ratio k_n / k_t, k_t = S_n / kappa (an error unless tangential = "
           "linear)"},
          {"eta_roll", KeyType::number, "-", Range::non_negative(), 0.3, "",
           "epsd rolling: damping ratio of the rolling dashpot"},
      }};
  return t;
}

const KeyTable& material_pair_keys() {
  static const KeyTable t{
      "material_pair",
      "[[material_pair]]",
      {
          {"a", KeyType::string, "", {}, {}, "required", "one material"},
          {"b", KeyType::string, "", {}, {}, "required", "the other (may equal a)"},
          {"restitution", KeyType::number, "-", Range::open_closed(0, 1), {}, "the mixing rule's", "e of the pair"},
          {"friction", KeyType::number, "-", Range::non_negative(), {}, "the mixing rule's", "mu of the pair"},
          {"rolling_friction",
           KeyType::number,
           "-",
           Range::non_negative(),
           {},
           "the mixing rule's",
           "mu_r of the pair"},
          {"k_n",
           KeyType::number,
           "N/m",
           Range::positive(),
           {},
           "the mixing rule's",
           "linear normal stiffness of the pair"},
          {"k_t",
           KeyType::number,
           "N/m",
           Range::positive(),
           {},
           "the mixing rule's",
           "linear tangential stiffness of the pair"},
      }};
  return t;
}

std::vector<const KeyTable*> all_key_tables() {
  std::vector<const KeyTable*> out{&simulation_keys(),
                                   &domain_keys(),
                                   &contact_keys(),
                                   &material_keys(),
                                   &material_pair_keys(),
                                   &wall_keys(),
                                   &wall_plane_keys(),
                                   &wall_disk_keys(),
                                   &wall_cylinder_keys(),
                                   &wall_sphere_keys(),
                                   &wall_box_keys(),
                                   &wall_motion_keys(),
                                   &wall_velocity_table_keys(),
                                   &wall_servo_keys(),
                                   &particles_keys(),
                                   &particles_import_keys(),
                                   &particles_dump_keys(),
                                   &particles_grains_keys(),
                                   &particles_random_keys(),
                                   &particles_granule_keys(),
                                   &particles_granule_spec_keys(),
                                   &particles_lattice_keys(),
                                   &particles_region_keys(),
                                   &particles_cylinder_keys(),
                                   &distribution_keys(),
                                   &distribution_uniform_keys(),
                                   &distribution_sieve_keys(),
                                   &distribution_mixture_keys(),
                                   &distribution_fraction_keys(),
                                   &stage_keys(),
                                   &stage_end_keys(),
                                   &stage_condition_keys(),
                                   &stage_wall_force_keys(),
                                   &stage_wall_pressure_keys(),
                                   &stage_wall_displacement_keys(),
                                   &output_keys(),
                                   &track_keys()};
  out.push_back(&bond_keys());
  for (const auto& m : protocol::lab_tests()) out.push_back(&m.keys());
  return out;
}

}  // namespace granum::app
