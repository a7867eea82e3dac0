// Rolling sub-model `none`: no rolling resistance; a rolling sphere keeps rolling.
#pragma once
#include "granum/contact/geometry.hpp"
#include "granum/state/material.hpp"

namespace granum::contact {

struct NoRolling {
  static constexpr const char* name = "none";
  GRANUM_INLINE static Vec3 torque(const ContactGeometry&, const state::PairParams&, ContactHistory&,
                                   const NormalResult&, real_t, real_t) {
    return {};
  }
};

}  // namespace granum::contact
