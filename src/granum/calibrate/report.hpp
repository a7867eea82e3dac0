// The calibration's report in DIR (docs/calibration.md, "Report"): evaluations.csv (every
// evaluation), measured.csv (the measured mean and band), calibration.json (best parameters,
// errors feature by feature, uncertainty, sensitivity, identifiability) and the PNG plots through
// scripts/granum_calibrate_plot.py.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granum/calibrate/calibration_file.hpp"
#include "granum/calibrate/journal.hpp"
#include "granum/calibrate/objective.hpp"

namespace granum::calibrate {

struct Sensitivity {
  double minus = 0, plus = 0;  // J at u* -+ h e_i
  double s = 0;                // (J+ + J-) / 2 - J*
  bool identifiable = true;
};

struct Summary {
  int best = -1;                         // index of the best evaluation; -1 when none succeeded
  std::vector<Sensitivity> sensitivity;  // per parameter; empty when not run
  std::vector<std::string> local_stops;
  int evaluations_run = 0, evaluations_replayed = 0;
  double wall_seconds = 0;
  std::string status = "completed";
};

void write_evaluations_csv(const std::filesystem::path& file, const CalibrationConfig& c,
                           const std::map<int, Record>& all);
void write_measured_csv(const std::filesystem::path& file, const Target& t);
void write_calibration_json(const std::filesystem::path& file, const CalibrationConfig& c, const Target& t,
                            const std::map<int, Record>& all, const Summary& s);
// Runs the plot script; false (with a warning) when python3 or matplotlib is missing.
bool plot_report(const std::filesystem::path& dir);

}  // namespace granum::calibrate
