// The calibration file's errors, the curves, the features and the objective on constructed curves
// whose answers are known in closed form (docs/calibration.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "granum/calibrate/calibration_file.hpp"
#include "granum/calibrate/measured_curve.hpp"
#include "granum/calibrate/objective.hpp"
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
  EXPECT_NE(e.find("parameter[0].max"), std::string::npos) << e;
  EXPECT_NE(e.find("inverted"), std::string::npos) << e;
}

TEST(CalibrationFile, NonPositiveLogBounds) {
  const std::string e =
      error_of(cal_text("[[parameter]]\nkey = \"material.grain.friction\"\nmin = 0\nmax = 1\nscale = \"log\"\n"));
  EXPECT_NE(e.find("parameter[0].min"), std::string::npos) << e;
  EXPECT_NE(e.find("positive bounds"), std::string::npos) << e;
}

TEST(CalibrationFile, UnknownKeyInTheFileAndBadScale) {
  std::string e = error_of(cal_text(good_param, "[optimiser]\nglobal_pionts = 3\n"));
  EXPECT_NE(e.find("optimiser.global_pionts"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean"), std::string::npos) << e;
  e = error_of(cal_text("[[parameter]]\nkey = \"material.grain.friction\"\nmin = 0\nmax = 1\nscale = \"lin\"\n"));
  EXPECT_NE(e.find("parameter[0].scale"), std::string::npos) << e;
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
