#include "granum/generate/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granum/core/rng.hpp"

namespace granum::generate {

namespace {
constexpr int per_segment = 2048;

std::vector<real_t> linspace(real_t a, real_t b, int n) {
  std::vector<real_t> v(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] = a + (b - a) * k / (n - 1);
  return v;
}
}  // namespace

SizeDistribution SizeDistribution::uniform_number(real_t d_min, real_t d_max) {
  // f_n = const  <=>  f_m ~ d^3
  if (!(d_min > 0 && d_max >= d_min)) throw std::invalid_argument("need 0 < d_min <= d_max");
  SizeDistribution s;
  if (d_max == d_min) d_max = d_min * (1 + 1e-12);
  s.grid_ = linspace(d_min, d_max, per_segment);
  for (real_t d : s.grid_) s.mass_pdf_.push_back(d * d * d);
  s.tabulate();
  return s;
}

SizeDistribution SizeDistribution::uniform_volume(real_t d_min, real_t d_max) { return mixture({{d_min, d_max, 1}}); }

SizeDistribution SizeDistribution::sieve(const std::vector<real_t>& sizes, const std::vector<real_t>& passing) {
  if (sizes.size() < 2 || sizes.size() != passing.size())
    throw std::invalid_argument("a sieve curve needs >= 2 points");
  for (std::size_t k = 1; k < sizes.size(); ++k)
    if (!(sizes[k] > sizes[k - 1]) || passing[k] < passing[k - 1])
      throw std::invalid_argument("sieve sizes must increase and passing fractions must not decrease");
  if (!(sizes[0] > 0) || passing.front() < 0 || std::fabs(passing.back() - 1) > 1e-9)
    throw std::invalid_argument("sieve curve: sizes > 0, passing from >= 0 to 1");
  std::vector<Fraction> f;
  for (std::size_t k = 1; k < sizes.size(); ++k)
    if (passing[k] > passing[k - 1]) f.push_back({sizes[k - 1], sizes[k], passing[k] - passing[k - 1]});
  if (f.empty()) throw std::invalid_argument("sieve curve carries no mass");
  return mixture(f);
}

SizeDistribution SizeDistribution::mixture(const std::vector<Fraction>& fractions) {
  if (fractions.empty()) throw std::invalid_argument("a mixture needs at least one fraction");
  real_t total = 0;
  for (const auto& f : fractions) {
    if (!(f.d_min > 0 && f.d_max >= f.d_min && f.mass_share > 0))
      throw std::invalid_argument("each fraction needs 0 < d_min <= d_max and mass_share > 0");
    total += f.mass_share;
  }
  // Grid: the union of each fraction's own fine grid; mass density = sum of uniform-by-mass pieces.
  SizeDistribution s;
  for (const auto& f : fractions) {
    const real_t hi = f.d_max > f.d_min ? f.d_max : f.d_min * (1 + 1e-12);
    auto g = linspace(f.d_min, hi, per_segment);
    s.grid_.insert(s.grid_.end(), g.begin(), g.end());
  }
  std::sort(s.grid_.begin(), s.grid_.end());
  s.grid_.erase(std::unique(s.grid_.begin(), s.grid_.end()), s.grid_.end());
  s.mass_pdf_.assign(s.grid_.size(), 0);
  for (std::size_t k = 0; k < s.grid_.size(); ++k)
    for (const auto& f : fractions) {
      const real_t hi = f.d_max > f.d_min ? f.d_max : f.d_min * (1 + 1e-12);
      if (s.grid_[k] >= f.d_min && s.grid_[k] <= hi) s.mass_pdf_[k] += f.mass_share / total / (hi - f.d_min);
    }
  s.tabulate();
  return s;
}

void SizeDistribution::tabulate() {
  // Trapezoidal cumulative integrals of f_m and f_m d^-3 over the grid. Adjacent fractions that
  // share an end point add their densities there; a gap between fractions has zero density.
  const std::size_t n = grid_.size();
  num_cdf_.assign(n, 0);
  mass_cdf_.assign(n, 0);
  real_t mass = 0, num = 0, m3 = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const real_t h = grid_[k] - grid_[k - 1];
    const real_t a = mass_pdf_[k - 1], b = mass_pdf_[k];
    const real_t da = grid_[k - 1], db = grid_[k];
    mass += 0.5 * h * (a + b);
    num += 0.5 * h * (a / (da * da * da) + b / (db * db * db));
    m3 += 0.5 * h * (a + b);  // integral of f_n d^3 ~ integral of f_m
    mass_cdf_[k] = mass;
    num_cdf_[k] = num;
  }
  for (std::size_t k = 0; k < n; ++k) {
    mass_cdf_[k] /= mass;
    num_cdf_[k] /= num;
  }
  mean_d3_ = m3 / num;
}

real_t SizeDistribution::diameter(real_t u) const {
  auto it = std::upper_bound(num_cdf_.begin(), num_cdf_.end(), u);
  if (it == num_cdf_.begin()) return grid_.front();
  if (it == num_cdf_.end()) return grid_.back();
  const std::size_t k = static_cast<std::size_t>(it - num_cdf_.begin());
  const real_t c0 = num_cdf_[k - 1], c1 = num_cdf_[k];
  const real_t f = c1 > c0 ? (u - c0) / (c1 - c0) : 0;
  return grid_[k - 1] + f * (grid_[k] - grid_[k - 1]);
}

real_t SizeDistribution::passing_mass(real_t d) const {
  if (d <= grid_.front()) return 0;
  if (d >= grid_.back()) return 1;
  auto it = std::upper_bound(grid_.begin(), grid_.end(), d);
  const std::size_t k = static_cast<std::size_t>(it - grid_.begin());
  const real_t f = (d - grid_[k - 1]) / (grid_[k] - grid_[k - 1]);
  return mass_cdf_[k - 1] + f * (mass_cdf_[k] - mass_cdf_[k - 1]);
}

std::vector<real_t> draw_to_volume(const SizeDistribution& dist, real_t target_volume, std::uint64_t seed,
                                   std::uint64_t stream) {
  std::vector<real_t> out;
  real_t v = 0;
  for (std::uint64_t k = 0;; ++k) {
    const real_t d = dist.diameter(uniform01(seed, stream, k));
    const real_t dv = pi / 6 * d * d * d;
    if (v + dv > target_volume) {
      if (v + dv - target_volume < target_volume - v) out.push_back(d);
      break;
    }
    out.push_back(d);
    v += dv;
  }
  return out;
}

std::vector<real_t> draw_count(const SizeDistribution& dist, std::size_t n, std::uint64_t seed, std::uint64_t stream) {
  std::vector<real_t> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = dist.diameter(uniform01(seed, stream, k));
  return out;
}

std::vector<real_t> realised_passing(const std::vector<real_t>& diameters, const std::vector<real_t>& sizes) {
  real_t total = 0;
  for (real_t d : diameters) total += d * d * d;
  std::vector<real_t> out;
  for (real_t s : sizes) {
    real_t m = 0;
    for (real_t d : diameters)
      if (d <= s) m += d * d * d;
    out.push_back(total > 0 ? m / total : 0);
  }
  return out;
}

}  // namespace granum::generate
