#include "granum/contact/damping/tsuji.hpp"

#include <cmath>

#include "granum/contact/damping/viscous.hpp"

namespace granum::contact {

real_t tsuji_restitution(real_t gamma, real_t p) {
  // State (s, u = s'). The s^((p-1)/2) factor has an unbounded derivative at s = 0, so the step is
  // small (RK4 still converges; 2e-5 gives e to about 1e-7).
  const real_t h = 2e-5;
  const real_t gp = gamma * std::sqrt(p);
  auto acc = [&](real_t s, real_t u) {
    const real_t sp = s > 0 ? s : 0;
    return -std::pow(sp, p) - gp * std::pow(sp, 0.5 * (p - 1.0)) * u;
  };
  real_t s = 0, u = 1;
  for (long k = 0; k < 5000000; ++k) {
    const real_t k1s = u, k1u = acc(s, u);
    const real_t k2s = u + 0.5 * h * k1u, k2u = acc(s + 0.5 * h * k1s, u + 0.5 * h * k1u);
    const real_t k3s = u + 0.5 * h * k2u, k3u = acc(s + 0.5 * h * k2s, u + 0.5 * h * k2u);
    const real_t k4s = u + h * k3u, k4u = acc(s + h * k3s, u + h * k3u);
    const real_t s1 = s + h / 6.0 * (k1s + 2 * k2s + 2 * k3s + k4s);
    const real_t u1 = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (s1 <= 0 && k > 0) {
      // linear interpolation of u to the crossing s = 0
      const real_t f = s / (s - s1);
      return -(u + f * (u1 - u));
    }
    if (u1 >= 0 && s1 < 1e-12 && k > 10) return 0;  // captured: overdamped, never leaves
    s = s1;
    u = u1;
  }
  return 0;
}

real_t tsuji_gamma(real_t e, real_t p) {
  if (e >= 1.0) return 0.0;
  if (p == 1.0) return viscous_gamma(e);
  real_t lo = 0, hi = 1;
  while (tsuji_restitution(hi, p) > e && hi < 1e3) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const real_t mid = 0.5 * (lo + hi);
    if (tsuji_restitution(mid, p) > e) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace granum::contact
