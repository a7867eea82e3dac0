// Unit quaternion for grain orientation. Spheres need it only so that users can see grains roll;
// the dynamics of a sphere do not depend on it.
#pragma once
#include <cmath>

#include "granum/core/vec3.hpp"

namespace granum {

struct Quat {
  real_t w = 1, x = 0, y = 0, z = 0;
};

constexpr Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// q(t+dt) = exp(dt omega / 2) q(t): the exact rotation for constant omega over the step, in the
// space frame. Renormalised so that round-off does not accumulate over millions of steps.
inline Quat rotate_by(const Quat& q, const Vec3& omega, real_t dt) {
  const real_t w = norm(omega);
  const real_t half = 0.5 * w * dt;
  if (half == 0) return q;
  const real_t s = std::sin(half) / w;
  const Quat r{std::cos(half), omega.x * s, omega.y * s, omega.z * s};
  Quat out = r * q;
  const real_t n = std::sqrt(out.w * out.w + out.x * out.x + out.y * out.y + out.z * out.z);
  out.w /= n; out.x /= n; out.y /= n; out.z /= n;
  return out;
}

}  // namespace granum
