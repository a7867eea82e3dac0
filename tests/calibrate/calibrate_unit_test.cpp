// The calibration file's errors, the curves, the features and the objective on constructed curves
// whose answers are known in closed form (docs/calibration.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "granum/calibrate/calibration_file.hpp"
#include "granum/calibrate/journal.hpp"
#include "granum/calibrate/json_path.hpp"
#include "granum/calibrate/measured_curve.hpp"
#include "granum/calibrate/objective.hpp"
#include "granum/calibrate/optimiser.hpp"
#include "granum/core/error.hpp"

namespace fs = std::filesystem;
using namespace granum::calibrate;

namespace {

fs::path work() {
  static const fs::path d = fs::temp_directory_path() / ("granum_calibrate_unit_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string put(const std::string& name, const std::string& text) {
  const fs::path p = work() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A valid calibration file around the Hertz sphere case, with `extra` appended.
std::string cal_text(const std::string& params, const std::string& extra = "") {
  return "case = \"" GRANUM_CALIBRATE_TEST_DIR
         "/cases/hertz_sphere.toml\"\n"
         "[simulated]\nfile = \"crush.csv\"\nx = \"s [m]\"\ny = \"F [N]\"\n"
         "[[feature]]\nkind = \"peak\"\ntarget = 3.0\n" +
         params + extra;
}

const std::string good_param =
    "[[parameter]]\nkey = \"material.grain.youngs_modulus\"\nmin = 1e7\nmax = 1e9\nscale = \"log\"\n";

std::string error_of(const std::string& text) {
  const std::string path = put("cal.toml", text);
  try {
    parse_calibration(text, path);
  } catch (const granum::InputError& e) {
    return e.what();
  }
  return "";
}

std::string curve_error(const std::string& csv) {
  const std::string path = put("curve.csv", csv);
  try {
    read_curve(path, "s [m]", "F [N]", true);
  } catch (const granum::InputError& e) {
    return e.what();
  }
  return "";
}

Curve line(double a, double b, int n = 11, double x0 = 0, double x1 = 1) {
  Curve c;
  for (int k = 0; k < n; ++k) {
    const double x = x0 + (x1 - x0) * k / (n - 1);
    c.x.push_back(x);
    c.y.push_back(a * x + b);
  }
  return c;
}

}  // namespace

TEST(CalibrationFile, ReadsAValidFile) {
  const CalibrationConfig c = parse_calibration(cal_text(good_param), put("cal.toml", cal_text(good_param)));
  ASSERT_EQ(c.parameters.size(), 1u);
  EXPECT_TRUE(c.parameters[0].log);
  EXPECT_EQ(c.accept_exit, (std::vector<int>{0, 5}));
  // log scale: u = 0.5 is the geometric mean of the bounds, and unit_of inverts value
  EXPECT_NEAR(c.parameters[0].value(0.5), 1e8, 1e-6);
  EXPECT_NEAR(c.parameters[0].unit_of(c.parameters[0].value(0.3)), 0.3, 1e-14);
}

TEST(CalibrationFile, InvertedBounds) {
  const std::string e = error_of(cal_text("[[parameter]]\nkey = \"material.grain.friction\"\nmin = 0.5\nmax = 0.1\n"));
  EXPECT_NE(e.find("cal.toml:12:7"), std::string::npos) << e;
  EXPECT_NE(e.find("parameter[1].max"), std::string::npos) << e;
  EXPECT_NE(e.find("inverted"), std::string::npos) << e;
}

TEST(CalibrationFile, NonPositiveLogBounds) {
  const std::string e =
      error_of(cal_text("[[parameter]]\nkey = \"material.grain.friction\"\nmin = 0\nmax = 1\nscale = \"log\"\n"));
  EXPECT_NE(e.find("parameter[1].min"), std::string::npos) << e;
  EXPECT_NE(e.find("positive bounds"), std::string::npos) << e;
}

TEST(CalibrationFile, UnknownKeyInTheFileAndBadScale) {
  std::string e = error_of(cal_text(good_param, "[optimiser]\nglobal_pionts = 3\n"));
  EXPECT_NE(e.find("optimiser.global_pionts"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean"), std::string::npos) << e;
  e = error_of(cal_text("[[parameter]]\nkey = \"material.grain.friction\"\nmin = 0\nmax = 1\nscale = \"lin\"\n"));
  EXPECT_NE(e.find("parameter[1].scale"), std::string::npos) << e;
}

TEST(CalibrationFile, MissingCaseAndNothingToFit) {
  std::string e = error_of("case = \"nope.toml\"\n[simulated]\nfile = \"a\"\nx = \"b\"\ny = \"c\"\n" + good_param);
  EXPECT_NE(e.find("cal.toml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("no such case file"), std::string::npos) << e;
  e = error_of("case = \"" GRANUM_CALIBRATE_TEST_DIR
               "/cases/hertz_sphere.toml\"\n[simulated]\nfile = \"a\"\nx = "
               "\"b\"\ny = \"c\"\n" +
               good_param);
  EXPECT_NE(e.find("expected something to fit"), std::string::npos) << e;
}

TEST(MeasuredCurve, NonMonotoneAbscissa) {
  const std::string e = curve_error("s [m],F [N]\n0,0\n2e-5,1\n1e-5,2\n");
  EXPECT_NE(e.find("curve.csv:4: s [m] = 1e-5 is below"), std::string::npos) << e;
  EXPECT_NE(e.find("increases"), std::string::npos) << e;
  EXPECT_NE(curve_error("s [m],F [N]\n0,0\n0,1\n").find("equal to"), std::string::npos);
}

TEST(MeasuredCurve, NaNAndTextAndMissingColumn) {
  std::string e = curve_error("# a comment\ns [m],F [N]\n0,0\n1e-5,nan\n");
  EXPECT_NE(e.find("curve.csv:4: F [N] = nan is not finite"), std::string::npos) << e;
  e = curve_error("s [m],F [N]\n0,0\n1e-5,abc\n");
  EXPECT_NE(e.find("curve.csv:3: F [N] = \"abc\" is not a number"), std::string::npos) << e;
  e = curve_error("s [mm],F [N]\n0,0\n");
  EXPECT_NE(e.find("curve.csv:1: no column \"s [m]\""), std::string::npos) << e;
  EXPECT_NE(e.find("\"s [mm]\""), std::string::npos) << e;
}

TEST(MeasuredCurve, MeanAndBandOfRepeats) {
  // repeats y = x and y = x + 0.2 (the second over a wider range): mean x + 0.1, band [x, x + 0.2]
  const Curve m = mean_and_band({line(1, 0), line(1, 0.2, 21, -0.5, 1.5)}, {"a", "b"});
  ASSERT_EQ(m.x.size(), 11u);
  EXPECT_TRUE(m.has_band());
  for (std::size_t k = 0; k < m.x.size(); ++k) {
    EXPECT_NEAR(m.y[k], m.x[k] + 0.1, 1e-12);
    EXPECT_NEAR(m.lo[k], m.x[k], 1e-12);
    EXPECT_NEAR(m.hi[k], m.x[k] + 0.2, 1e-12);
  }
}

TEST(MeasuredCurve, FeaturesOfKnownCurves) {
  Curve para;  // y = 1 - (x - 0.3)^2 on [0, 1]: peak 1 at x = 0.3
  for (int k = 0; k <= 100; ++k) {
    const double x = k / 100.0;
    para.x.push_back(x);
    para.y.push_back(1 - (x - 0.3) * (x - 0.3));
  }
  Feature f;
  f.kind = FeatureKind::peak;
  EXPECT_DOUBLE_EQ(*curve_feature(para, f), 1.0);
  f.kind = FeatureKind::x_at_peak;
  EXPECT_NEAR(*curve_feature(para, f), 0.3, 1e-12);
  f.kind = FeatureKind::slope;  // least squares of a straight line: its slope, exactly
  f.range_lo = 0.2;
  f.range_hi = 0.6;
  EXPECT_NEAR(*curve_feature(line(3, 1), f), 3.0, 1e-12);
  f.kind = FeatureKind::y_at_x;
  f.at = 0.25;  // between two rows: linear interpolation of 3x + 1
  EXPECT_NEAR(*curve_feature(line(3, 1), f), 1.75, 1e-12);
  f.at = 1.5;
  EXPECT_FALSE(curve_feature(line(3, 1), f));
  f.kind = FeatureKind::x_at_y;  // first crossing of y = 0.91 on the rising branch: x = 0
  f.at = 0.91;
  EXPECT_NEAR(*curve_feature(para, f), 0.0, 1e-12);
  f.at = 0.99;  // (x - 0.3)^2 = 0.01 -> x = 0.2, a row
  EXPECT_NEAR(*curve_feature(para, f), 0.2, 1e-12);
  f.at = 2;
  EXPECT_FALSE(curve_feature(para, f));
}

TEST(Objective, KnownAnswers) {
  // measured y = x on [0, 1]; simulated y = x + 0.1: nrms = 0.1 / (1 - 0) = 0.1; a peak feature
  // with target 1 gets e = (1.1 - 1) / 1 = 0.1; J = 2 nrms^2 + 3 e^2 = 0.05 with weights 2 and 3
  CalibrationConfig c;
  c.has_measured = true;
  c.curve_weight = 2;
  Feature f;
  f.kind = FeatureKind::peak;
  f.weight = 3;
  c.features.push_back(f);
  Target t;
  t.measured = line(1, 0);
  t.range_lo = 0;
  t.range_hi = 1;
  t.y_scale = 1;
  t.features = {1.0};
  Terms r = evaluate_objective(c, t, line(1, 0.1, 7), {});
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.nrms, 0.1, 1e-12);
  EXPECT_NEAR(r.errors[0], 0.1, 1e-12);
  EXPECT_NEAR(r.objective, 2 * 0.01 + 3 * 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(r.coverage, 1.0);
  EXPECT_FALSE(r.within_band);  // no band without repeats
  // the measured curve itself: J = 0
  r = evaluate_objective(c, t, line(1, 0), {});
  EXPECT_NEAR(r.objective, 0, 1e-15);
  // a simulated curve over [0, 0.4] only: the compared range is cut to it (RMS of a constant
  // offset is still the offset), and with min_coverage 0.5 it is failed
  c.features.clear();
  t.features.clear();
  r = evaluate_objective(c, t, line(1, 0.2, 5, 0, 0.4), {});
  EXPECT_FALSE(r.ok);
  EXPECT_DOUBLE_EQ(r.objective, c.optimiser.failed_objective);
  c.min_coverage = 0.3;
  r = evaluate_objective(c, t, line(1, 0.2, 5, 0, 0.4), {});
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.nrms, 0.2, 1e-12);
  EXPECT_NEAR(r.coverage, 0.4, 1e-12);
  // within the band of repeats y = x - 0.05 ... x + 0.05
  t.measured = mean_and_band({line(1, -0.05), line(1, 0.05)}, {"a", "b"});
  EXPECT_TRUE(evaluate_objective(c, t, line(1, 0.04), {}).within_band);
  EXPECT_FALSE(evaluate_objective(c, t, line(1, 0.06), {}).within_band);
}

TEST(Journal, RecordsReadBackBitForBit) {
  Record r;
  r.index = 12;
  r.stage = "local";
  r.u = {0.1, 1.0 / 3.0, std::nextafter(0.5, 1.0)};
  r.exit_code = 5;
  r.terms.ok = true;
  r.terms.objective = 1e-7 / 3;
  r.terms.nrms = 0.123456789012345678;
  r.terms.coverage = 1;
  r.terms.within_band = true;
  r.terms.features = {3.14159, NAN};
  r.terms.errors = {-0.25, NAN};
  r.terms.failure = "a reason, with spaces";
  r.wall_seconds = 1.5;
  const auto q = parse_record(format_record(r));
  ASSERT_TRUE(q);
  EXPECT_EQ(q->index, 12);
  EXPECT_EQ(q->stage, "local");
  ASSERT_EQ(q->u.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(q->u[k], r.u[k]);  // exact: %a
  EXPECT_EQ(q->terms.objective, r.terms.objective);
  EXPECT_EQ(q->terms.nrms, r.terms.nrms);
  EXPECT_TRUE(q->terms.ok && q->terms.within_band);
  EXPECT_EQ(q->terms.features[0], 3.14159);
  EXPECT_TRUE(std::isnan(q->terms.features[1]));
  EXPECT_EQ(q->terms.failure, "a reason, with spaces");
  EXPECT_FALSE(parse_record("garbage"));
  EXPECT_FALSE(parse_record("0003 stage=global exit=5"));  // cut short
}

TEST(Journal, ReplayTornLineAndOtherInputs) {
  const std::string path = (work() / "journal.txt").string();
  fs::remove(path);
  Record a;
  a.stage = "global";
  a.u = {0.25, 0.75};
  a.terms.ok = true;
  a.terms.objective = 0.5;
  {
    Journal j(path, "h1", false);
    for (int k = 0; k < 3; ++k) {
      a.index = k;
      a.u[0] = 0.25 + k;
      j.append(a);
    }
  }
  // a kill inside a write: half a line at the end
  std::ofstream(path, std::ios::app) << "0003 stage=glo";
  // without --resume: refused
  EXPECT_THROW(Journal(path, "h1", false), granum::InputError);
  // another input: refused, naming both hashes
  try {
    Journal j(path, "h2", true);
    ADD_FAILURE() << "other inputs accepted";
  } catch (const granum::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("written for other inputs"), std::string::npos) << e.what();
  }
  {
    Journal j(path, "h1", true);
    EXPECT_EQ(j.replayed(), 3u);
    const auto r = j.find(1, {1.25, 0.75});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->terms.objective, 0.5);
    EXPECT_FALSE(j.find(3, {3.25, 0.75}));  // the torn line is not an evaluation
    // the same index at another point: not this calibration's journal
    EXPECT_THROW(j.find(1, {1.25, std::nextafter(0.75, 1.0)}), granum::InputError);
    a.index = 3;
    a.u[0] = 3.25;
    j.append(a);
  }
  // the torn line was dropped before appending: every line reads back
  Journal j(path, "h1", true);
  EXPECT_EQ(j.replayed(), 4u);
  EXPECT_TRUE(j.find(3, {3.25, 0.75}));
}

TEST(JsonPath, NumbersByDottedPath) {
  const std::string t =
      R"({"status": "completed", "crush": {"hertz_fit": {"ok": true, "e_eff": 2.1e8}, "f_b": null},
          "steps": [{"e": 1}, {"e": 2.5, "s": "x"}], "n": -3})";
  EXPECT_EQ(json_number(t, "crush.hertz_fit.e_eff"), 2.1e8);
  EXPECT_EQ(json_number(t, "steps[1].e"), 2.5);
  EXPECT_EQ(json_number(t, "n"), -3);
  EXPECT_FALSE(json_number(t, "crush.f_b"));           // null
  EXPECT_FALSE(json_number(t, "status"));              // a string
  EXPECT_FALSE(json_number(t, "steps[2].e"));          // no such element
  EXPECT_FALSE(json_number(t, "crush.hertz"));         // no such key
  EXPECT_FALSE(json_number("{\"a\": [1, 2", "a[0]"));  // truncated JSON
}

TEST(Optimiser, HaltonPointsAreSeededAndSpread) {
  // the same seed gives the same points; another seed another shift; every point in [0, 1)
  EXPECT_EQ(halton_point(5, 3, 1), halton_point(5, 3, 1));
  EXPECT_NE(halton_point(5, 3, 1), halton_point(5, 3, 2));
  // a shifted low-discrepancy set: 64 points in 1D put exactly 16 in each quarter of [0, 1)
  // (the base-2 radical inverse of 1..64 fills the 64 cells of width 1/64 once; a shift rotates them)
  int q[4] = {0, 0, 0, 0};
  for (int k = 0; k < 64; ++k) {
    const double u = halton_point(static_cast<std::uint64_t>(k), 1, 7)[0];
    ASSERT_TRUE(u >= 0 && u < 1);
    ++q[static_cast<int>(u * 4)];
  }
  for (int k = 0; k < 4; ++k) EXPECT_EQ(q[k], 16);
}

TEST(Optimiser, LocalSearchFindsAQuadraticsMinimum) {
  // J = (u0 - 0.3)^2 + 10 (u1 - 0.7)^2 from (0.5, 0.5): BOBYQA within 1e-3 of (0.3, 0.7)
  int calls = 0;
  const UnitObjective f = [&](const std::vector<double>& u) -> std::optional<double> {
    ++calls;
    return (u[0] - 0.3) * (u[0] - 0.3) + 10 * (u[1] - 0.7) * (u[1] - 0.7);
  };
  const LocalResult r = local_search("bobyqa", {0.5, 0.5}, 0.44, 60, 1e-6, 0.1, f);
  EXPECT_NEAR(r.u[0], 0.3, 1e-3);
  EXPECT_NEAR(r.u[1], 0.7, 1e-3);
  EXPECT_LE(calls, 60);
  // one parameter: Nelder-Mead; the budget is kept
  calls = 0;
  const UnitObjective g = [&](const std::vector<double>& u) -> std::optional<double> {
    ++calls;
    return (u[0] - 0.9) * (u[0] - 0.9);
  };
  const LocalResult s = local_search("bobyqa", {0.2}, 0.49, 15, 1e-8, 0.1, g);
  EXPECT_LE(calls, 15);
  EXPECT_LT(s.objective, 0.49);
}
