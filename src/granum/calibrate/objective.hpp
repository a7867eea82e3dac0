// The objective of one evaluation (docs/calibration.md, "Objective"):
//
//   J = w_c nrms^2 + sum_i w_i e_i^2,
//   nrms = sqrt( (1/n) sum_k (y_sim(x_k) - y_meas(x_k))^2 ) / (max y_meas - min y_meas),
//   e_i  = (f_i,sim - f_i,target) / |f_i,target|,
//
// the RMS over the measured mean curve's points x_k inside the common abscissa range (the
// measured range, or [measured] range, cut to the simulated curve's), y_sim linearly
// interpolated. A least-squares sum, smooth for the local stage; nrms itself is reported. An
// evaluation whose curve covers less than min_coverage of the compared range, lacks a feature or
// holds NaN is failed and gets the failed objective.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "granum/calibrate/calibration_file.hpp"
#include "granum/calibrate/measured_curve.hpp"

namespace granum::calibrate {

struct Terms {
  bool ok = false;
  std::string failure;  // why not ok (one line)
  double objective = 0;
  double nrms = 0;               // 0 without a measured curve
  double coverage = 0;           // compared fraction of the range
  bool within_band = false;      // every compared point inside the measured band
  std::vector<double> features;  // simulated values (NaN when missing)
  std::vector<double> errors;    // relative errors e_i
};

struct Target {
  std::optional<Curve> measured;
  double range_lo = 0, range_hi = 0;  // compared range
  double y_scale = 1;                 // max - min of the measured y
  std::vector<double> features;       // target values
};

// The targets: the measured mean curve and band, each feature's target (its `target`, else the
// measured curve's). InputError at the feature when the measured curve does not have it.
Target make_target(const CalibrationConfig& c);

// J of a simulated curve; `json_values` are the json features' values in feature order (NaN for
// the others and for a missing path).
Terms evaluate_objective(const CalibrationConfig& c, const Target& t, const std::optional<Curve>& sim,
                         const std::vector<double>& json_values);

}  // namespace granum::calibrate
