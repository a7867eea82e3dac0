// Slabs: the decomposition of a run's space among its ranks, as slabs along one axis, with cuts
// placed where the grains' estimated cost (1 + candidate rows a grain) is shared out evenly. Lab
// cells are long along one axis (an oedometer's height, a shear box's length), so slabs along the
// longest one give each rank two faces to talk through, whatever the rank count; a recursive
// bisection in three axes can replace it behind the same owner() and halo interface.
//
// The cuts come from a histogram of cost over fine bins along the axis, summed exactly over the
// ranks in integers: every rank computes the same cuts from the same numbers, and the cuts do not
// depend on how the grains were spread before. Units: metres along the axis.
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "granum/core/domain.hpp"
#include "granum/parallel/comm.hpp"

namespace granum::parallel {

struct Slabs {
  int axis = 0;  // 0, 1, 2: x, y, z
  // ranks + 1 bounds along the axis: rank r owns [cut[r], cut[r + 1]). Along a wall-bounded axis
  // cut[0] = -inf and cut[ranks] = +inf (a grain that leaves the grains' box stays owned); along a
  // periodic axis they are the box's lo and hi.
  std::vector<double> cut{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  bool periodic = false;  // the axis is periodic: positions wrap into [cut.front(), cut.back())
  double period = 0;      // its length [m]

  int ranks() const { return static_cast<int>(cut.size()) - 1; }
  // The rank that owns a grain at coordinate c along the axis (a wrapped position).
  int owner(double c) const;
};

// Balanced slabs for comm.size() ranks from this rank's first n grains: x their positions,
// cost their weights (>= 1). The axis is the longest: the box length along a periodic axis, else
// the extent of all ranks' grains. bins_per_rank bins a rank resolve the cuts. Collective.
Slabs balance_slabs(std::size_t n, const Vec3* x, const std::int64_t* cost, const Domain& d, Comm& comm,
                    int bins_per_rank = 256);

// The largest rank cost over the mean (1 when balanced), from each rank's own total. Collective.
double imbalance(std::int64_t my_cost, Comm& comm);

}  // namespace granum::parallel
