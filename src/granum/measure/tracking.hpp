// Tracked grains: a set picked by id, or as "the grain nearest a point and its N nearest
// neighbours" (the sand paper's grains C, L, T, R, B around a central grain, its Fig. 13).
// Each sample records |v| of every tracked grain and |v_k| - |v_c|, the difference from the
// central (first) grain.
#pragma once
#include <vector>

#include "granum/sim/simulation.hpp"

namespace granum::measure {

// Ids of the grain nearest `point` followed by its n nearest neighbours (by centre distance),
// nearest first. Ties are broken by id, so the pick is reproducible.
std::vector<ident_t> pick_nearest(const state::ParticleStore& p, const Vec3& point, int n_neighbours);

struct TrackSample {
  std::vector<real_t> speed;       // |v| of each tracked grain [m/s]; NaN if it left the run
  std::vector<real_t> difference;  // |v_k| - |v_0| [m/s]
};

TrackSample sample_tracked(const state::ParticleStore& p, const std::vector<ident_t>& ids);

}  // namespace granum::measure
