// [oedometer]: the cell, the load programme and what is measured (docs/oedometer.md).
//
// Two ways to run it:
//  - a programme (seating_pressure given): the module generates the stages after the case's own
//    (fill, level): seat at seating_pressure, then one servo stage per load step up to
//    target_pressure, then the unload (and reload) steps, each held until it has settled (the
//    plate's strain rate below settlement_rate and the pressure within pressure_tolerance of the
//    step, over settle_window). u = 0 and e0 are those of the seated state.
//  - explicit stages: the case's [[stage]] blocks move the plate; `start` names the stage whose
//    start is the reference, and load_steps are only the points of E_oed per step.
#pragma once
#include <string>
#include <vector>

#include "granum/app/key_table.hpp"
#include "granum/core/types.hpp"

namespace granum::protocol {

// What a stage of the programme is ("" for an explicit stage).
enum class Branch { seat, load, unload, reload, hold, other };
std::string to_string(Branch b);

struct ProgrammeStep {
  std::string stage;  // the generated stage's name
  Branch branch = Branch::load;
  real_t pressure = 0;  // the step's target p_top [Pa]
};

struct OedometerSpec {
  std::string top, bottom, side;                        // wall names (side: a cylinder; optional)
  int top_wall = -1, bottom_wall = -1, side_wall = -1;  // indices into CaseConfig::walls
  real_t radius = 0;                                    // cell radius R [m]
  real_t height = 0;                                    // nominal H [m]; 0: the plate gap at the start
  std::string start;                                    // stage whose start is the reference (u = 0, e0)
  real_t target_pressure = 0;                           // [Pa]; 0: none
  std::vector<real_t> load_steps;                       // [Pa]
  std::vector<real_t> unload_steps;                     // [Pa], decreasing (programme)
  bool reload = false;                                  // programme: reload through the unload steps to the target
  real_t drop_threshold = 0.02, inertial_limit = 1e-3, balance_limit = 0.05, min_pressure = 0;
  int tangent_window = 5;
  // programme
  real_t seating_pressure = 0;           // [Pa]; 0: explicit stages
  real_t first_load = 12.5e3;            // [Pa]: the load steps double from here to the target
  real_t settlement_rate = 0.05;         // [1/s]
  real_t settle_window = 1e-3;           // [s]
  real_t pressure_tolerance = 0.02;      // [-]
  real_t max_step_time = 0.1;            // [s]
  real_t seat_gap = 0;                   // [m]; 0: 0.05 of the mean grain diameter
  real_t max_speed = 0;                  // [m/s]; 0: from inertial_limit per step
  real_t servo_alpha = 0.5;              // [-]
  real_t speed_ramp_time = 1e-4;         // [s]
  real_t seat_speed_factor = 1;          // [-]: the seat's speed limit against the quasi-static one
  real_t seat_ramp_time = 0;             // [s]: > 0: the seat's target pressure ramps up over this time
  std::int64_t check_every = 50;         // [steps]
  std::vector<ProgrammeStep> programme;  // generated: seat, loads, unloads, reloads
  std::string where;

  bool is_programme() const { return seating_pressure > 0; }
  real_t area() const { return pi * radius * radius; }
};

const app::KeyTable& oedometer_keys();

}  // namespace granum::protocol
