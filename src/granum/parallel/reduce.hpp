// Sums over the ranks with the bits of the serial run: the values of all ranks gathered and added
// in increasing id order, the order in which one process adds them (wall totals and statistics
// are summed in id order, ARCHITECTURE.md). Floating-point addition is not associative, so a sum
// of per-rank partial sums would change with the decomposition; this one cannot.
//
// Cost: every rank receives every row (32 bytes each), so it serves sums over few rows a step (the
// grains on a wall), not over every grain every step.
#pragma once
#include <vector>

#include "granum/core/vec3.hpp"
#include "granum/parallel/comm.hpp"

namespace granum::parallel {

// The sum of the values of all ranks in increasing id (ids unique over the ranks), starting from
// zero. Collective.
Vec3 sum_by_id(const std::vector<ident_t>& ids, const std::vector<Vec3>& values, Comm& comm);

}  // namespace granum::parallel
