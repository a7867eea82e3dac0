// Post-processing of an oedometer curve (physics.md 5; second seed, Eq. 3).
//
//   E_oed per load step k:  (sigma_k - sigma_{k-1}) (1 + e0) / -(e_k - e_{k-1})
//                           = d sigma_z / d eps_z  between the ends of the step
//   tangent E_oed(sigma):   central difference of sigma_z against eps_z on the recorded curve,
//                           after smoothing over a window of w samples
//   pressure drops:         falls of the loading pressure of more than `threshold` (relative to
//                           the running maximum) while the plate keeps moving in, which the paper
//                           explains by grain rearrangement; each drop is reported with its time,
//                           size [Pa] and the pressure before it.
#pragma once
#include <vector>

#include "granum/core/types.hpp"

namespace granum::measure {

struct CurvePoint {
  real_t time = 0, strain = 0, pressure = 0, void_ratio = 0;  // [s], [-], [Pa], [-]
};

struct LoadStep {
  real_t p_from = 0, p_to = 0;  // [Pa]
  real_t e_from = 0, e_to = 0;  // [-]
  real_t e_oed = 0;             // [Pa]
};

struct PressureDrop {
  real_t time = 0, p_before = 0, size = 0;  // [s], [Pa], [Pa]
};

// Steps between consecutive target pressures (e.g. 100, 200, 300, 400 kPa): the first point at
// or above each target closes a step. e0 is the initial void ratio.
std::vector<LoadStep> load_steps(const std::vector<CurvePoint>& c, const std::vector<real_t>& targets, real_t e0);

// Tangent modulus at each point (0 where undefined) [Pa].
std::vector<real_t> tangent_modulus(const std::vector<CurvePoint>& c, int window);

std::vector<PressureDrop> pressure_drops(const std::vector<CurvePoint>& c, real_t threshold);

}  // namespace granum::measure
