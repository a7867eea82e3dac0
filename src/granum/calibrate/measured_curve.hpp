// A curve y(x) read from a CSV by its header names (the run folder's crush.csv or oedometer.csv,
// or a measured file), the mean and band of measured repeats, and the scalar features the
// objective compares (docs/calibration.md). The measured and the simulated curves go through
// the same functions, so a feature means the same on both.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "granum/calibrate/calibration_file.hpp"

namespace granum::calibrate {

struct Curve {
  std::vector<double> x, y;
  // the band of the repeats at each x (empty with one repeat): lo = min, hi = max of the repeats
  std::vector<double> lo, hi;
  int repeats = 1;
  bool has_band() const { return !lo.empty(); }
};

// Columns `xcol` and `ycol` of a CSV whose first non-comment line is the header; `#` lines and
// blank lines are skipped. Bad input throws granum::InputError naming FILE:LINE, the column and
// the value: a missing column, a cell that is not a number, NaN or infinity, and an abscissa that
// does not increase (strictly when `strict`, else never decreases).
Curve read_curve(const std::string& file, const std::string& xcol, const std::string& ycol, bool strict,
                 double x_factor = 1, double y_factor = 1);

// The mean of the repeats at the first repeat's abscissae inside the range all repeats cover
// (each repeat linearly interpolated), with the band lo = min, hi = max; one repeat is returned as
// it is, without a band. InputError when the repeats have no common range.
Curve mean_and_band(const std::vector<Curve>& repeats, const std::vector<std::string>& files);

// Linear interpolation of y at x, inside [x.front(), x.back()] (nullopt outside).
std::optional<double> interpolate(const Curve& c, double x);

// A feature of a curve (calibration_file.hpp, FeatureKind; not json); nullopt when the curve
// does not have it (x outside the curve, y never reached, fewer than two points in the slope's
// range).
std::optional<double> curve_feature(const Curve& c, const Feature& f);

}  // namespace granum::calibrate
