// `granum check`'s report of a built case (check_command.cpp): grains, materials, the effective
// pair values, the time step, each stage with its step count, warnings and the run-time estimate.
#pragma once
#include <string>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"

namespace granum::app {

// Prints the report on stdout and returns exit_ok; runs trial steps on `b`'s simulation.
int check_case(const CaseConfig& c, BuiltCase& b);
// The same report as text (granum.Case.check()).
std::string check_report(const CaseConfig& c, BuiltCase& b);

}  // namespace granum::app
