// The [bonds] section: its keys land in the BondSpec the runner applies (strength spreads from
// strength_cov times the means, the seed from [simulation]), at_stage defaults to the first stage,
// and a case with [bonds] builds and creates the bonds of the lattice's neighbour pairs at the
// start of that stage; bad values are refused naming the key.
#include <gtest/gtest.h>

#include "granum/app/bond_section.hpp"
#include "granum/app/case_builder.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/core/error.hpp"
#include "program_test_util.hpp"

namespace granum::app {
namespace {

std::string with_bonds(const std::string& body) { return test::tiny_case() + "\n[bonds]\n" + body; }

const char* kBase = "normal_stiffness = 1e10\nshear_stiffness = 4e9\ntensile_strength = 2e6\nshear_strength = 3e6\n";

TEST(BondSection, KeysLandInTheSpec) {
  const CaseConfig c = parse_case(
      with_bonds(std::string(kBase) + "radius_multiplier = 0.7\nstrength_distribution = \"normal\"\n"
                                      "strength_cov = 0.1\ncriterion = \"combined\"\ngap_tolerance = 1.2e-3\n"),
      "case.toml", {"simulation.seed=17"});
  ASSERT_TRUE(c.bonds);
  const auto& p = c.bonds->params;
  EXPECT_DOUBLE_EQ(p.kn, 1e10);
  EXPECT_DOUBLE_EQ(p.ks, 4e9);
  EXPECT_DOUBLE_EQ(p.lambda, 0.7);
  EXPECT_EQ(p.tensile.kind, sim::StrengthKind::normal);
  EXPECT_DOUBLE_EQ(p.tensile.mean, 2e6);
  EXPECT_DOUBLE_EQ(p.tensile.spread, 2e5);
  EXPECT_DOUBLE_EQ(p.shear.spread, 3e5);
  EXPECT_EQ(p.criterion, contact::bond::Criterion::combined);
  EXPECT_EQ(p.seed, 17u);
  EXPECT_DOUBLE_EQ(c.bonds->gap_tolerance, 1.2e-3);
  EXPECT_EQ(c.bonds->at_stage, "settle");  // the first stage
}

TEST(BondSection, CreatedAtTheStageStart) {
  // the tiny case's 3 x 3 x 3 lattice at spacing 3 mm, radius 1 mm: gaps of 1 mm between the
  // 3 * 3 * 3 * 2 = 54 neighbour pairs, 3.2 mm and more to the others
  const CaseConfig c = parse_case(with_bonds(std::string(kBase) + "gap_tolerance = 1.1e-3\n"), "case.toml");
  BuiltCase b = build_case(c);
  EXPECT_EQ(create_stage_bonds(c.bonds, *b.sim, "other"), -1);
  EXPECT_EQ(create_stage_bonds(c.bonds, *b.sim, "settle"), 54);
  EXPECT_EQ(b.sim->bonds().size(), 54u);
}

TEST(BondSection, BadValuesNameTheKey) {
  auto error_of = [](const std::string& text) {
    try {
      parse_case(text, "case.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(with_bonds("normal_stiffness = 1e10\nshear_stiffness = -4e9\ntensile_strength = 2e6\n"
                                "shear_strength = 3e6\n"))
                .find("bonds.shear_stiffness = -4000000000 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(with_bonds(std::string(kBase) + "strength_distribution = \"weibul\"\n")).find("weibull"),
            std::string::npos);
  EXPECT_NE(error_of(with_bonds(std::string(kBase) + "weibull_modulus = 3\n")).find("applies only"), std::string::npos);
  EXPECT_NE(error_of(with_bonds(std::string(kBase) + "criterion = \"tension\"\n")).find("bonds.criterion"),
            std::string::npos);
  EXPECT_NE(error_of(with_bonds(std::string(kBase) + "gap_tolerance = -1\n")).find("bonds.gap_tolerance"),
            std::string::npos);
}

}  // namespace
}  // namespace granum::app
