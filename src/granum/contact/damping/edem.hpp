// Damping sub-model `edem`: the closed form used by EDEM and LIGGGHTS for Hertz-Mindlin
// (second seed, Eq. 9; LIGGGHTS normal_model_hertz; physics.md 2.2).
//
//   F_n,d = 2 sqrt(5/6) beta sqrt(S_n m*) v_n,   F_t,d = 2 sqrt(5/6) beta sqrt(S_t m*) v_t
//   beta  = ln e / sqrt(ln^2 e + pi^2)  (< 0, so the force opposes the relative motion)
// i.e. gamma = 2 sqrt(5/6) |beta|. The measured restitution of a Hertz contact is then close to,
// but not equal to, e (tests/verify/restitution_test.cpp prints the gap); it does not depend on the
// impact speed. Choose it to match EDEM or LIGGGHTS runs; choose `tsuji` to hit e exactly.
#pragma once
#include <cmath>

#include "granum/contact/damping/viscous.hpp"

namespace granum::contact {

inline real_t edem_gamma(real_t e) { return 2.0 * std::sqrt(5.0 / 6.0) * damping_ratio_from_restitution(e); }

}  // namespace granum::contact
