// The crushing test (docs/crush.md): a granule compressed between two rigid plates at constant
// speed until it breaks. CrushSpec/CrushModule are the parsed [crush] section, CrushLab the
// running test (its measurements, the stop criterion, crush.csv, the summary, its state).
//
// Stages it generates after the case's own (docs/crush.md, "Protocol"):
//   approach  at its start the plates are put at a small gap from the granule (mode top: the
//             bottom plate touches it, the top plate approach_gap above it; symmetric: each plate
//             approach_gap / 2 from it), then moved at the loading speed until the plate gap equals
//             the granule's extent along the axis (s = 0, the geometric first touch);
//   compress  at the loading speed until the stop criterion: F has fallen by stop_drop below its
//             peak and the plates have moved stop_margin past the peak, or s = max_displacement.
// Plate work is integrated over every step of both stages (trapezoid per step).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "granum/protocol/lab_test.hpp"

namespace granum::protocol {

struct CrushSpec {
  std::string top, bottom;                   // wall names
  int top_wall = -1, bottom_wall = -1;       // indices into CaseConfig::walls
  std::string top_where, bottom_where;       // FILE:LINE:COLUMN of the two keys' values
  Vec3 axis{0, 0, 1};                        // the bottom plate's unit normal: the loading axis, up
  real_t speed = 0.01;                       // relative plate speed [m/s]
  bool symmetric = false;                    // mode: false = top only
  real_t stop_drop = 0.5, stop_margin = -1;  // [-], [m]; -1: 0.02 x the diameter
  real_t max_displacement = 0;               // [m]; 0: 0.5 x the diameter
  real_t diameter = 0;                       // [m]; 0: the grains' extent along the axis at the start
  real_t breakage_drop = 0.2, breakage_min = 0.1, hertz_fit_to = 0.3, hertz_fit_from = 0.05;  // [-]
  real_t approach_gap = 0;                                               // [m]; 0: 0.05 x the mean grain diameter
  real_t start_tolerance = 0;                                            // [m]; 0: 0.01 x the mean grain diameter
  real_t inertial_limit = 1e-3, balance_limit = 0.05, check_from = 0.1;  // [-]
  std::string where;
};

const app::KeyTable& crush_keys();
std::shared_ptr<LabTestSpec> parse_crush(const app::TableReader& r, const app::CaseConfig& c);

class CrushModule final : public LabTestSpec {
 public:
  explicit CrushModule(CrushSpec e) : e_(std::move(e)) {}
  std::string section() const override { return "crush"; }
  void complete(app::CaseConfig& c, const app::TableReader& r) override;
  void config_json(app::JsonWriter& j) const override;
  std::string check_text() const override;
  StepEstimate estimate_steps(const app::CaseConfig& c, const app::BuiltCase& b,
                              const app::StageSpec& s) const override;
  std::string where() const override { return e_.where; }
  std::unique_ptr<LabTest> start(const app::BuiltCase& b) const override;
  const CrushSpec& spec() const { return e_; }

 private:
  CrushSpec e_;
};

// One row of the force-displacement record (crush.csv), at the series cadence.
struct CrushRow {
  double time = 0, s = 0, f_top = 0, f_bottom = 0, f = 0;  // [s], [m], [N], [N], [N]
  double work = 0, e_contact = 0, e_bond = 0, e_kin = 0;   // [J]
  double inertial = 0, balance = 0;                        // [-]
  std::int64_t broken_tension = 0, broken_shear = 0;
  std::uint32_t stage = 0;
};

struct CrushRecord {
  bool started = false;         // the approach has begun
  bool compressing = false;     // the compress stage has begun
  double t0 = 0;                // [s]
  double h_ref = 0;             // plate gap at s = 0: the granule's extent along the axis [m]
  double d = 0, d_mean = 0;     // granule diameter, mean grain diameter [m]
  double max_s = 0;             // max_displacement in use [m]
  double margin = 0;            // stop_margin in use [m]
  double mass = 0, volume = 0;  // grains [kg], [m^3]
  std::int64_t grains = 0, bonds0 = 0;
  double e_ref = 0;  // E_contact + E_bond + E_kin at the start [J]
  // plate work, integrated per step
  double work = 0;
  Vec3 f_top_prev{}, f_bot_prev{}, x_top_prev{}, x_bot_prev{};  // wall force [N], displacement [m]
  std::int64_t last_step = -1;
  // stop criterion, per step
  double peak_f = 0, peak_s = 0;
  bool stopped_by_drop = false, reached_max = false;
  std::vector<CrushRow> curve;
};

class CrushLab final : public LabTest {
 public:
  CrushLab(const CrushSpec& e, int top, int bottom) : e_(e), top_(top), bottom_(bottom) {}
  std::string series_header() const override;
  void begin_stage(LabContext& x) override;
  std::string series_columns(LabContext& x) override;
  bool stage_done(LabContext& x, const app::StageSpec& s) override;
  std::string stage_progress(LabContext& x, const app::StageSpec& s) override;
  void finish(LabContext& x) override;
  void summary_json(app::JsonWriter& j, LabContext& x) const override;
  std::string summary_text(LabContext& x) const override;
  std::string missed() const override;
  std::vector<std::uint8_t> encode() const override;
  void decode(const std::vector<std::uint8_t>& b) override;
  const CrushRecord& record() const { return r_; }

 private:
  void start_approach(LabContext& x);
  void integrate(const sim::Simulation& sim);  // plate work up to the current step
  double gap_of_plates(const sim::Simulation& sim) const;
  CrushRow measure_row(LabContext& x);

  const CrushSpec& e_;
  int top_, bottom_;  // sim wall indices
  CrushRecord r_;
};

}  // namespace granum::protocol
