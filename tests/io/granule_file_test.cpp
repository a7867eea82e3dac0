// Granule files (io/granule_file.hpp): exact round trip, readable as plain particle CSV, and
// clear errors for a missing, truncated or foreign file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "granum/core/error.hpp"
#include "granum/io/granule_file.hpp"

using namespace granum;
namespace fs = std::filesystem;

namespace {
generate::Granule sample() {
  generate::Granule g;
  g.spec.diameter = 2e-3;
  g.spec.porosity = 0.4;
  g.spec.seed = 12345678901234ULL;
  g.spec.gap_tolerance = 0.01;
  g.porosity = 0.40000000000000013;
  g.coordination = 1.0 / 3.0;
  g.bond_pairs = 77;
  g.max_overlap = 1.2345678901234567e-3;
  for (int k = 0; k < 50; ++k) {
    // values with full 17-digit mantissas
    const real_t a = std::sin(1.0 + k) * 9.7e-4, b = std::cos(2.0 + 3 * k) * 9.1e-4, c = std::sin(0.3 * k) * 8.9e-4;
    g.id.push_back(k);
    g.x.push_back({a, b, c});
    g.radius.push_back(3e-5 * (1 + 0.1 * std::sin(7.0 * k)));
  }
  return g;
}

fs::path tmp(const std::string& name) { return fs::temp_directory_path() / ("granum_granule_" + name); }

std::string message(const fs::path& p) {
  try {
    io::read_granule(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(GranuleFile, RoundTripIsExact) {
  const auto g = sample();
  const fs::path p = tmp("rt.csv");
  io::write_granule(p, g, "zeolite");
  const auto f = io::read_granule(p);
  EXPECT_EQ(f.diameter, g.spec.diameter);
  EXPECT_EQ(f.porosity, g.porosity);
  EXPECT_EQ(f.porosity_target, g.spec.porosity);
  EXPECT_EQ(f.seed, g.spec.seed);
  EXPECT_EQ(f.count, 50);
  EXPECT_EQ(f.coordination, g.coordination);
  EXPECT_EQ(f.bond_pairs, 77);
  EXPECT_EQ(f.max_overlap, g.max_overlap);
  ASSERT_EQ(f.primaries.size(), 50u);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(f.primaries[k].init.id, g.id[k]);
    EXPECT_EQ(f.primaries[k].init.radius, g.radius[k]);
    EXPECT_EQ(f.primaries[k].init.x.x, g.x[k].x);
    EXPECT_EQ(f.primaries[k].init.x.y, g.x[k].y);
    EXPECT_EQ(f.primaries[k].init.x.z, g.x[k].z);
    EXPECT_EQ(f.primaries[k].material_name, "zeolite");
  }
  // the same file is granum particle CSV, as `[[particles]] file = ...` reads it
  const auto plain = io::read_particles_csv(p);
  ASSERT_EQ(plain.size(), 50u);
  EXPECT_EQ(plain[49].init.x.z, g.x[49].z);
  fs::remove(p);
}

TEST(GranuleFile, MissingTruncatedAndForeignFilesAreNamed) {
  const fs::path missing = tmp("missing.csv");
  fs::remove(missing);
  EXPECT_NE(message(missing).find("granum_granule_missing.csv: cannot open"), std::string::npos) << message(missing);

  const fs::path p = tmp("t.csv");
  io::write_granule(p, sample(), "zeolite");
  std::stringstream buf;
  buf << std::ifstream(p).rdbuf();
  const std::string text = buf.str();

  const fs::path half = tmp("half.csv");  // cut inside the last row
  std::ofstream(half) << text.substr(0, text.size() - 7);
  EXPECT_NE(message(half).find("half.csv:61: the last line has no end of line"), std::string::npos) << message(half);

  const fs::path rows = tmp("rows.csv");  // cut after row 40
  std::string cut = text;
  std::size_t at = 0;
  for (int k = 0; k < 11 + 40; ++k) at = cut.find('\n', at) + 1;  // 10 header lines, the column names
  std::ofstream(rows) << cut.substr(0, at);
  EXPECT_NE(message(rows).find("rows.csv:51: 40 primaries, the header's count is 50"), std::string::npos)
      << message(rows);

  const fs::path foreign = tmp("foreign.csv");  // plain particle CSV, not a granule
  std::ofstream(foreign) << "id,radius,material,x,y,z\n0,1e-3,m,0,0,0\n";
  EXPECT_NE(message(foreign).find("foreign.csv:1: not a granum granule file"), std::string::npos) << message(foreign);

  const fs::path nohead = tmp("nohead.csv");  // header line lost
  std::string h = text;
  h.erase(h.find("# seed"), h.find("# count") - h.find("# seed"));
  std::ofstream(nohead) << h;
  EXPECT_NE(message(nohead).find("no 'seed' line"), std::string::npos) << message(nohead);

  const fs::path badnum = tmp("badnum.csv");
  std::string b = text;
  b.replace(b.find("# count = 50"), 12, "# count = 5x");
  std::ofstream(badnum) << b;
  EXPECT_NE(message(badnum).find("badnum.csv:6: count = '5x' is not a number"), std::string::npos) << message(badnum);
  for (const auto& f : {p, half, rows, foreign, nohead, badnum}) fs::remove(f);
}
