// The case parser: a valid case reads into the expected structs, --set overrides are applied and
// validated like the file, and errors name the place, the key, the value and what is expected.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "granum/app/case_parser.hpp"
#include "granum/app/toml_reader.hpp"
#include "granum/core/error.hpp"
#include "program_test_util.hpp"

namespace granum::app {
namespace {

std::string tiny() { return test::tiny_case(); }

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_case(text, "case.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseParser, ReadsTinyCase) {
  const CaseConfig c = parse_case(tiny(), "dir/tiny.toml");
  EXPECT_EQ(c.name, "tiny");
  ASSERT_TRUE(c.simulation.dt);
  EXPECT_DOUBLE_EQ(*c.simulation.dt, 2e-6);
  EXPECT_DOUBLE_EQ(c.simulation.gravity.z, -9.81);
  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_EQ(c.materials[0].m.name, "glass");
  EXPECT_DOUBLE_EQ(c.materials[0].m.E, 5e7);
  EXPECT_TRUE(c.materials[1].m.rigid);
  ASSERT_EQ(c.walls.size(), 1u);
  EXPECT_EQ(c.walls[0].type, "plane");
  ASSERT_EQ(c.sources.size(), 1u);
  EXPECT_EQ(c.sources[0].kind, SourceKind::lattice);
  EXPECT_EQ(c.sources[0].counts[2], 3);
  ASSERT_EQ(c.stages.size(), 1u);
  EXPECT_EQ(c.stages[0].end, EndKind::time);
  EXPECT_DOUBLE_EQ(c.stages[0].value, 0.002);
  EXPECT_EQ(c.law.normal, contact::NormalKind::hertz);
  EXPECT_NE(c.materials[0].where.find("dir/tiny.toml:"), std::string::npos);
}

TEST(CaseParser, OverridesAreAppliedAndValidated) {
  const CaseConfig c = parse_case(tiny(), "tiny.toml",
                                  {"simulation.dt=1e-7", "material.glass.friction=0.25", "material[2].restitution=0.9",
                                   "contact.rolling=epsd", "stage[1].time=0.5"});
  EXPECT_DOUBLE_EQ(*c.simulation.dt, 1e-7);
  EXPECT_DOUBLE_EQ(c.materials[0].m.mu, 0.25);
  EXPECT_DOUBLE_EQ(c.materials[1].m.e_n, 0.9);
  EXPECT_EQ(c.law.rolling, contact::RollingKind::epsd);
  EXPECT_DOUBLE_EQ(c.stages[0].value, 0.5);
  const std::string e = error_of(tiny(), {"simulation.dt=-1"});
  EXPECT_NE(e.find("--set simulation.dt=-1"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  const std::string typo = error_of(tiny(), {"simulation.dtt=1e-7"});
  EXPECT_NE(typo.find("did you mean 'simulation.dt'"), std::string::npos) << typo;
}

TEST(CaseParser, ErrorsNameFileLineKeyValueAndExpectation) {
  std::string t = tiny();
  t.replace(t.find("poisson_ratio = 0.25"), 20, "poisson_ratio = 0.75");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("case.toml:13:17"), std::string::npos) << e;
  EXPECT_NE(e.find("material[1].poisson_ratio = 0.75"), std::string::npos) << e;
  EXPECT_NE(e.find("(-1, 0.5)"), std::string::npos) << e;
}

TEST(CaseParser, NearestKey) {
  EXPECT_EQ(nearest("denisty", {"density", "friction"}), "density");
  EXPECT_EQ(nearest("restitutoin", {"restitution", "radius"}), "restitution");
  EXPECT_EQ(nearest("zzzzzz", {"density", "friction"}), "");
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("ab", "ba"), 1);
}

TEST(CaseParser, StageWallMotionAndConditions) {
  std::string t = tiny();
  t += R"(
[[stage]]
name = "press"
wall_displacement = { wall = "floor", value = 0.001 }
max_time = 1.0
[stage.walls.floor]
velocity_table = { times = [0, 0.1], velocities = [[0, 0, 0], [0, 0, 0.01]] }
)";
  const CaseConfig c = parse_case(t, "case.toml");
  ASSERT_EQ(c.stages.size(), 2u);
  EXPECT_EQ(c.stages[1].end, EndKind::wall_displacement);
  ASSERT_EQ(c.stages[1].walls.size(), 1u);
  EXPECT_EQ(c.stages[1].walls[0].motion.motion.kind, walls::MotionKind::table);
  EXPECT_DOUBLE_EQ(c.stages[1].walls[0].motion.motion.velocities[1].z, 0.01);
}

}  // namespace
}  // namespace granum::app
