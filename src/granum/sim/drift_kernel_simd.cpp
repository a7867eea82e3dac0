// The vectorised half steps (drift_kernel_simd.hpp): the first half and the closing half kick. Each block names the
// scalar code it mirrors; keep the operations and their order identical to it (tests/unit/drift_kernel_simd_test.cpp
// checks every width against the scalar loop).
#include <algorithm>

#include "granum/sim/drift_kernel_simd.hpp"

#ifndef GRANUM_DRIFT_ROTATE_SCALAR
#define GRANUM_DRIFT_ROTATE_SCALAR
namespace granum::sim {
// rotate_by for a few grains, compiled outside the per-target code: inlined there, GCC 12 turned
// its quaternion product into vfmaddsub (fused, another rounding) despite -ffp-contract=off.
[[gnu::noinline]] void rotate_scalar(Quat* q, const Vec3* omega, std::size_t count, real_t dt);
}  // namespace granum::sim
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "granum/sim/drift_kernel_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace granum::sim {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

// A half kick of the rows r .. r + N - 1: w += s g per lane (v by (h / m) F, omega by (h / I) T,
// integrate/velocity_verlet.hpp); w is stored and left in wx, wy, wz.
HWY_INLINE void kick_rows(const D d, Vec3* w, const Vec3* g, V s, V& wx, V& wy, V& wz) {
  V gx, gy, gz;
  hn::LoadInterleaved3(d, &w->x, wx, wy, wz);
  hn::LoadInterleaved3(d, &g->x, gx, gy, gz);
  wx = hn::Add(wx, hn::Mul(gx, s));
  wy = hn::Add(wy, hn::Mul(gy, s));
  wz = hn::Add(wz, hn::Mul(gz, s));
  hn::StoreInterleaved3(wx, wy, wz, d, &w->x);
}

size_t DriftRowsImpl(const DriftRows& a, size_t begin, size_t end, real_t* maxd2_out) {
  const D d;
  const size_t N = hn::Lanes(d);
  const real_t h_ = 0.5 * a.dt;
  const V dt = hn::Set(d, a.dt), zero = hn::Zero(d), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5);
  const V c24 = hn::Set(d, 1.0 / 24.0), c6 = hn::Set(d, 1.0 / 6.0), c120 = hn::Set(d, 1.0 / 120.0);
  const V half_dt = hn::Set(d, 0.5 * a.dt);
  V lo[3], hi[3], L[3], halfL[3], neg_halfL[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = hn::Set(d, a.dom.lo[k]);
    hi[k] = hn::Set(d, a.dom.hi[k]);
    const real_t len = a.dom.hi[k] - a.dom.lo[k];
    L[k] = hn::Set(d, len);
    halfL[k] = hn::Set(d, 0.5 * len);
    neg_halfL[k] = hn::Set(d, -0.5 * len);
  }
  V vmax = zero;
  size_t r = begin;
  for (; r + N <= end; r += N) {
    // v += (h / m) F, omega += (h / I) T, x += dt v
    const V sm = hn::Mul(hn::Set(d, h_), hn::LoadU(d, a.inv_mass + r));
    const V si = hn::Mul(hn::Set(d, h_), hn::LoadU(d, a.inv_inertia + r));
    V vx, vy, vz, wx, wy, wz, xx[3];
    kick_rows(d, a.v + r, a.force + r, sm, vx, vy, vz);
    kick_rows(d, a.omega + r, a.torque + r, si, wx, wy, wz);
    hn::LoadInterleaved3(d, &a.x[r].x, xx[0], xx[1], xx[2]);
    xx[0] = hn::Add(xx[0], hn::Mul(vx, dt));
    xx[1] = hn::Add(xx[1], hn::Mul(vy, dt));
    xx[2] = hn::Add(xx[2], hn::Mul(vz, dt));

    // rotate_by (core/quat.hpp), its series branch; lanes with h2 == 0 keep q
    {
      const V w2 = hn::Add(hn::Add(hn::Mul(wx, wx), hn::Mul(wy, wy)), hn::Mul(wz, wz));
      const V h2 = hn::Mul(hn::Mul(hn::Mul(hn::Set(d, 0.25), w2), dt), dt);
      const auto still = hn::Eq(h2, zero);
      const auto series = hn::Lt(h2, hn::Set(d, 1e-6));
      if (!hn::AllTrue(d, hn::Or(still, series))) {
        // a fast spin: rotate_by itself for this vector (omega is stored above)
        rotate_scalar(a.q + r, a.omega + r, N, a.dt);
      } else {
        const V c = hn::Add(hn::Sub(one, hn::Mul(half, h2)), hn::Mul(hn::Mul(h2, h2), c24));
        const V s = hn::Mul(half_dt, hn::Add(hn::Sub(one, hn::Mul(h2, c6)), hn::Mul(hn::Mul(h2, h2), c120)));
        const V rw = c, rx = hn::Mul(wx, s), ry = hn::Mul(wy, s), rz = hn::Mul(wz, s);
        V qw, qx, qy, qz;
        hn::LoadInterleaved4(d, &a.q[r].w, qw, qx, qy, qz);
        // r * q, operator* of core/quat.hpp
        V ow = hn::Sub(hn::Sub(hn::Sub(hn::Mul(rw, qw), hn::Mul(rx, qx)), hn::Mul(ry, qy)), hn::Mul(rz, qz));
        V ox = hn::Sub(hn::Add(hn::Add(hn::Mul(rw, qx), hn::Mul(rx, qw)), hn::Mul(ry, qz)), hn::Mul(rz, qy));
        V oy = hn::Add(hn::Add(hn::Sub(hn::Mul(rw, qy), hn::Mul(rx, qz)), hn::Mul(ry, qw)), hn::Mul(rz, qx));
        V oz = hn::Add(hn::Sub(hn::Add(hn::Mul(rw, qz), hn::Mul(rx, qy)), hn::Mul(ry, qx)), hn::Mul(rz, qw));
        const V n2 = hn::Add(hn::Add(hn::Add(hn::Mul(ow, ow), hn::Mul(ox, ox)), hn::Mul(oy, oy)), hn::Mul(oz, oz));
        const V e = hn::Sub(n2, one);
        // the square root and division only where a lane needs them (almost never: they cost as
        // much as the rest of the rotation)
        const auto near_unit = hn::Lt(hn::Abs(e), hn::Set(d, 1e-9));
        const V series_inv = hn::Sub(one, hn::Mul(half, e));
        const V inv =
            hn::AllTrue(d, near_unit) ? series_inv : hn::IfThenElse(near_unit, series_inv, hn::Div(one, hn::Sqrt(n2)));
        ow = hn::IfThenElse(still, qw, hn::Mul(ow, inv));
        ox = hn::IfThenElse(still, qx, hn::Mul(ox, inv));
        oy = hn::IfThenElse(still, qy, hn::Mul(oy, inv));
        oz = hn::IfThenElse(still, qz, hn::Mul(oz, inv));
        hn::StoreInterleaved4(ow, ox, oy, oz, d, &a.q[r].w);
      }
    }

    // Domain::wrap, then the displacement since the rebuild (Domain::separation)
    for (int k = 0; k < 3; ++k) {
      if (!a.dom.periodic[k]) continue;
      xx[k] = hn::IfThenElse(hn::Ge(xx[k], hi[k]), hn::Sub(xx[k], L[k]),
                             hn::IfThenElse(hn::Lt(xx[k], lo[k]), hn::Add(xx[k], L[k]), xx[k]));
    }
    hn::StoreInterleaved3(xx[0], xx[1], xx[2], d, &a.x[r].x);
    if (a.x_at_rebuild || a.x_at_rebuild_f) {
      V x0[3];
      if (a.x_at_rebuild) {
        hn::LoadInterleaved3(d, &a.x_at_rebuild[r].x, x0[0], x0[1], x0[2]);
      } else {  // x_ref + double(x0f), as Simulation::first_half
        const hn::Rebind<float, D> df;
        hn::Vec<decltype(df)> f0, f1, f2;
        hn::LoadInterleaved3(df, &a.x_at_rebuild_f[r].x, f0, f1, f2);
        x0[0] = hn::Add(hn::Set(d, a.x_ref.x), hn::PromoteTo(d, f0));
        x0[1] = hn::Add(hn::Set(d, a.x_ref.y), hn::PromoteTo(d, f1));
        x0[2] = hn::Add(hn::Set(d, a.x_ref.z), hn::PromoteTo(d, f2));
      }
      V dd[3];
      for (int k = 0; k < 3; ++k) {
        dd[k] = hn::Sub(xx[k], x0[k]);
        if (a.dom.periodic[k])
          dd[k] = hn::IfThenElse(hn::Gt(dd[k], halfL[k]), hn::Sub(dd[k], L[k]),
                                 hn::IfThenElse(hn::Lt(dd[k], neg_halfL[k]), hn::Add(dd[k], L[k]), dd[k]));
      }
      const V d2 = hn::Add(hn::Add(hn::Mul(dd[0], dd[0]), hn::Mul(dd[1], dd[1])), hn::Mul(dd[2], dd[2]));
      vmax = hn::Max(vmax, hn::IfThenElseZero(hn::Not(hn::IsNaN(d2)), d2));
    }
  }
  *maxd2_out = std::max(*maxd2_out, hn::GetLane(hn::MaxOfLanes(d, vmax)));
  return r;
}

// The half kick of Simulation::gather(true) per grain, and its blow-up inputs: std::max(vmax2,
// norm2(v)) and !(isfinite(x) && isfinite(v) && isfinite(omega)).
size_t KickRowsImpl(const KickRows& a, size_t begin, size_t end, real_t* vmax2_out, int* bad_out) {
  const D d;
  const size_t N = hn::Lanes(d);
  const V h = hn::Set(d, 0.5 * a.dt);
  V vmax = hn::Set(d, *vmax2_out);
  auto finite = hn::Not(hn::FirstN(d, 0));
  size_t r = begin;
  for (; r + N <= end; r += N) {
    const V sm = hn::Mul(h, hn::LoadU(d, a.inv_mass + r));
    const V si = hn::Mul(h, hn::LoadU(d, a.inv_inertia + r));
    V vx, vy, vz, wx, wy, wz, xx, xy, xz;
    kick_rows(d, a.v + r, a.force + r, sm, vx, vy, vz);
    kick_rows(d, a.omega + r, a.torque + r, si, wx, wy, wz);
    const V v2 = hn::Add(hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy)), hn::Mul(vz, vz));
    vmax = hn::IfThenElse(hn::Lt(vmax, v2), v2, vmax);  // std::max(vmax, v2)
    hn::LoadInterleaved3(d, &a.x[r].x, xx, xy, xz);
    for (const V c : {xx, xy, xz, vx, vy, vz, wx, wy, wz}) finite = hn::And(finite, hn::IsFinite(c));
  }
  *vmax2_out = hn::GetLane(hn::MaxOfLanes(d, vmax));  // no NaN in vmax: max is exact in any order
  if (!hn::AllTrue(d, finite)) *bad_out = 1;
  return r;
}

}  // namespace HWY_NAMESPACE
}  // namespace granum::sim
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace granum::sim {

HWY_EXPORT(DriftRowsImpl);
HWY_EXPORT(KickRowsImpl);

void rotate_scalar(Quat* q, const Vec3* omega, std::size_t count, real_t dt) {
  for (std::size_t k = 0; k < count; ++k) q[k] = rotate_by(q[k], omega[k], dt);
}

std::size_t drift_kernel_simd(const DriftRows& rows, std::size_t begin, std::size_t end, real_t& maxd2) {
  return HWY_DYNAMIC_DISPATCH(DriftRowsImpl)(rows, begin, end, &maxd2);
}

std::size_t kick_kernel_simd(const KickRows& rows, std::size_t begin, std::size_t end, real_t& vmax2, int& bad) {
  return HWY_DYNAMIC_DISPATCH(KickRowsImpl)(rows, begin, end, &vmax2, &bad);
}

}  // namespace granum::sim
#endif
