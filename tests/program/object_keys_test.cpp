// The key tables of [[wall]], [[particles]] and [[stage]] (wall_keys.cpp, particles_keys.cpp,
// stage_keys.cpp) are the readers' own: every declared key is accepted where its table applies, a
// number out of the table's range is refused with the table's range and unit, and a key no table
// declares is refused, at every section, variant and sub-table. A reader that checked a range or a unit of its own, or
// a table that declared a key its reader does not take, fails here.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>

#include <fmt/format.h>

#include "granum/app/case_keys.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/core/error.hpp"

namespace granum::app {
namespace {

// Every table of the three sections has a valid place in this case; keys whose variant differs
// (a servo's force, a file source's overlap_tolerance) have places of their own below.
const char* const base = R"(
[simulation]
dt = 2e-6
[contact]
preset = "hertz_mindlin"
[[material]]
name = "glass"
density = 2500
youngs_modulus = 5e7
poisson_ratio = 0.25
restitution = 0.5
friction = 0.5
[[material]]
name = "steel"
rigid = true
restitution = 0.5
friction = 0.3

[[wall]]
name = "floor"
type = "plane"
material = "steel"
point = [0, 0, 0]
normal = [0, 0, 1]
[[wall]]
name = "lid"
type = "disk"
material = "steel"
point = [0.01, 0.01, 0.03]
normal = [0, 0, -1]
radius = 0.01
velocity_table = { times = [0, 1], velocities = [[0, 0, 0], [0, 0, -0.01]] }
[[wall]]
name = "can"
type = "cylinder"
material = "steel"
point = [0.01, 0.01, 0]
axis = [0, 0, 1]
radius = 0.01
length = 0.04
[[wall]]
name = "bx"
type = "box"
material = "steel"
lo = [-0.1, -0.1, -0.1]
hi = [0.2, 0.2, 0.2]
open = ["zhi"]
[[wall]]
name = "plate"
type = "disk"
material = "steel"
point = [0.01, 0.01, 0.05]
normal = [0, 0, -1]
radius = 0.01
servo = { force = 1, max_speed = 0.01 }
[[wall]]
name = "ball"
type = "sphere"
material = "steel"
point = [0.3, 0.3, 0.3]
radius = 0.0011

[[particles]]
lattice = { origin = [0.008, 0.008, 0.0015], spacing = [0.003, 0.003, 0.003], counts = [2, 2, 2] }
radius = 0.001
material = "glass"
velocity = [0, 0, 0]
angular_velocity = [0, 0, 0]
[[particles]]
random = { cylinder = { center = [0.01, 0.01], radius = 0.006, z_min = 0.01, z_max = 0.02 } }
material = "glass"
diameter_distribution = { kind = "sieve", sizes = [1e-3, 1.5e-3], passing = [0, 1], report_sizes = [1e-3] }
count = 5
stage = "press"
[[particles]]
random = { lo = [0.005, 0.005, 0.021], hi = [0.015, 0.015, 0.027] }
material = "glass"
radius_range = [4e-4, 5e-4]
count = 3
max_attempts = 100
[[particles]]
file = "grains.csv"
overlap_tolerance = 1e-3
[[particles]]
dump = "dump.liggghts"
types = ["glass"]
[[particles]]
random = { lo = [0.005, 0.005, 0.03], hi = [0.015, 0.015, 0.04] }
material = "glass"
diameter_distribution = { kind = "uniform_number", d_min = 1e-3, d_max = 1.2e-3 }
volume = 1e-8
batch_every = 1e-3
[[particles]]
random = { lo = [0.005, 0.005, 0.04], hi = [0.015, 0.015, 0.05] }
material = "glass"
diameter_distribution = { kind = "mixture", fractions = [{ d_min = 1e-3, d_max = 1.2e-3, mass_share = 1 }] }
mass = 1e-5
[[particles]]
random = { lo = [0.005, 0.005, 0.05], hi = [0.015, 0.015, 0.06] }
material = "glass"
diameter_range = [8e-4, 1e-3]
count = 2
[[particles]]
lattice = { origin = [0.1, 0.1, 0.1], spacing = [0.003, 0.003, 0.003], counts = [1, 1, 1] }
diameter = 0.002
material = "glass"
[[particles]]
granule = { diameter = 2e-3, primaries = 300, porosity = 0.45, center = [0.3, 0.3, 0.3], seed = 3, gap_tolerance = 0.01, growth_friction = 0.5, overlap_bound = 1e-3, max_steps = 100000, strict = true, save = "granule.csv", diameter_distribution = { kind = "uniform_number", d_min = 1e-4, d_max = 1.2e-4 } }
material = "glass"

[[stage]]
name = "settle"
kind = "settle"
gravity = [0, 0, -9.81]
kinetic_energy_below = 1e-9
min_time = 0
max_time = 0.001
check_every = 50
remove_above = 0.05
remove_by = "top"
[[stage]]
name = "press"
wall_pressure_above = { wall = "lid", value = 1000, area = 1e-4 }
max_time = 0.001
[stage.walls.lid]
servo = { pressure = 2000, max_speed = 0.01, alpha = 0.4, ramp_time = 0.0005, area = 1e-4 }
[[stage]]
name = "more"
wall_force_above = { wall = "floor", value = 0.1, component = "z" }
max_time = 0.001
[[stage]]
name = "disp"
wall_displacement = { wall = "lid", value = 1e-4 }
max_time = 0.001
[[stage]]
name = "end"
steps = 10
[[stage]]
name = "timed"
time = 1e-3
[[stage]]
name = "quiet"
kinetic_energy_per_grain_below = 1e-12
max_time = 0.001
[[stage]]
name = "poured"
poured = true
)";

// Where each table's keys are set: the table, else the key.
const std::map<std::string, std::string> table_place{
    {"wall", "wall[1]"},
    {"wall_plane", "wall[1]"},
    {"wall_disk", "wall[2]"},
    {"wall_cylinder", "wall[3]"},
    {"wall_box", "wall[4]"},
    {"wall_sphere", "wall[6]"},
    {"wall_motion", "wall[1]"},
    {"wall_velocity_table", "wall[2].velocity_table"},
    {"wall_servo", "stage[2].walls.lid.servo"},
    {"particles", "particles[1]"},
    {"particles_import", "particles[4]"},
    {"particles_dump", "particles[5]"},
    {"particles_grains", "particles[1]"},
    {"particles_random", "particles[3]"},
    {"particles_granule", "particles[10]"},
    {"particles_granule_spec", "particles[10].granule"},
    {"particles_lattice", "particles[1].lattice"},
    {"particles_region", "particles[3].random"},
    {"particles_cylinder", "particles[2].random.cylinder"},
    {"particles_distribution", "particles[2].diameter_distribution"},
    {"particles_uniform", "particles[6].diameter_distribution"},
    {"particles_sieve", "particles[2].diameter_distribution"},
    {"particles_mixture", "particles[7].diameter_distribution"},
    {"particles_fraction", "particles[7].diameter_distribution.fractions[1]"},
    {"stage", "stage[1]"},
    {"stage_end", "stage[1]"},
    {"stage_condition", "stage[1]"},
    {"stage_wall_force", "stage[3].wall_force_above"},
    {"stage_wall_pressure", "stage[2].wall_pressure_above"},
    {"stage_wall_displacement", "stage[4].wall_displacement"},
};
const std::map<std::string, std::string> key_place{
    {"wall_servo.force", "wall[5].servo"},
    {"particles.file", "particles[4]"},
    {"particles.dump", "particles[5]"},
    {"particles.random", "particles[3]"},
    {"particles.granule", "particles[10]"},
    {"particles.stage", "particles[2]"},
    {"particles_grains.diameter", "particles[9]"},
    {"particles_random.diameter_range", "particles[8]"},
    {"particles_random.diameter_distribution", "particles[2]"},
    {"particles_random.volume", "particles[6]"},
    {"particles_random.batch_every", "particles[6]"},
    {"particles_random.mass", "particles[7]"},
    {"particles_region.cylinder", "particles[2].random"},
    {"stage.walls", "stage[2]"},
    {"stage_end.steps", "stage[5]"},
    {"stage_end.time", "stage[6]"},
    {"stage_end.wall_force_above", "stage[3]"},
    {"stage_end.wall_pressure_above", "stage[2]"},
    {"stage_end.wall_displacement", "stage[4]"},
    {"stage_end.kinetic_energy_per_grain_below", "stage[7]"},
    {"stage_end.poured", "stage[8]"},
};

std::string error_of(const std::vector<std::string>& sets) {
  try {
    parse_case(base, "case.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<const KeyTable*> object_tables() {
  std::vector<const KeyTable*> out;
  for (const KeyTable* t : all_key_tables()) {
    const std::string g = t->group.empty() ? t->section : t->group;
    if (g == "wall" || g == "particles" || g == "stage") out.push_back(t);
  }
  return out;
}

std::string place_of(const KeyTable& t, const KeySpec& k) {
  if (auto it = key_place.find(t.section + "." + k.name); it != key_place.end()) return it->second;
  return table_place.at(t.section);
}

// A value outside the key's range (or of the wrong type where it has none), and what the message
// must then say: the table's range and unit.
struct Bad {
  std::string value, expect;
};
Bad bad_value(const KeySpec& k) {
  const Range& r = k.range;
  const bool bounded = r.lo || r.hi;
  const double out = r.lo ? (r.lo_open ? *r.lo : *r.lo - 1) : r.hi ? *r.hi + 1 : 0;
  switch (k.type) {
    case KeyType::number:
      if (!bounded) return {"\"x\"", fmt::format("expected a number {} [{}]", r.text(), k.unit)};
      return {fmt::format("{}", out), fmt::format("is out of range; expected a number {} [{}]", r.text(), k.unit)};
    case KeyType::integer:
      return {fmt::format("{}", static_cast<std::int64_t>(out)),
              fmt::format("is out of range; expected an integer in [{}, {}]", static_cast<std::int64_t>(*r.lo),
                          static_cast<std::int64_t>(*r.hi))};
    case KeyType::number_list:
      return {bounded ? fmt::format("[{}]", out) : "\"x\"", fmt::format("[{}]", k.unit)};
    case KeyType::integer_triple:
      return {fmt::format("[{}, 1, 1]", out), r.text()};
    default:
      return {"12345", ""};
  }
}

TEST(ObjectKeys, TheBaseCaseIsValid) { EXPECT_EQ(error_of({}), ""); }

TEST(ObjectKeys, EveryTableHasAPlaceAndAGroup) {
  const auto tables = object_tables();
  EXPECT_EQ(tables.size(), table_place.size());
  for (const KeyTable* t : tables) EXPECT_TRUE(table_place.count(t->section)) << t->section;
}

TEST(ObjectKeys, EveryDeclaredKeyIsReadWithItsTablesRangeAndUnit) {
  int checked = 0;
  for (const KeyTable* t : object_tables())
    for (const KeySpec& k : t->keys) {
      const std::string path = place_of(*t, k) + "." + k.name;
      const Bad b = bad_value(k);
      const std::string e = error_of({path + "=" + b.value});
      SCOPED_TRACE(t->section + ": --set " + path + "=" + b.value + " -> " + e);
      EXPECT_NE(e, "");
      EXPECT_EQ(e.find("unknown key"), std::string::npos);
      EXPECT_NE(e.find(path), std::string::npos);
      EXPECT_NE(e.find(b.expect), std::string::npos);
      ++checked;
    }
  EXPECT_GT(checked, 80);
}

TEST(ObjectKeys, AKeyNoTableDeclaresIsRefusedEverywhere) {
  for (const auto& [section, place] : table_place) {
    const std::string e = error_of({place + ".zzqq=1"});
    EXPECT_NE(e.find("unknown key '" + place + ".zzqq'"), std::string::npos) << section << ": " << e;
  }
}

TEST(ObjectKeys, AKeyOfAnotherVariantNamesTheVariantsKeys) {
  EXPECT_NE(error_of({"wall[1].radius=1"}).find("does not apply to a plane wall; a plane takes: point, normal"),
            std::string::npos);
  EXPECT_NE(error_of({"particles[2].diameter_distribution.d_min=1e-3"})
                .find("does not apply to kind = \"sieve\", which takes: sizes, passing"),
            std::string::npos);
  // a file source takes no lattice keys, though a lattice does
  EXPECT_NE(error_of({"particles[4].radius=1e-3"}).find("unknown key 'particles[4].radius'"), std::string::npos);
}

// the stage reader takes EndKind from the position of the key in its table
TEST(ObjectKeys, TheEndConditionsAreInTheOrderOfEndKind) {
  const auto ends = stage_end_keys().names();
  ASSERT_EQ(ends.size(), static_cast<std::size_t>(EndKind::poured) + 1);
  for (std::size_t k = 0; k < ends.size(); ++k) EXPECT_EQ(ends[k], to_string(static_cast<EndKind>(k)));
}

TEST(ObjectKeys, GranumKeysPrintsASectionWithItsVariants) {
  std::vector<std::string> wall;
  for (const KeyTable* t : all_key_tables())
    if (t->section == "wall" || t->group == "wall") wall.push_back(t->section);
  EXPECT_EQ(wall.size(), 9u);
  for (const KeyTable* t : object_tables())
    for (const KeySpec& k : t->keys) EXPECT_FALSE(k.doc.empty()) << t->section << "." << k.name;
}

}  // namespace
}  // namespace granum::app
