// Tangential sub-model `mindlin`: Mindlin no-slip stiffness with history and a Coulomb slider
// (Mindlin 1949; second seed, Eq. 10; physics.md 2.2).
//
//   S_t = 8 G* sqrt(R* delta)  [N/m],  F_t = -S_t xi - c_t v_t,  |F_t| <= mu |F_n|,
//   c_t = gamma sqrt(m* S_t)
// Parameters: G* from the mixing rule, mu [-]. History: xi [m] (tangential/history.hpp).
#pragma once
#include <cmath>

#include "granum/contact/tangential/history.hpp"
#include "granum/state/material.hpp"

namespace granum::contact {

struct MindlinTangential {
  static constexpr const char* name = "mindlin";
  GRANUM_INLINE static real_t stiffness(const NormalResult& nr, const ContactGeometry&, const state::PairParams& p) {
    return 8.0 * p.G_eff * nr.a;  // nr.a = sqrt(R* delta)
  }
};

}  // namespace granum::contact
