// The vectorised contact kernels (pair_kernel_simd.hpp): Hertz + Mindlin + cdt or no rolling, one
// SIMD vector of pair or wall rows at a time. Highway compiles this file once per instruction set
// (foreach_target.h) and dispatches at run time. Each block below names the scalar function it
// mirrors; keep the operations and their order identical to it, or the results stop being bitwise
// equal (tests/unit/pair_kernel_simd_test.cpp checks every width against the scalar row).
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "granum/sim/pair_kernel_simd.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "granum/sim/pair_kernel_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace granum::sim {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
using DI = hn::RebindToSigned<D>;    // int64 lanes, gather indices
using D32 = hn::Rebind<int32_t, D>;  // int32 lanes, as many as D

struct V3 {
  V x, y, z;
};

// Three doubles at p[idx], p[idx + 1], p[idx + 2] per lane.
HWY_INLINE V3 gather3(const D d, const real_t* p, hn::Vec<DI> idx) {
  return {hn::GatherIndex(d, p, idx), hn::GatherIndex(d, p + 1, idx), hn::GatherIndex(d, p + 2, idx)};
}

// The three doubles at p + stride * slot[k] for the N lanes k, slot[] the lanes' indices in memory:
// with AVX-512 eight masked 256-bit loads and a transpose (11 shuffles), with AVX2 four 128-bit and
// four 64-bit loads and 7 shuffles: about half the time of three gathers (bench/README.md); on
// other targets the gathers. The same values either way.
HWY_INLINE V3 load3_at(const D d, const real_t* p, const int32_t* slot, size_t stride, hn::Vec<DI> idx) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  (void)d;
  (void)idx;
  const __mmask8 m = 0x7;  // the fourth double is not read: no load past an array's end
  auto q = [&](int k) { return _mm256_maskz_loadu_pd(m, p + stride * static_cast<size_t>(slot[k])); };
  auto pair = [&](int k) { return _mm512_insertf64x4(_mm512_castpd256_pd512(q(k)), q(k + 1), 1); };
  const __m512d z01 = pair(0), z23 = pair(2), z45 = pair(4), z67 = pair(6);
  // per 128-bit lane: [x0 x2 | z0 z2 | x1 x3 | z1 z3], [y0 y2 | - | y1 y3 | -], and lanes 4-7 so
  const __m512d t0 = _mm512_unpacklo_pd(z01, z23), t1 = _mm512_unpackhi_pd(z01, z23);
  const __m512d t2 = _mm512_unpacklo_pd(z45, z67), t3 = _mm512_unpackhi_pd(z45, z67);
  const __m512i first = _mm512_set_epi64(13, 9, 12, 8, 5, 1, 4, 0);
  const __m512i third = _mm512_set_epi64(15, 11, 14, 10, 7, 3, 6, 2);
  return {V{_mm512_permutex2var_pd(t0, first, t2)}, V{_mm512_permutex2var_pd(t1, first, t3)},
          V{_mm512_permutex2var_pd(t0, third, t2)}};
#elif HWY_TARGET == HWY_AVX2
  (void)d;
  (void)idx;
  auto at = [&](int k) { return p + stride * static_cast<size_t>(slot[k]); };
  // [x0 y0 | x2 y2] and [x1 y1 | x3 y3]; the z as [z0 - | z2 -] and [z1 - | z3 -]
  const __m256d xy02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(at(0))), _mm_loadu_pd(at(2)), 1);
  const __m256d xy13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(at(1))), _mm_loadu_pd(at(3)), 1);
  const __m256d z02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_sd(at(0) + 2)), _mm_load_sd(at(2) + 2), 1);
  const __m256d z13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_sd(at(1) + 2)), _mm_load_sd(at(3) + 2), 1);
  return {V{_mm256_unpacklo_pd(xy02, xy13)}, V{_mm256_unpackhi_pd(xy02, xy13)}, V{_mm256_unpacklo_pd(z02, z13)}};
#else
  (void)slot;
  const auto is = hn::Mul(idx, hn::Set(DI(), static_cast<int64_t>(stride)));
  return gather3(d, p, is);
#endif
}
// Rows r .. r + N - 1 of a Vec3 array, and back.
HWY_INLINE V3 load_rows3(const D d, const Vec3* rows) {
  V3 v;
  hn::LoadInterleaved3(d, &rows->x, v.x, v.y, v.z);
  return v;
}
HWY_INLINE void store_rows3(const D d, const V3 v, Vec3* rows) { hn::StoreInterleaved3(v.x, v.y, v.z, d, &rows->x); }
// The rows' touching flags, one byte a row, from lane `keep` on.
HWY_INLINE void store_touching(const D d, hn::Mask<D> touch, uint8_t* flags, size_t keep) {
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, touch, bits);
  for (size_t k = keep; k < hn::Lanes(d); ++k) flags[k] = static_cast<uint8_t>((bits[k / 8] >> (k % 8)) & 1);
}
// The last vector of a block overlaps the one before it when the rows are not a whole number of
// vectors: its first `keep` lanes are rows already done this step, whose results (already stored)
// are kept; the other lanes are stored. keep = 0 everywhere else.
HWY_INLINE void put_rows3(const D d, size_t keep, V3 v, Vec3* rows) {
  if (keep) {
    const auto old = hn::FirstN(d, keep);
    const V3 was = load_rows3(d, rows);
    v = {hn::IfThenElse(old, was.x, v.x), hn::IfThenElse(old, was.y, v.y), hn::IfThenElse(old, was.z, v.z)};
  }
  store_rows3(d, v, rows);
}
HWY_INLINE void put_row(const D d, size_t keep, V v, real_t* rows) {
  if (keep) v = hn::IfThenElse(hn::FirstN(d, keep), hn::LoadU(d, rows), v);
  hn::StoreU(v, d, rows);
}
HWY_INLINE V3 sub3(V3 a, V3 b) { return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)}; }
HWY_INLINE V3 add3(V3 a, V3 b) { return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)}; }
HWY_INLINE V3 scale3(V3 a, V s) { return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)}; }  // a * s
// core/vec3.hpp: dot = a.x b.x + a.y b.y + a.z b.z, left to right
HWY_INLINE V dot3(V3 a, V3 b) { return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z)); }
HWY_INLINE V3 cross3(V3 a, V3 b) {
  return {hn::Sub(hn::Mul(a.y, b.z), hn::Mul(a.z, b.y)), hn::Sub(hn::Mul(a.z, b.x), hn::Mul(a.x, b.z)),
          hn::Sub(hn::Mul(a.x, b.y), hn::Mul(a.y, b.x))};
}
HWY_INLINE V3 select3(M m, V3 a, V3 b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}
HWY_INLINE V3 zero_unless3(M m, V3 a) {
  return {hn::IfThenElseZero(m, a.x), hn::IfThenElseZero(m, a.y), hn::IfThenElseZero(m, a.z)};
}

// Domain::separation(x_j, x_i) along one axis: d -= L if d > L/2, else d += L if d < -L/2.
HWY_INLINE V periodic_axis(V d, V half, V neg_half, V L) {
  return hn::IfThenElse(hn::Gt(d, half), hn::Sub(d, L), hn::IfThenElse(hn::Lt(d, neg_half), hn::Add(d, L), d));
}

// raise_overlap_ratio (contact_forces.cpp) per lane: the maximum of delta / r_min over the touching
// rows, a NaN ratio leaving it unchanged. As there, the division is skipped where it cannot raise
// the lane's maximum (delta <= vmax r_min (1 - 1e-12) in every touching lane), which is then
// bitwise that of dividing every row.
HWY_INLINE V raise_ratio(const D d, V vmax, V delta, V r_min, M touch) {
  const M below = hn::Le(delta, hn::Mul(hn::Mul(vmax, r_min), hn::Set(d, 1.0 - 1e-12)));
  if (hn::AllFalse(d, hn::AndNot(below, touch))) return vmax;
  const V ratio = hn::Div(delta, r_min);
  return hn::Max(vmax, hn::IfThenElseZero(hn::AndNot(hn::IsNaN(ratio), touch), ratio));
}

struct Params {
  V E, G, gamma, mu, mu_roll, limit;
};
struct LawOut {
  V3 f, t_i, t_j, xi;
};

// Law<Hertz, MindlinTangential, CdtRolling or NoRolling>::evaluate (contact/contact_law.hpp) on
// the geometry of contact::pair_geometry or contact::wall_geometry: the force on i, the torques,
// and the history xi after the step.
template <bool Cdt>
HWY_INLINE LawOut evaluate_law(const D d, const V3 n, const V delta, const V r_eff, const V m_eff, const V lever_i,
                               const V lever_j, const V3 v_rel, const V3 w_rel, const V iis, const Params& pp,
                               const V3 xi_in, const V dt, const M touch) {
  const V zero = hn::Zero(d);
  const V half = hn::Set(d, 0.5);
  const auto& [E, G, gamma, mu, mu_roll, limit] = pp;
  // Hertz::evaluate
  const V ca = hn::Sqrt(hn::Mul(r_eff, delta));
  const V f_el = hn::Mul(hn::Mul(hn::Mul(hn::Set(d, 4.0 / 3.0), E), ca), delta);
  const V s_n = hn::Mul(hn::Mul(hn::Set(d, 2.0), E), ca);

  // Law::evaluate: normal force and damping limit
  const V v_n = dot3(v_rel, n);
  V f_n = hn::Sub(f_el, hn::Mul(hn::Mul(gamma, hn::Sqrt(hn::Mul(m_eff, s_n))), v_n));
  f_n = hn::IfThenZeroElse(hn::And(hn::Gt(limit, zero), hn::Lt(f_n, zero)), f_n);
  const V3 v_t = sub3(v_rel, scale3(n, v_n));

  // rotate_into_plane (tangential/history.hpp)
  V3 xi = xi_in;
  {
    const V len2 = dot3(xi, xi);
    const V xn = dot3(xi, n);
    const V3 t = sub3(xi, scale3(n, xn));
    const V eps2 = hn::Mul(xn, xn);
    const auto tiny = hn::Lt(eps2, hn::Mul(hn::Set(d, 0x1p-53), len2));
    const auto none = hn::Eq(len2, zero);
    // The usual case in a packing: every lane has no history or a normal that turned by less than
    // 2^-53; the other branches' divisions and square root are skipped (they are not selected).
    if (hn::AllTrue(d, hn::Or(none, tiny))) {
      xi = select3(none, xi, t);
    } else {
      const V eps = hn::Div(eps2, len2);
      const V3 t_series =
          scale3(t, hn::Add(hn::Set(d, 1.0), hn::Mul(eps, hn::Add(half, hn::Mul(hn::Set(d, 0.375), eps)))));
      const V t2 = dot3(t, t);
      const V3 t_exact = zero_unless3(hn::Gt(t2, zero), scale3(t, hn::Sqrt(hn::Div(len2, t2))));
      const V3 rotated = select3(tiny, t, select3(hn::Lt(eps2, hn::Mul(hn::Set(d, 1e-6), len2)), t_series, t_exact));
      xi = select3(none, xi, rotated);
    }
  }

  // MindlinTangential::force and coulomb_spring_dashpot
  const V k_t = hn::Mul(hn::Mul(hn::Set(d, 8.0), G), ca);
  const V c_t = hn::Mul(gamma, hn::Sqrt(hn::Mul(m_eff, k_t)));
  const V n_cap = hn::Abs(f_n);
  xi = add3(xi, scale3(v_t, dt));
  const V3 f_trial = sub3(scale3(xi, hn::Neg(k_t)), scale3(v_t, c_t));
  const V f_max = hn::Mul(mu, n_cap);
  const V f2 = dot3(f_trial, f_trial);
  const M slip = hn::Gt(f2, hn::Mul(f_max, f_max));
  V3 f_t = f_trial;
  if (!hn::AllFalse(d, slip)) {  // else every lane sticks: the slip branch is not selected
    const V3 f_slip = scale3(f_trial, hn::Div(f_max, hn::Sqrt(f2)));
    const V3 xi_slip = zero_unless3(hn::Gt(k_t, zero), scale3(f_slip, hn::Div(hn::Set(d, -1.0), k_t)));
    f_t = select3(slip, f_slip, f_trial);
    xi = select3(slip, xi_slip, xi);
  }

  // CdtRolling::torque (or NoRolling: zero)
  V3 m_r{zero, zero, zero};
  if constexpr (Cdt) {
    const V3 w = sub3(w_rel, scale3(n, dot3(w_rel, n)));
    const V w2 = dot3(w, w);
    const V m = hn::Mul(hn::Mul(mu_roll, hn::Abs(f_el)), r_eff);
    const V wn = hn::Sqrt(w2);
    const M cap = hn::Gt(hn::Mul(hn::Mul(m, iis), dt), wn);
    const M rolls = hn::AndNot(hn::Or(hn::Eq(w2, zero), hn::Eq(mu_roll, zero)), touch);
    // A side that no touching, rolling lane takes is not formed (its division is skipped): the
    // other lanes' torques are zeroed here or at the store.
    if (hn::AllFalse(d, hn::AndNot(cap, rolls))) {  // every such lane at the cap
      m_r = zero_unless3(rolls, scale3(w, hn::Div(hn::Set(d, -1.0), hn::Mul(iis, dt))));
    } else if (hn::AllFalse(d, hn::And(cap, rolls))) {  // none at the cap
      m_r = zero_unless3(rolls, scale3(w, hn::Div(hn::Neg(m), wn)));
    } else {
      const V3 m_cap = scale3(w, hn::Div(hn::Set(d, -1.0), hn::Mul(iis, dt)));
      const V3 m_free = scale3(w, hn::Div(hn::Neg(m), wn));
      m_r = zero_unless3(rolls, select3(cap, m_cap, m_free));
    }
  }

  // Law::evaluate: totals
  const V3 nxf = cross3(n, f_t);
  const V3 f = add3(scale3(n, f_n), f_t);
  const V3 t_i = add3(scale3(nxf, hn::Neg(lever_i)), m_r);
  const V3 t_j = sub3(scale3(nxf, hn::Neg(lever_j)), m_r);  // unused for a wall (lever_j = 0)
  return {f, t_i, t_j, xi};
}

template <bool Cdt>
size_t PairRows(const PairKernelRows& a, size_t begin, size_t end, real_t& max_ratio) {
  const D d;
  const DI di;
  const D32 d32;
  const size_t N = hn::Lanes(d);
  const V zero = hn::Zero(d);
  const V half = hn::Set(d, 0.5);
  const V dt = hn::Set(d, a.dt);
  V vmax = hn::Set(d, max_ratio);
  V per_half[3], per_neg_half[3], per_L[3];
  for (int k = 0; k < 3; ++k) {
    const real_t L = a.dom.hi[k] - a.dom.lo[k];
    per_half[k] = hn::Set(d, 0.5 * L);
    per_neg_half[k] = hn::Set(d, -0.5 * L);
    per_L[k] = hn::Set(d, L);
  }
  const bool one_pair = a.n_materials == 1 || a.uniform_pair >= 0;
  const real_t* pt = a.pair_table;
  const real_t* pt1 = pt + (a.uniform_pair > 0 ? a.uniform_pair * kPairFields : 0);
  size_t r = begin;
  // Whole vectors, and a last one that overlaps its predecessor (put_rows3) where the block holds at
  // least a vector: no row is left to the scalar loop then.
  for (size_t keep = 0; r < end; r += N) {
    if (r + N > end) {
      if (end - begin < N) break;
      keep = r + N - end;
      r = end - N;
    }
    const auto i32 = hn::LoadU(d32, a.i + (r - a.chunk_first));
    const auto j32 = hn::LoadU(d32, a.j + r);
    const auto ii = hn::PromoteTo(di, i32);
    const auto jj = hn::PromoteTo(di, j32);

    // pair_forces: d = x_i - x_j (minimum image), touching unless dist2 >= rs^2 or dist2 == 0
    const index_t* si = a.i + (r - a.chunk_first);
    const index_t* sj = a.j + r;
    const V3 xi_ = load3_at(d, &a.x->x, si, 3, ii);
    const V3 xj_ = load3_at(d, &a.x->x, sj, 3, jj);
    V3 dv = sub3(xi_, xj_);
    if (a.dom.periodic[0]) dv.x = periodic_axis(dv.x, per_half[0], per_neg_half[0], per_L[0]);
    if (a.dom.periodic[1]) dv.y = periodic_axis(dv.y, per_half[1], per_neg_half[1], per_L[1]);
    if (a.dom.periodic[2]) dv.z = periodic_axis(dv.z, per_half[2], per_neg_half[2], per_L[2]);
    const V dist2 = dot3(dv, dv);
    V r_i, r_j, m_i, m_j, ii_i, ii_j;
    if (a.props) {
      const V3 pi = load3_at(d, a.props, si, 3, ii), pj = load3_at(d, a.props, sj, 3, jj);
      r_i = pi.x, m_i = pi.y, ii_i = pi.z;
      r_j = pj.x, m_j = pj.y, ii_j = pj.z;
    } else {
      r_i = hn::GatherIndex(d, a.radius, ii), m_i = hn::GatherIndex(d, a.mass, ii);
      r_j = hn::GatherIndex(d, a.radius, jj), m_j = hn::GatherIndex(d, a.mass, jj);
      ii_i = Cdt ? hn::GatherIndex(d, a.inv_inertia, ii) : zero;
      ii_j = Cdt ? hn::GatherIndex(d, a.inv_inertia, jj) : zero;
    }
    const V rs = hn::Add(r_i, r_j);
    const M touch = hn::Not(hn::Or(hn::Ge(dist2, hn::Mul(rs, rs)), hn::Eq(dist2, zero)));
    if (hn::AllFalse(d, touch)) {
      // As the scalar loop: a row that stopped touching is cleared; the others hold zeros; the
      // torques on i are +0, as in every row that does not touch.
      put_rows3(d, keep, V3{zero, zero, zero}, a.t_i + (r - a.chunk_first));
      for (size_t k = keep; k < N; ++k) {
        if (!a.touching[r + k]) continue;
        a.touching[r + k] = 0;
        a.xi[r + k] = {};
        a.f[r + k] = {};
        a.t_j[r + k] = {};
      }
      continue;
    }

    // contact::pair_geometry
    const V dist = hn::Sqrt(dist2);
    const V3 n = scale3(dv, hn::Div(hn::Set(d, 1.0), dist));
    const V delta = hn::Sub(rs, dist);
    const V lever_i = hn::Sub(r_i, hn::Mul(half, delta));
    const V lever_j = hn::Sub(r_j, hn::Mul(half, delta));
    // contact::effective_radius_mass
    const V ms = hn::Add(m_i, m_j);
    const V inv = hn::Div(hn::Set(d, 1.0), hn::Mul(rs, ms));
    const V r_eff = hn::Mul(hn::Mul(hn::Mul(r_i, r_j), ms), inv);
    const V m_eff = hn::Mul(hn::Mul(hn::Mul(m_i, m_j), rs), inv);
    const V3 w_i = load3_at(d, &a.omega->x, si, 3, ii);
    const V3 w_j = load3_at(d, &a.omega->x, sj, 3, jj);
    const V3 lever_w = add3(scale3(w_i, lever_i), scale3(w_j, lever_j));
    const V3 v_rel = sub3(sub3(load3_at(d, &a.v->x, si, 3, ii), load3_at(d, &a.v->x, sj, 3, jj)), cross3(lever_w, n));

    // the pair's parameters
    Params pp;
    auto& [E, G, gamma, mu, mu_roll, limit] = pp;
    if (one_pair) {
      E = hn::Set(d, pt1[pf_E]);
      G = hn::Set(d, pt1[pf_G]);
      gamma = hn::Set(d, pt1[pf_gamma]);
      mu = hn::Set(d, pt1[pf_mu]);
      mu_roll = hn::Set(d, pt1[pf_mu_roll]);
      limit = hn::Set(d, pt1[pf_limit]);
    } else {
      const auto mi = hn::GatherIndex(d32, a.material, i32);
      const auto mj = hn::GatherIndex(d32, a.material, j32);
      const auto pidx32 = hn::Add(hn::Mul(mi, hn::Set(d32, a.n_materials)), mj);
      const auto pidx = hn::ShiftLeft<3>(hn::PromoteTo(di, pidx32));  // * kPairFields
      static_assert(kPairFields == 8);
      E = hn::GatherIndex(d, pt + pf_E, pidx);
      G = hn::GatherIndex(d, pt + pf_G, pidx);
      gamma = hn::GatherIndex(d, pt + pf_gamma, pidx);
      mu = hn::GatherIndex(d, pt + pf_mu, pidx);
      mu_roll = hn::GatherIndex(d, pt + pf_mu_roll, pidx);
      limit = hn::GatherIndex(d, pt + pf_limit, pidx);
    }

    const V3 xi_in = load_rows3(d, a.xi + r);
    const V iis = Cdt ? hn::Add(ii_i, ii_j) : zero;
    const LawOut o = evaluate_law<Cdt>(d, n, delta, r_eff, m_eff, lever_i, lever_j, v_rel, sub3(w_i, w_j), iis, pp,
                                       xi_in, dt, touch);
    const V3& f = o.f;
    const V3& t_i = o.t_i;
    const V3& t_j = o.t_j;
    const V3& xi = o.xi;

    // Stores: touching rows get the results, the others zeros (what the scalar loop leaves).
    const V3 fo = zero_unless3(touch, f), tio = zero_unless3(touch, t_i), tjo = zero_unless3(touch, t_j);
    const V3 xo = zero_unless3(touch, xi);
    put_rows3(d, keep, fo, a.f + r);
    put_rows3(d, keep, tio, a.t_i + (r - a.chunk_first));
    put_rows3(d, keep, tjo, a.t_j + r);
    put_rows3(d, keep, xo, a.xi + r);
    store_touching(d, touch, a.touching + r, keep);

    // raise_overlap_ratio (contact_forces.cpp): the maximum of delta / min(R_i, R_j) over the
    // touching rows; a NaN ratio leaves it unchanged there too.
    const V r_min = hn::IfThenElse(hn::Lt(r_i, r_j), r_i, r_j);
    vmax = raise_ratio(d, vmax, delta, r_min, touch);
  }
  max_ratio = std::max(max_ratio, hn::GetLane(hn::MaxOfLanes(d, vmax)));
  return r;
}

// Simulation::wall_forces's row loop: Wall::gap (walls/wall.hpp) for plane and cylinder walls,
// contact::wall_geometry, then the same law. A vector with a disk or sphere wall is left to the
// scalar row: the function returns there.
template <bool Cdt>
size_t WallRows(const WallKernelRows& a, size_t begin, size_t end, real_t& max_ratio) {
  const D d;
  const DI di;
  const D32 d32;
  const size_t N = hn::Lanes(d);
  const V zero = hn::Zero(d);
  const V half = hn::Set(d, 0.5);
  const V dt = hn::Set(d, a.dt);
  const V far = hn::Set(d, std::numeric_limits<real_t>::max());
  V vmax = hn::Set(d, max_ratio);
  const real_t* wt = a.wall_table;
  const real_t* pt = a.pair_table;
  size_t r = begin;
  for (size_t keep = 0; r < end; r += N) {  // as PairRows: the last vector may overlap
    if (r + N > end) {
      if (end - begin < N) break;
      keep = r + N - end;
      r = end - N;
    }
    const auto k32 = hn::LoadU(d32, a.p + r);
    const auto w32 = hn::LoadU(d32, a.w + r);
    const auto kk = hn::PromoteTo(di, k32);
    const auto wrow = hn::ShiftLeft<4>(hn::PromoteTo(di, w32));  // * kWallFields
    static_assert(kWallFields == 16);
    const V kind = hn::GatherIndex(d, wt + wf_kind, wrow);
    const auto is_plane = hn::Eq(kind, hn::Set(d, static_cast<real_t>(walls::WallKind::plane)));
    const auto is_cyl = hn::Eq(kind, hn::Set(d, static_cast<real_t>(walls::WallKind::cylinder)));
    if (!hn::AllTrue(d, hn::Or(is_plane, is_cyl))) return r + keep;

    // Wall::gap
    const index_t* sk = a.p + r;
    const int* sw = a.w + r;
    const V3 x = load3_at(d, &a.x->x, sk, 3, kk);
    const V3 props = a.props ? load3_at(d, a.props, sk, 3, kk)
                             : V3{hn::GatherIndex(d, a.radius, kk), hn::GatherIndex(d, a.mass, kk),
                                  Cdt ? hn::GatherIndex(d, a.inv_inertia, kk) : zero};
    const V rad = props.x;
    const auto ww = hn::PromoteTo(di, w32);
    const V3 pnt = load3_at(d, wt + wf_point, sw, kWallFields, ww);
    const V3 nrm = load3_at(d, wt + wf_normal, sw, kWallFields, ww);
    const V3 dx = sub3(x, pnt);
    const V along = dot3(dx, nrm);
    // plane: n = normal, gap = (x - point).normal - r
    const V gap_plane = hn::Sub(along, rad);
    // cylinder: outside its length: n = 0, gap = far; on the axis: n = 0, gap = radius - r;
    // else n = -radial / rho, gap = radius - rho - r
    V3 n = nrm;
    V gap = gap_plane;
    if (!hn::AllFalse(d, is_cyl)) {  // else the cylinder side is not selected in any lane
      static_assert(wf_length == wf_radius + 1);
      const V3 cyl = load3_at(d, wt + wf_radius, sw, kWallFields, ww);  // radius, length (and v_x)
      const V cyl_r = cyl.x, cyl_len = cyl.y;
      const auto outside = hn::Or(hn::Lt(along, zero), hn::Gt(along, cyl_len));
      const V3 radial = sub3(dx, scale3(nrm, along));
      const V rho = hn::Sqrt(dot3(radial, radial));
      const auto on_axis = hn::Eq(rho, zero);
      const V3 n_cyl = zero_unless3(hn::Not(hn::Or(outside, on_axis)), scale3(radial, hn::Div(hn::Set(d, -1.0), rho)));
      const V gap_cyl =
          hn::IfThenElse(outside, far, hn::IfThenElse(on_axis, hn::Sub(cyl_r, rad), hn::Sub(hn::Sub(cyl_r, rho), rad)));
      n = select3(is_plane, nrm, n_cyl);
      gap = hn::IfThenElse(is_plane, gap_plane, gap_cyl);
    }
    const M touch = hn::Not(hn::Or(hn::Ge(gap, zero), hn::Eq(dot3(n, n), zero)));
    if (hn::AllFalse(d, touch)) {
      for (size_t k = keep; k < N; ++k) {  // as the scalar loop (x_c is left as it was)
        if (!a.touching[r + k]) continue;
        a.touching[r + k] = 0;
        a.xi[r + k] = {};
        a.f[r + k] = {};
        a.t[r + k] = {};
        a.overlap[r + k] = 0;
      }
      continue;
    }

    // contact::wall_geometry
    const V delta = hn::Neg(gap);
    const V m_i = props.y;
    const V lever_i = hn::Sub(rad, hn::Mul(half, delta));
    const V3 w_i = load3_at(d, &a.omega->x, sk, 3, kk);
    const V3 v_w = load3_at(d, wt + wf_velocity, sw, kWallFields, ww);
    const V3 v_rel = sub3(sub3(load3_at(d, &a.v->x, sk, 3, kk), v_w), cross3(scale3(w_i, lever_i), n));
    const V iis = Cdt ? props.z : zero;

    // the wall pair's parameters: wall_pairs_[w * n_materials + material], three at a time
    const auto mk = hn::GatherIndex(d32, a.material, k32);
    const auto pidx32 = hn::Add(hn::Mul(w32, hn::Set(d32, a.n_materials)), mk);
    int32_t pslot[hn::MaxLanes(d32)];
    hn::StoreU(pidx32, d32, pslot);
    const auto pidx = hn::PromoteTo(di, pidx32);
    static_assert(pf_G == pf_E + 1 && pf_gamma == pf_E + 2 && pf_mu_roll == pf_mu + 1 && pf_limit == pf_mu + 2);
    const V3 p0 = load3_at(d, pt + pf_E, pslot, kPairFields, pidx);
    const V3 p1 = load3_at(d, pt + pf_mu, pslot, kPairFields, pidx);
    const Params pp{p0.x, p0.y, p0.z, p1.x, p1.y, p1.z};
    const V3 xi_in = load_rows3(d, a.xi + r);
    const LawOut o = evaluate_law<Cdt>(d, n, delta, rad, m_i, lever_i, zero, v_rel, w_i, iis, pp, xi_in, dt, touch);

    const V3 fo = zero_unless3(touch, o.f), to = zero_unless3(touch, o.t_i), xo = zero_unless3(touch, o.xi);
    put_rows3(d, keep, fo, a.f + r);
    put_rows3(d, keep, to, a.t + r);
    put_rows3(d, keep, xo, a.xi + r);
    put_rows3(d, keep, select3(touch, sub3(x, scale3(n, lever_i)), load_rows3(d, a.x_c + r)),
              a.x_c + r);  // x - lever_i n
    put_row(d, keep, hn::IfThenElseZero(touch, delta), a.overlap + r);
    store_touching(d, touch, a.touching + r, keep);
    vmax = raise_ratio(d, vmax, delta, rad, touch);  // r_min = R_i for a wall
  }
  max_ratio = std::max(max_ratio, hn::GetLane(hn::MaxOfLanes(d, vmax)));
  return r;
}

size_t PairRowsCdt(const PairKernelRows& a, size_t begin, size_t end, real_t* max_ratio) {
  return PairRows<true>(a, begin, end, *max_ratio);
}
size_t PairRowsNoRolling(const PairKernelRows& a, size_t begin, size_t end, real_t* max_ratio) {
  return PairRows<false>(a, begin, end, *max_ratio);
}
size_t WallRowsCdt(const WallKernelRows& a, size_t begin, size_t end, real_t* max_ratio) {
  return WallRows<true>(a, begin, end, *max_ratio);
}
size_t WallRowsNoRolling(const WallKernelRows& a, size_t begin, size_t end, real_t* max_ratio) {
  return WallRows<false>(a, begin, end, *max_ratio);
}
const char* TargetNameHere() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace granum::sim
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace granum::sim {

HWY_EXPORT(PairRowsCdt);
HWY_EXPORT(PairRowsNoRolling);
HWY_EXPORT(TargetNameHere);
HWY_EXPORT(WallRowsCdt);
HWY_EXPORT(WallRowsNoRolling);

void fill_simd_wall_table(const std::vector<walls::Wall>& walls, std::vector<real_t>& t) {
  t.assign(walls.size() * kWallFields, 0.0);  // no allocation once the size is reached
  for (std::size_t k = 0; k < walls.size(); ++k) {
    real_t* row = t.data() + k * kWallFields;
    const walls::Wall& w = walls[k];
    row[wf_kind] = static_cast<real_t>(w.kind);
    for (int c = 0; c < 3; ++c) {
      row[wf_point + c] = w.point[c];
      row[wf_normal + c] = w.normal[c];
      row[wf_velocity + c] = w.velocity[c];
    }
    row[wf_radius] = w.radius;
    row[wf_length] = w.length;
  }
}

std::size_t wall_kernel_simd(SimdPairLaw law, const WallKernelRows& rows, std::size_t begin, std::size_t end,
                             real_t& max_ratio) {
  switch (law) {
    case SimdPairLaw::hertz_mindlin_cdt:
      return HWY_DYNAMIC_DISPATCH(WallRowsCdt)(rows, begin, end, &max_ratio);
    case SimdPairLaw::hertz_mindlin_no_rolling:
      return HWY_DYNAMIC_DISPATCH(WallRowsNoRolling)(rows, begin, end, &max_ratio);
    default:
      return begin;
  }
}

std::vector<real_t> simd_pair_table(const std::vector<state::PairParams>& pairs) {
  std::vector<real_t> t(pairs.size() * kPairFields, 0.0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    real_t* row = t.data() + k * kPairFields;
    row[pf_E] = pairs[k].E_eff;
    row[pf_G] = pairs[k].G_eff;
    row[pf_gamma] = pairs[k].gamma;
    row[pf_mu] = pairs[k].mu;
    row[pf_mu_roll] = pairs[k].mu_roll;
    row[pf_limit] = pairs[k].limit_damping ? 1.0 : 0.0;
  }
  return t;
}

std::size_t pair_kernel_simd(SimdPairLaw law, const PairKernelRows& rows, std::size_t begin, std::size_t end,
                             real_t& max_ratio) {
  switch (law) {
    case SimdPairLaw::hertz_mindlin_cdt:
      return HWY_DYNAMIC_DISPATCH(PairRowsCdt)(rows, begin, end, &max_ratio);
    case SimdPairLaw::hertz_mindlin_no_rolling:
      return HWY_DYNAMIC_DISPATCH(PairRowsNoRolling)(rows, begin, end, &max_ratio);
    default:
      return begin;
  }
}

bool simd_enabled() {
  static const bool on = [] {
    const char* s = std::getenv("GRANUM_SIMD");
    if (!s) return true;
    // avx2 or sse4: no wider instruction set than that, to measure or check the narrower kernels
    // on a machine that has a wider one (the dispatch reads the chosen target at every call)
    if (std::strcmp(s, "avx2") == 0) hwy::DisableTargets(HWY_AVX3 | HWY_AVX3_DL);
    if (std::strcmp(s, "sse4") == 0) hwy::DisableTargets(HWY_AVX3 | HWY_AVX3_DL | HWY_AVX2);
    return !(std::strcmp(s, "off") == 0 || std::strcmp(s, "0") == 0);
  }();
  return on;
}

const char* simd_target() { return simd_enabled() ? HWY_DYNAMIC_DISPATCH(TargetNameHere)() : "off"; }

}  // namespace granum::sim
#endif
