// [[particles]] granule = { ... } and [[wall]] type = "sphere" in a case file: the granule is
// built when the case is built (generate::build_granule), runs, and its realised porosity,
// recomputed here from particles_final.csv against the sphere volume pi D^3 / 6, is the target;
// `save` then `file =` gives bitwise the same grains; a target the builder cannot reach is an
// error at the porosity key (FILE:LINE:COL); a saved granule reloads with the overlap tolerance its
// file records.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/runner.hpp"
#include "granum/core/error.hpp"
#include "granum/io/granule_file.hpp"

namespace granum::app {
namespace {

namespace fs = std::filesystem;

fs::path work(const std::string& name) {
  const auto p = fs::path(testing::TempDir()) / ("granum_granule_case_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

constexpr double D = 2e-3, phi = 0.45;
constexpr int N = 300;

// Hertz-Mindlin glass, no gravity; `source` is the [[particles]] block.
std::string case_text(const std::string& source, const std::string& extra = "", bool material = true) {
  return R"([simulation]
dt_rayleigh_fraction = 0.2
gravity = [0, 0, 0]
seed = 5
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
)" + extra +
         "[[particles]]\n" + source + (material ? "\nmaterial = \"glass\"" : "") + R"(
[[stage]]
name = "hold"
steps = 20
[output]
series_steps = 10
vtk = false
)";
}

std::string granule_source(const std::string& center, const std::string& more = "") {
  return "granule = { diameter = 2e-3, primaries = 300, porosity = 0.45, center = " + center + more + " }";
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Grain {
  double r, x, y, z;
};

// id -> grain from a granum particle CSV (particles_final.csv)
std::map<long, Grain> read_final(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header
  std::map<long, Grain> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[6];
    for (auto& s : f) std::getline(ss, s, ',');
    out[std::stol(f[0])] = {std::stod(f[1]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5])};
  }
  return out;
}

TEST(GranuleCase, RunsAndHasTheTargetPorosityInsideTheSphereWall) {
  const fs::path dir = work("run");
  const std::string wall = R"([[wall]]
name = "shell"
type = "sphere"
material = "steel"
point = [1e-3, 2e-3, 3e-3]
radius = 1e-3
)";
  const CaseConfig c = parse_case(case_text(granule_source("[1e-3, 2e-3, 3e-3]", ", save = \"g.csv\""), wall),
                                  (dir / "granule.toml").string(), {});
  RunOptions o;
  o.out = dir / "out";
  o.quiet = true;
  Runner r(c, build_case(c), o);
  ASSERT_EQ(r.run(), RunOutcome::completed);
  EXPECT_EQ(r.sim().step_count(), 20);

  const auto grains = read_final(dir / "out" / "particles_final.csv");
  ASSERT_EQ(grains.size(), static_cast<std::size_t>(N));
  double v = 0, worst = 0;
  for (const auto& [id, g] : grains) {
    v += 4.0 / 3.0 * pi * g.r * g.r * g.r;
    const double out =
        std::sqrt((g.x - 1e-3) * (g.x - 1e-3) + (g.y - 2e-3) * (g.y - 2e-3) + (g.z - 3e-3) * (g.z - 3e-3)) + g.r -
        0.5 * D;
    worst = std::max(worst, out / g.r);
  }
  const double porosity = 1 - v / (pi / 6 * D * D * D);
  EXPECT_NEAR(porosity, phi, 0.01);
  EXPECT_LT(worst, 0.02) << "a primary pokes out of its container by this fraction of its radius";

  // the saved granule file: the same primaries, centred at the origin, and its header's porosity
  const io::GranuleFile f = io::read_granule(dir / "g.csv");
  ASSERT_EQ(f.primaries.size(), static_cast<std::size_t>(N));
  double vf = 0;
  for (const auto& p : f.primaries) vf += 4.0 / 3.0 * pi * p.init.radius * p.init.radius * p.init.radius;
  EXPECT_NEAR(1 - vf / (pi / 6 * D * D * D), phi, 0.01);
  EXPECT_NEAR(f.porosity, 1 - vf / (pi / 6 * D * D * D), 1e-12);
  EXPECT_EQ(f.seed, 5u);  // [simulation] seed

  // the builder's report in events.csv and run.json
  const std::string ev = read(dir / "out" / "events.csv");
  EXPECT_NE(ev.find(",granule,"), std::string::npos) << ev;
  EXPECT_NE(ev.find("built a granule of 300 primaries"), std::string::npos) << ev;
  const std::string js = read(dir / "out" / "run.json");
  EXPECT_NE(js.find("\"granules\""), std::string::npos);
  EXPECT_NE(js.find("\"bond_pairs\""), std::string::npos);
}

// A size distribution keeps its shape (d_max / d_min) and is scaled to the target solid volume;
// without `primaries` the count follows from the volume: N E[d^3] = (1 - phi) D^3 within a few grains.
TEST(GranuleCase, ADistributionIsScaledToThePorosity) {
  const std::string dist = "diameter_distribution = { kind = \"uniform_number\", d_min = 1.6e-4, d_max = 2.4e-4 }";
  // Porosity 0.44, inside the window this growth reaches with these sizes: at 0.45 one draw of six
  // left more than 5 % of the primaries without a bond partner (an error), at 0.43 one draw of
  // three jammed without friction above the target (an error). This test is about the sizes.
  constexpr double phi = 0.44;
  for (const bool with_count : {true, false}) {
    SCOPED_TRACE(with_count ? "primaries = 300" : "no primaries");
    const fs::path dir = work(with_count ? "dist_n" : "dist_v");
    const std::string src = "granule = { diameter = 2e-3, porosity = 0.44, " +
                            std::string(with_count ? "primaries = 300, " : "") + dist + " }";
    const CaseConfig c = parse_case(case_text(src), (dir / "d.toml").string(), {});
    const BuiltCase b = build_case(c);
    const auto& p = b.sim->particles();
    double v = 0, rmin = 1, rmax = 0;
    for (std::size_t k = 0; k < p.n_owned(); ++k) {
      v += 4.0 / 3.0 * pi * p.radius[k] * p.radius[k] * p.radius[k];
      rmin = std::min(rmin, p.radius[k]);
      rmax = std::max(rmax, p.radius[k]);
    }
    EXPECT_NEAR(1 - v / (pi / 6 * D * D * D), phi, 0.01);
    EXPECT_LE(rmax / rmin, 2.4 / 1.6 * (1 + 1e-12));
    EXPECT_GT(rmax / rmin, 1.3);  // 300 draws span most of the range
    if (with_count) {
      EXPECT_EQ(p.n_owned(), static_cast<std::size_t>(N));
    } else {
      // E[d^3] of d uniform in [a, b]: (b^4 - a^4) / (4 (b - a)); the factor is within one grain of 1
      const double a = 1.6e-4, bb = 2.4e-4, ed3 = (bb * bb * bb * bb - a * a * a * a) / (4 * (bb - a));
      const double expect = (1 - phi) * D * D * D / ed3;
      EXPECT_NEAR(static_cast<double>(p.n_owned()), expect, 4 * std::sqrt(expect)) << expect;
      EXPECT_EQ(b.planned_particles, static_cast<std::int64_t>(p.n_owned()));
    }
  }
}

TEST(GranuleCase, SaveThenFileGivesBitwiseTheSameGrains) {
  const fs::path dir = work("save");
  const CaseConfig a = parse_case(case_text(granule_source("[0, 0, 0]", ", seed = 11, save = \"g.csv\"")),
                                  (dir / "a.toml").string(), {});
  const BuiltCase ba = build_case(a);
  // a granule's primaries touch with the overlaps the builder relaxed: the import allows them;
  // the rows name the material
  const CaseConfig b =
      parse_case(case_text("file = \"g.csv\"\noverlap_tolerance = 0.05", "", false), (dir / "b.toml").string(), {});
  const BuiltCase bb = build_case(b);
  const auto& pa = ba.sim->particles();
  const auto& pb = bb.sim->particles();
  ASSERT_EQ(pa.n_owned(), static_cast<std::size_t>(N));
  ASSERT_EQ(pb.n_owned(), pa.n_owned());
  for (std::size_t k = 0; k < pa.n_owned(); ++k) {
    ASSERT_EQ(pa.id[k], pb.id[k]);
    EXPECT_EQ(pa.radius[k], pb.radius[k]);
    EXPECT_EQ(pa.x[k].x, pb.x[k].x);
    EXPECT_EQ(pa.x[k].y, pb.x[k].y);
    EXPECT_EQ(pa.x[k].z, pb.x[k].z);
    EXPECT_EQ(pa.material[k], pb.material[k]);
  }
}

// A saved granule loaded without overlap_tolerance: the default follows the file's recorded
// max_overlap (1.5 x), 0.01 for a file that records none, the key's 1e-6 for a plain CSV; the
// primaries' relaxed overlaps exceed 1e-6, so the plain default would refuse the granule.
TEST(GranuleCase, ASavedGranuleReloadsWithTheToleranceItsFileRecords) {
  const fs::path dir = work("tolerance");
  const CaseConfig a = parse_case(case_text(granule_source("[0, 0, 0]", ", seed = 11, save = \"g.csv\"")),
                                  (dir / "a.toml").string(), {});
  const BuiltCase ba = build_case(a);
  const io::GranuleFile f = io::read_granule(dir / "g.csv");
  const generate::Granule& g = ba.granules.built.at(0);
  ASSERT_EQ(f.max_overlap, g.max_overlap);  // recorded exactly (shortest round-trip text)
  ASSERT_GT(f.max_overlap, 1e-6);           // else the test would not need the rule
  const CaseConfig b = parse_case(case_text("file = \"g.csv\"", "", false), (dir / "b.toml").string(), {});
  EXPECT_EQ(overlap_tolerance_of(b.sources[0]), 1.5 * f.max_overlap);
  EXPECT_EQ(build_case(b).sim->particles().n_owned(), static_cast<std::size_t>(N));
  // given: as given, also for a granule file, and a value below the overlaps is refused
  const CaseConfig tight =
      parse_case(case_text("file = \"g.csv\"\noverlap_tolerance = 1e-6", "", false), (dir / "t.toml").string(), {});
  EXPECT_EQ(overlap_tolerance_of(tight.sources[0]), 1e-6);
  EXPECT_THROW(build_case(tight), InputError);
  // a granule file without the max_overlap line (written before it was recorded): 0.01
  std::string text = read(dir / "g.csv");
  const auto at = text.find("# max_overlap = ");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) + 1 - at);
  std::ofstream(dir / "old.csv") << text;
  const CaseConfig old = parse_case(case_text("file = \"old.csv\"", "", false), (dir / "o.toml").string(), {});
  EXPECT_EQ(overlap_tolerance_of(old.sources[0]), 0.01);
  EXPECT_EQ(build_case(old).sim->particles().n_owned(), static_cast<std::size_t>(N));
  // a plain particle CSV: the key's default
  std::ofstream(dir / "plain.csv") << "id,radius,material,x,y,z\n0,1e-4,glass,0,0,0\n";
  const CaseConfig plain = parse_case(case_text("file = \"plain.csv\"", "", false), (dir / "p.toml").string(), {});
  EXPECT_EQ(overlap_tolerance_of(plain.sources[0]), 1e-6);
}

TEST(GranuleCase, AnUnreachablePorosityIsAnErrorAtItsKey) {
  const fs::path dir = work("dense");
  // 300 equal primaries jam near porosity 0.43 in the sphere even without friction: 0.25 is unreachable
  const std::string t = case_text(
      "material = \"glass\"\n[particles.granule]\ndiameter = 2e-3\nprimaries = 300\nporosity = 0.25", "", false);
  const CaseConfig c = parse_case(t, (dir / "dense.toml").string(), {});
  try {
    build_case(c);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    // the line of `porosity = 0.25` in the case text, and its column
    int line = 1;
    for (std::size_t k = 0; k < t.find("porosity = 0.25"); ++k) line += t[k] == '\n';
    EXPECT_NE(m.find(fmt::format("dense.toml:{}:12:", line)), std::string::npos) << m;
    EXPECT_NE(m.find("particles[1].granule.porosity = 0.25"), std::string::npos) << m;
  }
}

TEST(GranuleCase, CheckDoesNotBuildTheGranule) {
  const fs::path dir = work("check");
  const CaseConfig c =
      parse_case(case_text(granule_source("[0, 0, 0]", ", save = \"g.csv\"")), (dir / "c.toml").string(), {});
  BuildOptions o;
  o.granules = false;
  const BuiltCase b = build_case(c, o);
  EXPECT_EQ(b.sim->particles().n_owned(), 0u);
  EXPECT_EQ(b.planned_particles, N);
  EXPECT_FALSE(fs::exists(dir / "g.csv"));
  // the estimated smallest radius is the built one: equal primaries, D ((1 - phi) / N)^(1/3) / 2
  const BuiltCase built = build_case(c);
  EXPECT_NEAR(b.dt_rayleigh / built.dt_rayleigh, 1, 1e-12);
}

}  // namespace
}  // namespace granum::app
