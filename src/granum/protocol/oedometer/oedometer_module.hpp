// The oedometer lab test (docs/oedometer.md): OedometerModule is the parsed [oedometer] section,
// OedometerLab the running test (its measurements, the programme's seating and settlement
// criterion, its files, summary and state).
#pragma once
#include <memory>

#include "granum/protocol/lab_test.hpp"
#include "granum/protocol/oedometer/oedometer_spec.hpp"

namespace granum::protocol {

std::shared_ptr<LabTestSpec> parse_oedometer(const app::TableReader& r, const app::CaseConfig& c);

class OedometerModule final : public LabTestSpec {
 public:
  explicit OedometerModule(OedometerSpec e) : e_(std::move(e)) {}
  std::string section() const override { return "oedometer"; }
  real_t area_of(const std::string& wall) const override;
  void complete(app::CaseConfig& c, const app::TableReader& r) override;
  void config_json(app::JsonWriter& j) const override;
  std::string check_text() const override;
  std::vector<std::pair<std::string, real_t>> test_pressures() const override;
  std::string where() const override { return e_.where; }
  std::unique_ptr<LabTest> start(const app::BuiltCase& b) const override;
  const OedometerSpec& spec() const { return e_; }

 private:
  OedometerSpec e_;
};

// One row of the compression curve (oedometer.csv), at the series cadence from the start.
struct CurveRow {
  double time = 0, displacement = 0, strain = 0, p_top = 0, p_bottom = 0, k0 = 0, void_ratio = 0,
         void_ratio_eq2 = 0;  // [s], [m], [-], [Pa], [Pa], [-], [-], [-]
  std::uint32_t stage = 0;
  std::uint8_t branch = 0;  // Branch
};

// The settled end of a programme step (oedometer_steps.csv).
struct StepEnd {
  std::uint32_t step = 0;  // index into OedometerSpec::programme
  CurveRow row;
  bool settled = false;
};

struct OedometerRecord {
  bool started = false;
  double t0 = 0, u0 = 0;                     // [s]; top plate displacement along its normal at the start [m]
  double h0 = 0, h_ref = 0, h_occupied = 0;  // plate gap, nominal H, highest grain top above the bottom [m]
  double grain_volume = 0, grain_mass = 0;   // [m^3], [kg]
  std::int64_t grains = 0;
  double e0_occupied = 0, e0_cylinder = 0;  // [-]
  std::vector<CurveRow> curve;
  double max_inertial = 0, max_balance = 0;
  std::int64_t rows_inertial = 0, rows_balance = 0;
  bool warned_inertial = false, warned_balance = false;
  bool target_reached = false;
  CurveRow target;
  // programme
  std::vector<StepEnd> steps;
  std::vector<double> samples;        // (t, u, p_top) of the current step, every check_every steps
  double step_speed = 0;              // the current step's plate speed limit [m/s]
  double seat_moved = 0;              // how far the plate was lowered before seating [m]
  // Coordination at the seat start; its least mean over consecutive settle_window blocks during
  // seating, and its least sampled value. (At ~10 nm overlaps a slip somewhere sends a pulse
  // through the stiff packing that opens contacts for ~0.1 ms; the block mean follows the contact
  // network, the sample its flicker.)
  double seat_z0 = 0, seat_zmin = 0, seat_zmin_sampled = 0;
  double seat_zsum = 0, seat_zn = 0, seat_zt0 = 0;  // the current block: sum, samples, start [s]
  bool seating = false;
  std::int64_t unsettled = 0;  // steps that ended by max_step_time
  // names of stages that ran but are no longer in the case (a continued run with a changed
  // case): a row's stage index >= the case's stage count refers to gone[index - count]
  std::vector<std::string> gone;
};

class OedometerLab final : public LabTest {
 public:
  OedometerLab(const OedometerSpec& e, int top, int bottom, int side)
      : e_(e), top_(top), bottom_(bottom), side_(side) {}
  std::string series_header() const override;
  void begin_stage(LabContext& x) override;
  void end_stage(LabContext& x, const std::string& reason) override;
  std::string series_columns(LabContext& x) override;
  bool stage_done(LabContext& x, const app::StageSpec& s) override;
  std::string stage_progress(LabContext& x, const app::StageSpec& s) override;
  void finish(LabContext& x) override;
  void summary_json(app::JsonWriter& j, LabContext& x) const override;
  std::string summary_text(LabContext& x) const override;
  std::string missed() const override;
  std::vector<std::uint8_t> encode() const override;
  void decode(const std::vector<std::uint8_t>& b) override;
  void resume(LabContext& x) override;
  void remap_stages(LabContext& x, const std::vector<std::string>& old_names) override;
  const OedometerRecord& record() const { return r_; }
  // The name of a recorded stage index (of the case, or of a stage gone since).
  std::string stage_name(const LabContext& x, std::uint32_t stage) const;

 private:
  int programme_step(const LabContext& x) const;  // index into e_.programme of the current stage, -1 none
  void start_reference(LabContext& x);
  void seat_plate(LabContext& x);
  double step_speed(LabContext& x, int k) const;
  void warn_if_moving(LabContext& x);
  void sample_seat_coordination(const sim::Simulation& sim);
  void set_step_servo(LabContext& x, int k, double speed);
  Branch branch_of(const LabContext& x, std::uint32_t stage) const;
  CurveRow measure_row(LabContext& x, double& inertial, double& balance) const;
  double top_displacement(const sim::Simulation& s) const;

  const OedometerSpec& e_;
  int top_, bottom_, side_;  // sim wall indices
  OedometerRecord r_;
};

}  // namespace granum::protocol
