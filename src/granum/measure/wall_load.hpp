// Loads the grains put on a wall, from its contact rows (at output cadence, not in the step).
//
//   f_k is the contact force on grain k and n_k the wall normal at the contact, pointing to the
//   grain; the grain pushes the wall with -f_k, so the compressive normal load is
//   N_w = sum_k f_k . n_k  [N]  (> 0 when pressed), summed in (wall, id) order.
// For the inner surface of a cylinder N_w is the total radial load, so the mean radial stress on
// the wetted band of height h is sigma_r = N_w / (2 pi R h).
#pragma once
#include "granum/sim/simulation.hpp"

namespace granum::measure {

struct WallLoad {
  real_t normal = 0;  // N_w [N]
  Vec3 total{};       // force of the grains on the wall [N]
  int contacts = 0;
};

WallLoad wall_load(const sim::Simulation& s, int wall);

}  // namespace granum::measure
