#include "granum/generate/insertion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "granum/core/rng.hpp"

namespace granum::generate {

namespace {
// Hash grid of spheres for overlap queries; cell edge >= the largest diameter.
class Grid {
 public:
  explicit Grid(real_t edge) : edge_(edge) {}
  void add(const Vec3& x, real_t r) {
    items_[key(x)].push_back(static_cast<int>(xs_.size()));
    xs_.push_back(x);
    rs_.push_back(r);
  }
  bool free(const Vec3& x, real_t r, real_t gap) const {
    const auto c = cell(x);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = items_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == items_.end()) continue;
          for (int k : it->second) {
            const real_t need = r + rs_[static_cast<std::size_t>(k)] + gap;
            if (norm2(x - xs_[static_cast<std::size_t>(k)]) < need * need) return false;
          }
        }
    return true;
  }

 private:
  std::array<std::int64_t, 3> cell(const Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor(x.x / edge_)), static_cast<std::int64_t>(std::floor(x.y / edge_)),
            static_cast<std::int64_t>(std::floor(x.z / edge_))};
  }
  static std::int64_t pack(std::int64_t a, std::int64_t b, std::int64_t c) {
    return ((a & 0x1FFFFF) << 42) | ((b & 0x1FFFFF) << 21) | (c & 0x1FFFFF);
  }
  std::int64_t key(const Vec3& x) const {
    const auto c = cell(x);
    return pack(c[0], c[1], c[2]);
  }
  real_t edge_;
  std::unordered_map<std::int64_t, std::vector<int>> items_;
  std::vector<Vec3> xs_;
  std::vector<real_t> rs_;
};
}  // namespace

Placed place_random(const state::ParticleStore& existing, const Region& region, const std::vector<real_t>& diameters,
                    real_t gap, std::uint64_t seed, std::uint64_t stream, std::uint64_t& counter, int max_attempts) {
  real_t d_max = 0;
  for (real_t d : diameters) d_max = std::max(d_max, d);
  for (std::size_t k = 0; k < existing.n_owned(); ++k) d_max = std::max(d_max, 2 * existing.radius[k]);
  Grid grid(d_max + gap);
  for (std::size_t k = 0; k < existing.n_owned(); ++k) grid.add(existing.x[k], existing.radius[k]);
  Placed out;
  // Largest first: they are the hardest to fit.
  std::vector<real_t> order = diameters;
  std::sort(order.begin(), order.end(), std::greater<>());
  for (real_t d : order) {
    const real_t r = 0.5 * d;
    bool ok = false;
    for (int a = 0; a < max_attempts && !ok; ++a) {
      const real_t u1 = uniform01(seed, stream, counter++), u2 = uniform01(seed, stream, counter++),
                   u3 = uniform01(seed, stream, counter++);
      Vec3 x;
      if (region.kind == Region::Kind::box) {
        const Vec3 lo = region.lo + Vec3{r + gap, r + gap, r + gap}, hi = region.hi - Vec3{r + gap, r + gap, r + gap};
        if (hi.x < lo.x || hi.y < lo.y || hi.z < lo.z) break;
        x = {lo.x + u1 * (hi.x - lo.x), lo.y + u2 * (hi.y - lo.y), lo.z + u3 * (hi.z - lo.z)};
      } else if (region.kind == Region::Kind::sphere) {
        // uniform in the ball of radius rr: rho = rr u^(1/3), cos(theta) uniform in [-1, 1]
        const real_t rr = region.radius - r - gap;
        if (rr < 0) break;
        const real_t rho = rr * std::cbrt(u1), ct = 2 * u2 - 1, st = std::sqrt(std::max<real_t>(0, 1 - ct * ct)),
                     phi = 2 * pi * u3;
        x = region.center + rho * Vec3{st * std::cos(phi), st * std::sin(phi), ct};
      } else {
        const real_t rr = region.radius - r - gap;
        const real_t h = region.height - 2 * (r + gap);
        if (rr < 0 || h < 0) break;
        const real_t rho = rr * std::sqrt(u1), phi = 2 * pi * u2;  // uniform over the disk
        x = {region.center.x + rho * std::cos(phi), region.center.y + rho * std::sin(phi),
             region.center.z + r + gap + u3 * h};
      }
      if (grid.free(x, r, gap)) {
        grid.add(x, r);
        out.x.push_back(x);
        out.diameter.push_back(d);
        ok = true;
      }
    }
    if (!ok) out.left_over.push_back(d);
  }
  return out;
}

}  // namespace granum::generate
