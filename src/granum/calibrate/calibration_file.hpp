// The calibration file (TOML, docs/calibration.md): the case to run, the measured curve, the
// parameters to vary, the objective's terms and the optimiser's budget. Read through the case
// file's TableReader and key tables, so every error names FILE:LINE:COLUMN, the key, the value
// and what is expected (granum::InputError).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "granum/app/key_table.hpp"

namespace granum::calibrate {

// One case-file value to fit: `key` is a --set key (material.grain.youngs_modulus). The
// optimiser works in unit space u in [0, 1]: value = lo + u (hi - lo) (linear) or
// lo (hi / lo)^u (log).
struct Parameter {
  std::string key;
  double lo = 0, hi = 1;
  bool log = false;
  std::string unit;   // for the report only
  std::string where;  // FILE:LINE:COLUMN of its [[parameter]] table
  double value(double u) const;
  double unit_of(double value) const;  // the inverse of value()
};

enum class FeatureKind { peak, x_at_peak, slope, y_at_x, x_at_y, json };

// A scalar compared with a target: from the simulated curve by the same code as from the
// measured curve (measured_curve.hpp), or a number in the run's run.json by dotted path.
struct Feature {
  std::string name;
  FeatureKind kind = FeatureKind::peak;
  double at = 0;                      // y_at_x: x [x unit]; x_at_y: y [y unit]
  double range_lo = 0, range_hi = 0;  // slope: the x range of the least-squares line
  std::string path;                   // json: crush.hertz_fit.e_eff
  std::optional<double> target;       // else the feature of the measured mean curve
  double weight = 1;
  std::string where;
};

struct CurveColumns {
  std::string file;                   // simulated: the run folder's file (crush.csv)
  std::vector<std::string> files;     // measured: one CSV per repeat
  std::string x, y;                   // header names, units in brackets ("s [m]")
  double x_factor = 1, y_factor = 1;  // measured: multiply into the simulated units
};

struct OptimiserConfig {
  std::uint64_t seed = 1;
  int global_points = 16;
  std::string local = "bobyqa";  // bobyqa | neldermead | none
  int local_starts = 1;
  int local_evaluations = 40;
  int max_evaluations = 200;
  double max_wall_time = 0;  // s; 0: no limit
  double xtol = 1e-4;        // unit space
  double initial_step = 0.1;
  double failed_objective = 1e3;
  double sensitivity_step = 0.05;        // h in unit space
  double identifiable_threshold = 0.01;  // of the largest sensitivity
  double band_tolerance = 0.1;           // J <= J_best (1 + tol) when there is no band
};

struct CalibrationConfig {
  std::string path;               // the calibration file
  std::string text;               // its contents (hashed into the journal)
  std::string case_path;          // resolved against the calibration file's folder
  std::string case_where;         // FILE:LINE:COLUMN of `case`
  std::vector<std::string> sets;  // fixed --set of every evaluation
  std::vector<int> accept_exit{0, 5};
  double timeout = 600;  // s per evaluation
  int workers = 1;
  bool has_measured = false;
  CurveColumns simulated, measured;
  double curve_weight = 1;
  std::optional<double> range_lo, range_hi;  // the compared abscissa range
  double min_coverage = 0.5;
  std::vector<Parameter> parameters;
  std::vector<Feature> features;
  OptimiserConfig optimiser;
  // A case run once before the evaluations (into DIR/prepare), e.g. one that builds and saves the
  // granule every evaluation loads (docs/calibration.md, "Built once"); empty: none.
  std::string prepare;
};

CalibrationConfig load_calibration(const std::string& path);
CalibrationConfig parse_calibration(const std::string& text, const std::string& path);

// The key tables of the calibration file, printed by `granum keys calibration` and carried by
// docs/calibration.md.
std::vector<const app::KeyTable*> calibration_key_tables();

std::string to_string(FeatureKind k);

}  // namespace granum::calibrate
