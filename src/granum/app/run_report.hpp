// run.json and the series.csv header: what a run was (the resolved case, every default filled
// in), what was derived from it (N, total mass, Rayleigh step, dt/dt_R), how long it took and how
// it ended. docs/cli.md describes the fields.
#pragma once
#include <functional>
#include <string>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/runner_state.hpp"

namespace granum::app {

struct RunTimings {
  double wall_seconds = 0;          // all segments [s]
  double segment_wall_seconds = 0;  // this process [s]
  std::int64_t segment_steps = 0;
};

// The last line of a run: where this process's wall-clock time went, phase by phase of the step
// (sim/phase_times.hpp), and the rest (outputs, the protocol, end checks: outside the engine), with
// the grain-steps per second of the segment.
std::string phase_line(const sim::Simulation& sim, const RunTimings& t);

// `time [s],step [-],kinetic_energy [J],...,wall.NAME.fx [N],...,wall.NAME.z [m]`
std::string series_header(const sim::Simulation& sim);

std::string run_json(const CaseConfig& c, const BuiltCase& b, const RunnerState& st, const RunTimings& t,
                     const std::string& status, const std::string& message, const std::string& command_line,
                     const std::string& last_checkpoint, const std::function<void(class JsonWriter&)>& lab_results = {},
                     const sim::DecompositionState* decomposition = nullptr);

// The resolved case alone, as a JSON object (also printed by `granum check --json`).
void write_case_json(class JsonWriter& j, const CaseConfig& c);

}  // namespace granum::app
