#include "granum/parallel/slabs.hpp"

#include <algorithm>
#include <cmath>

namespace granum::parallel {

int Slabs::owner(double c) const {
  // the number of interior cuts at or below c
  const auto first = cut.begin() + 1, last = cut.end() - 1;
  return first < last ? static_cast<int>(std::upper_bound(first, last, c) - first) : 0;
}

Slabs balance_slabs(std::size_t n, const Vec3* x, const std::int64_t* cost, const Domain& d, Comm& comm,
                    int bins_per_rank) {
  const int ranks = comm.size();
  const double inf = std::numeric_limits<double>::infinity();
  double lo[3], hi[3], extent[3];
  for (int a = 0; a < 3; ++a) {
    double mn = inf, mx = -inf;
    for (std::size_t k = 0; k < n; ++k) {
      mn = std::min(mn, static_cast<double>(x[k][a]));
      mx = std::max(mx, static_cast<double>(x[k][a]));
    }
    if (d.periodic[a]) {
      lo[a] = d.lo[a];
      hi[a] = d.hi[a];
    } else {
      lo[a] = comm.min(mn);
      hi[a] = comm.max(mx);
    }
    extent[a] = hi[a] > lo[a] ? hi[a] - lo[a] : 0;
  }
  Slabs s;
  s.axis = 0;
  for (int a = 1; a < 3; ++a)
    if (extent[a] > extent[s.axis]) s.axis = a;
  const int a = s.axis;
  s.periodic = d.periodic[a];
  s.period = s.periodic ? d.length(a) : 0;
  s.cut.assign(static_cast<std::size_t>(ranks) + 1, 0.0);
  s.cut.front() = s.periodic ? lo[a] : -inf;
  s.cut.back() = s.periodic ? hi[a] : inf;
  if (ranks == 1) return s;

  // An exact histogram of cost along the axis, the same on every rank.
  const std::size_t nb = static_cast<std::size_t>(std::max(1, bins_per_rank)) * static_cast<std::size_t>(ranks);
  std::vector<std::int64_t> h(nb, 0);
  const double width = extent[a] > 0 ? extent[a] : 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double f = std::floor((x[k][a] - lo[a]) / width * static_cast<double>(nb));
    const std::size_t b = f > 0 ? std::min(nb - 1, static_cast<std::size_t>(std::min(f, 1e18))) : 0;
    h[b] += cost[k];
  }
  h = comm.sum(h);
  std::vector<std::int64_t> below(nb + 1, 0);  // cost of the bins before each bound
  for (std::size_t b = 0; b < nb; ++b) below[b + 1] = below[b] + h[b];
  const std::int64_t total = below[nb];
  std::size_t j = 0;
  for (int k = 1; k < ranks; ++k) {
    // the bound (not before the last cut) whose cost below is nearest k/ranks of the total
    const std::int64_t target = total / ranks * k + total % ranks * k / ranks;  // floor(total k / ranks), no overflow
    while (j < nb && below[j + 1] <= target) ++j;
    if (j < nb && below[j + 1] - target < target - below[j]) ++j;
    s.cut[static_cast<std::size_t>(k)] = lo[a] + width * static_cast<double>(j) / static_cast<double>(nb);
    if (!(extent[a] > 0)) s.cut[static_cast<std::size_t>(k)] = lo[a];  // one plane of grains (or none)
  }
  return s;
}

double imbalance(std::int64_t my_cost, Comm& comm) {
  const std::int64_t total = comm.sum(my_cost);
  const double mean = static_cast<double>(total) / comm.size();
  const double worst = comm.max(static_cast<double>(my_cost));
  return mean > 0 ? worst / mean : 1.0;
}

}  // namespace granum::parallel
