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
  const real_t w2 = norm2(omega);
  const real_t h2 = 0.25 * w2 * dt * dt;  // (half angle)^2
  if (h2 == 0) return q;
  real_t c, s;  // cos(half), sin(half) / |omega|
  if (h2 < 1e-6) {
    // Taylor series; the first omitted terms are below 1e-19 for half angles under 1e-3 rad,
    // and this avoids a sincos call per grain per step. The constant divisions are products by
    // the reciprocals (a division costs as much as the rest of this function).
    c = 1.0 - 0.5 * h2 + h2 * h2 * (1.0 / 24.0);
    s = 0.5 * dt * (1.0 - h2 * (1.0 / 6.0) + h2 * h2 * (1.0 / 120.0));
  } else {
    const real_t w = std::sqrt(w2);
    c = std::cos(0.5 * w * dt);
    s = std::sin(0.5 * w * dt) / w;
  }
  const Quat r{c, omega.x * s, omega.y * s, omega.z * s};
  Quat out = r * q;
  // 1/sqrt(n2). A unit q rotated by a unit r has n2 = 1 + e with |e| a few 1e-16, where
  // 1 - e/2 is 1/sqrt(1 + e) to 3 e^2/8 (< 1e-18 for |e| < 1e-9): no square root, no division.
  // q may differ from the exact form in its last bit; it does not enter the dynamics of spheres.
  const real_t n2 = out.w * out.w + out.x * out.x + out.y * out.y + out.z * out.z;
  const real_t e = n2 - 1.0;
  const real_t inv = std::fabs(e) < 1e-9 ? 1.0 - 0.5 * e : 1.0 / std::sqrt(n2);
  out.w *= inv;
  out.x *= inv;
  out.y *= inv;
  out.z *= inv;
  return out;
}

}  // namespace granum
