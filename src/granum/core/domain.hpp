// Domain: the simulation box and its periodic axes.
// The one way to form a separation is separation() below, x_j - x_i reduced to the minimum image
// along periodic axes (the serial form of x_j - x_i + shift L, ARCHITECTURE.md). Periodic axes need
// a box length of more than twice the largest interaction distance, which the neighbour search
// checks.
#pragma once
#include "granum/core/vec3.hpp"

namespace granum {

struct Domain {
  Vec3 lo{-1, -1, -1}, hi{1, 1, 1};  // [m]; only the periodic axes' bounds are binding
  bool periodic[3] = {false, false, false};

  real_t length(int a) const { return hi[a] - lo[a]; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  Vec3 separation(const Vec3& xi, const Vec3& xj) const {
    Vec3 d = xj - xi;
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const real_t L = hi[a] - lo[a];
      if (d[a] > 0.5 * L)
        d[a] -= L;
      else if (d[a] < -0.5 * L)
        d[a] += L;
    }
    return d;
  }

  // The image of j that separation() pairs with i, as a code of its periods: code = sum over axes
  // of (s_a + 1) 3^a, with x_j + s_a L_a that image (13: j itself). The same comparisons as
  // separation(), so that a neighbour search over images agrees with it to the bit.
  int image_code(const Vec3& xi, const Vec3& xj) const {
    int code = 13, place = 1;
    for (int a = 0; a < 3; ++a, place *= 3) {
      if (!periodic[a]) continue;
      const real_t L = hi[a] - lo[a], d = xj[a] - xi[a];
      if (d > 0.5 * L)
        code -= place;
      else if (d < -0.5 * L)
        code += place;
    }
    return code;
  }

  // Maps a position back into [lo, hi) along periodic axes; done every step for every grain so
  // that positions never depend on when the neighbour list was rebuilt.
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const real_t L = hi[a] - lo[a];
      if (x[a] >= hi[a])
        x[a] -= L;
      else if (x[a] < lo[a])
        x[a] += L;
    }
  }
};

}  // namespace granum
