// Tangential sub-model `linear`: linear spring with history and a Coulomb slider (PFC linear
// model; first seed, Eq. 4; physics.md 2.1).
//
//   F_t = -k_t xi - c_t v_t,  |F_t| <= mu |F_n|,  c_t = gamma sqrt(m* k_t)
// Parameters: k_t [N/m] from the pair, or k_n / kappa; mu [-]. History: xi [m] (tangential.hpp).
#pragma once
#include "granum/contact/tangential/history.hpp"
#include "granum/state/material.hpp"

namespace granum::contact {

struct LinearTangential {
  static constexpr const char* name = "linear";
  GRANUM_INLINE static real_t stiffness(const NormalResult& nr, const ContactGeometry&, const state::PairParams& p) {
    return p.k_t > 0 ? p.k_t : nr.s_n / p.kappa;
  }
};

}  // namespace granum::contact
