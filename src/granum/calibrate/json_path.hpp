// A number in a JSON text by a dotted path ("crush.hertz_fit.e_eff", "oedometer.steps[2].e_oed"),
// for the calibration's json features: run.json is read, never trusted to hold the path.
#pragma once
#include <optional>
#include <string>

namespace granum::calibrate {

// nullopt when the text is not JSON, the path is absent or the value is not a number.
std::optional<double> json_number(const std::string& text, const std::string& path);

}  // namespace granum::calibrate
