// CaseConfig: a case file after parsing and validation, as plain structs (docs/case-file.md).
//
// The TOML is read once, at the boundary (case_parser.hpp); everything after it (building the
// Simulation, the runner, `granum check`) works on these structs and never sees TOML. Every spec
// keeps `where`, the FILE:LINE:COLUMN it came from, so that errors found later (a wall that leaves
// no room, an insertion that cannot place its grains) still point into the case file.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granum/contact/contact_law.hpp"
#include "granum/core/domain.hpp"
#include "granum/generate/granule.hpp"
#include "granum/sim/bond_table.hpp"
#include "granum/state/material.hpp"
#include "granum/walls/wall.hpp"

namespace granum::protocol {
struct LabTestSpec;
}

namespace granum::app {

struct SimulationSpec {
  std::optional<real_t> dt;                    // [s], > 0
  std::optional<real_t> dt_rayleigh_fraction;  // dt = f dt_Rayleigh, f in (0, 1]
  Vec3 gravity{0, 0, -9.81};                   // [m/s^2]
  real_t skin = 0;                             // [m]; 0: 0.2 R_min (engine default)
  real_t local_damping = 0;                    // [-], [0, 1)
  real_t max_overlap = 0.1;                    // [-], (0, 1]
  std::uint64_t seed = 1;
  int threads = 0;       // 0: OpenMP default
  std::string where_dt;  // where dt or dt_rayleigh_fraction was given
};

struct MaterialSpec {
  state::Material m;
  std::string where;
};

struct PairSpec {
  state::PairOverride o;
  std::string where;
};

// A servo: the wall moves along its normal so that the grains' compressive normal load on it
// (measure::wall_load) approaches a target stress, through protocol::PressureServo:
//   v = clamp(alpha A / (K_w dt + C_w) (sigma_target - N_w / A), -max_speed, max_speed)
// A target force F is a target stress F / A with A = 1 m^2.
struct ServoSpec {
  real_t pressure = 0;    // sigma_target [Pa] (or the force [N] when by_force)
  real_t area = 0;        // A [m^2]; 0 until resolved from a lab test's plate or the disk radius
  bool by_force = false;  // given as force = F [N]: area 1 m^2
  real_t alpha = 0.5;     // [-], (0, 1)
  real_t max_speed = 0;   // [m/s]
  real_t ramp_time = 0;   // [s]; > 0: the target goes linearly from the stage-start load to pressure
  real_t accel_time = 0;  // [s]; > 0: the wall's speed grows to max_speed over at least this time
  std::string where;
};

struct MotionSpec {
  walls::WallMotion motion;        // fixed, constant or table (table times relative, see below)
  std::optional<ServoSpec> servo;  // controlled
  std::string where;
};

struct WallSpec {
  std::string name;
  std::string type;  // plane | disk | cylinder | sphere | box
  std::string material;
  Vec3 point{}, normal{0, 0, 1};  // a sphere: its centre
  real_t radius = 0, length = 0;
  Vec3 lo{}, hi{};                // box
  std::vector<std::string> open;  // box faces left out: xlo xhi ylo yhi zlo zhi
  MotionSpec motion;              // from t = 0; table times are absolute
  std::string where;
};

enum class SourceKind { file, dump, lattice, random, granule };

// A grain size distribution (generate/size_distribution.hpp), diameters [m].
struct DistributionSpec {
  std::string kind;             // uniform_number | uniform_volume | sieve | mixture; "" for radius/diameter/ranges
  real_t d_min = 0, d_max = 0;  // uniform_* (and the constant size: d_min = d_max)
  std::vector<real_t> sizes, passing;            // sieve: sizes [m] increasing, passing mass fractions [-] 0 .. 1
  std::vector<real_t> fr_min, fr_max, fr_share;  // mixture fractions [m], [m], mass share [-]
  std::vector<real_t> report_sizes;              // sizes [m] at which the realised passing is reported
};

struct ParticleSourceSpec {
  SourceKind kind = SourceKind::lattice;
  std::string stage;        // insert at the start of this stage; empty: before the first
  std::string material;     // lattice, random, and the default of a file
  Vec3 velocity{};          // lattice, random [m/s]
  Vec3 angular_velocity{};  // lattice, random [rad/s], in the global frame (docs/case-file.md)
  // file / dump
  std::string path;                      // resolved against the case file's folder
  std::vector<std::string> types;        // dump: material of type 1, 2, ...
  real_t overlap_tolerance = 1e-6;       // [-] of the smaller radius
  bool overlap_tolerance_given = false;  // false: the default, or a granule file's (overlap_tolerance_of)
  // lattice
  Vec3 origin{}, spacing{};
  int counts[3] = {0, 0, 0};
  // lattice and random
  real_t r_min = 0, r_max = 0;  // [m]; lattice uses r_min
  // random
  Vec3 lo{}, hi{};
  std::int64_t count = 0;         // grains, or 0 when volume is given
  real_t volume = 0;              // total grain volume [m^3] (from mass / density when mass is given)
  real_t mass = 0;                // total grain mass [kg] as given (0: not given)
  std::int64_t max_attempts = 0;  // 0: 1000 per grain (200 per grain and batch for a pour)
  // pour (generate::Pour): a random source with a diameter_distribution, a cylinder region,
  // a mass or batch_every
  bool pour = false;
  bool cylinder = false;                  // region: vertical cylinder instead of the box lo..hi
  Vec3 cyl_center{};                      // [x, y, z_min] [m]
  real_t cyl_radius = 0, cyl_height = 0;  // [m]
  DistributionSpec dist;
  real_t batch_every = 0;  // [s]; 0: one batch (left-over grains are an error)
  // granule (generate::build_granule, built when the case is built): the builder's spec (its
  // sizes from `dist` when dist.kind is set, its seed [simulation] seed unless given), the centre
  // it is moved to, and the granule file to save (resolved against the case file's folder; "" none)
  generate::GranuleSpec granule;
  Vec3 center{};
  std::string save;
  std::string granule_path;                      // "particles[2].granule", for the builder's errors
  std::map<std::string, std::string> where_key;  // granule key -> FILE:LINE:COL of its value
  std::string where;
};

enum class EndKind {
  time,
  steps,
  kinetic_energy_below,
  wall_force_above,
  wall_pressure_above,
  wall_displacement,
  kinetic_energy_per_grain_below,
  poured,
  lab_test  // decided by the lab test that generated the stage (StageSpec::owner)
};

struct StageWallMotion {
  std::string wall;
  MotionSpec motion;  // table times relative to the stage start
};

struct StageSpec {
  std::string name, kind;
  EndKind end = EndKind::time;
  real_t value = 0;                  // [s], [steps], [J], [N], [Pa], [m]
  std::string wall;                  // wall conditions
  std::string component = "normal";  // wall_force_above: normal | x | y | z | magnitude
  real_t area = 0;                   // wall_pressure_above [m^2]
  real_t min_time = 0;               // [s], conditions other than time/steps
  std::optional<real_t> max_time;    // [s]; the stage ends with a warning when reached
  std::int64_t check_every = 100;    // [steps], kinetic_energy_below
  real_t hold_time = 0;              // [s], kinetic energy conditions: met at every test over this time
  std::optional<Vec3> gravity;
  std::vector<StageWallMotion> walls;
  bool poured = false;                 // the end condition counts only once every pour has inserted all its grains
  int owner = -1;                      // index into CaseConfig::lab_tests of the test that generated it
  std::optional<real_t> remove_above;  // leveling at the stage start: remove grains above this z [m]
  bool remove_by_top = false;          // by the grain's top (z + r) instead of its centre
  std::string where;
};

struct TrackSpec {
  std::string name;  // output file NAME.csv
  std::vector<std::int64_t> ids;
  std::optional<Vec3> nearest;  // [m]
  int neighbours = 4;
  std::string stage;  // pick at the start of this stage; "" the first
  std::string where;
};

struct OutputSpec {
  std::string dir;                           // empty: runs/<case name>
  std::optional<real_t> series_every;        // [s]
  std::optional<std::int64_t> series_steps;  // [steps]
  std::optional<real_t> vtk_every;           // [s]
  std::optional<std::int64_t> vtk_steps;     // [steps]
  bool vtk = true;
  bool vtk_contacts = false;
  bool vtk_binary = false;
  std::optional<real_t> checkpoint_every;        // wall-clock [s]
  std::optional<std::int64_t> checkpoint_steps;  // [steps]
  int checkpoint_keep = 3;
  real_t progress_every = 5;  // [s] of wall clock between plain progress lines
};

// [bonds] (bond_section.hpp): parallel bonds created at the start of a stage.
struct BondSpec {
  sim::BondParams params;    // the strengths' seed is [simulation] seed
  real_t gap_tolerance = 0;  // [m]
  std::string at_stage;      // bonds are created at the start of this stage
  std::string where;
};

struct CaseConfig {
  std::string name;  // file stem
  std::string path;  // as given
  std::string text;  // the file's text, stored in checkpoints
  std::vector<std::string> overrides;
  std::string title;
  SimulationSpec simulation;
  bool has_domain = false;
  Domain domain;
  std::string where_domain;  // where [domain] hi was given
  contact::ContactLawConfig law;
  std::string preset;
  std::vector<MaterialSpec> materials;
  std::vector<PairSpec> pairs;
  std::vector<WallSpec> walls;
  std::vector<ParticleSourceSpec> sources;
  std::vector<StageSpec> stages;
  OutputSpec output;
  // the lab tests of the case, one per registered section present ([oedometer], ...)
  std::vector<std::shared_ptr<protocol::LabTestSpec>> lab_tests;
  std::vector<TrackSpec> tracks;
  std::optional<BondSpec> bonds;
};

std::string to_string(EndKind k);

}  // namespace granum::app
