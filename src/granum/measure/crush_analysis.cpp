// The crushing test's analysis (crush_analysis.hpp for the definitions).
#include "granum/measure/crush_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace granum::measure {

Breakage find_breakage(const std::vector<double>& s, const std::vector<double>& f, double breakage_drop, double f_min) {
  Breakage b;
  const std::size_t n = std::min(s.size(), f.size());
  double m = 0;
  std::size_t p = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (f[j] > m) {
      m = f[j];
      p = j;
    } else if (m > 0 && m >= f_min && f[j] <= (1 - breakage_drop) * m) {
      b.found = true;
      b.peak = p;
      b.drop = j;
      b.f_b = m;
      b.s_b = s[p];
      return b;
    }
  }
  return b;
}

HertzFit fit_hertz(const std::vector<double>& s, const std::vector<double>& f, double d, double f_limit,
                   std::size_t end, double f_from) {
  HertzFit h;
  end = std::min({end, s.size(), f.size()});
  double num = 0, den = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < end; ++k) {
    if (!(f[k] > 0 && f[k] > f_from && f[k] <= f_limit && s[k] > 0)) continue;
    const double s15 = s[k] * std::sqrt(s[k]);
    num += f[k] * s15;
    den += s15 * s15;
    const double x = std::log(s[k]), y = std::log(f[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    h.s_max = std::max(h.s_max, s[k]);
    ++h.points;
  }
  if (h.points == 0 || !(den > 0) || !(d > 0)) return h;
  h.ok = true;
  h.c = num / den;
  h.e_eff = 3 * h.c / std::sqrt(d);
  const double np = static_cast<double>(h.points);
  const double var = sxx - sx * sx / np;
  h.slope = h.points >= 2 && var > 0 ? (sxy - sx * sy / np) / var : 0;
  double r2 = 0;
  for (std::size_t k = 0; k < end; ++k) {
    if (!(f[k] > 0 && f[k] > f_from && f[k] <= f_limit && s[k] > 0)) continue;
    const double e = (f[k] - h.c * s[k] * std::sqrt(s[k])) / f[k];
    r2 += e * e;
  }
  h.rms_rel = std::sqrt(r2 / np);
  return h;
}

std::vector<std::size_t> bond_components(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& bonds) {
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];  // path halving
      a = parent[a];
    }
    return a;
  };
  for (const auto& [a, b] : bonds) {
    if (a >= n || b >= n) continue;
    const std::size_t ra = find(a), rb = find(b);
    if (ra == rb) continue;
    // the lower index is the root: the roots, hence the labels, do not depend on the bond order
    if (ra < rb)
      parent[rb] = ra;
    else
      parent[ra] = rb;
  }
  std::vector<std::size_t> label(n), of_root(n, n);
  std::size_t next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = find(k);
    if (of_root[r] == n) of_root[r] = next++;
    label[k] = of_root[r];
  }
  return label;
}

Fragments fragments(const std::vector<std::int64_t>& ids, const std::vector<double>& mass,
                    const std::vector<std::pair<std::int64_t, std::int64_t>>& bonds) {
  Fragments out;
  const std::size_t n = std::min(ids.size(), mass.size());
  // grains in id order: the labels are then independent of the store order
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  std::vector<std::int64_t> sorted(n);
  for (std::size_t k = 0; k < n; ++k) sorted[k] = ids[order[k]];
  auto index_of = [&](std::int64_t id) {
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), id);
    return it != sorted.end() && *it == id ? static_cast<std::size_t>(it - sorted.begin()) : n;
  };
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  edges.reserve(bonds.size());
  for (const auto& [a, b] : bonds) edges.emplace_back(index_of(a), index_of(b));
  const std::vector<std::size_t> label = bond_components(n, edges);
  std::size_t count = 0;
  for (std::size_t l : label) count = std::max(count, l + 1);
  std::vector<double> m(count, 0.0);
  std::vector<std::size_t> size(count, 0);
  for (std::size_t k = 0; k < n; ++k) {
    m[label[k]] += mass[order[k]];
    ++size[label[k]];
    out.total_mass += mass[order[k]];
  }
  out.count = count;
  out.singles = static_cast<std::size_t>(std::count(size.begin(), size.end(), std::size_t{1}));
  std::sort(m.begin(), m.end(), std::greater<>());
  out.masses = m;
  out.largest_fraction = !m.empty() && out.total_mass > 0 ? m.front() / out.total_mass : 0;
  return out;
}

}  // namespace granum::measure
