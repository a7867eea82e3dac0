// Bond table: one row per parallel bond (contact/bond/parallel_bond.hpp), structure of arrays,
// keyed by the id pair (id_i < id_j) like the contact rows (ARCHITECTURE.md). Rows are sorted by
// key at creation and never re-created; a broken bond stays in the table with intact = 0, its
// break step and mode, so counts and outputs do not depend on compaction. Slots are resolved
// from the ids after every store reorder or rebuild (Simulation::rebuild), and each grain gathers
// its bond rows in partner-id order, so sums are bitwise independent of the thread count.
//
// Strengths are drawn once per bond at creation, from the counter-based hash of (case seed,
// stream, id_i, id_j, draw index) (core/rng.hpp): the draw depends on the pair only, not on the
// thread count, store order or creation order.
//   constant: x = mean
//   normal:   x = mean + sd N(0,1) (Box-Muller), redrawn while x <= 0 (at most 64 tries, then
//             mean), so a strength is always positive
//   weibull:  x = scale (-ln(1 - u))^(1/m), scale = mean / Gamma(1 + 1/m), so the mean is `mean`
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "granum/contact/bond/parallel_bond.hpp"
#include "granum/core/rng.hpp"

namespace granum::sim {

enum class StrengthKind : std::uint8_t { constant = 0, normal = 1, weibull = 2 };

struct StrengthDistribution {
  StrengthKind kind = StrengthKind::constant;
  real_t mean = 0;    // [Pa], > 0 (+inf: never breaks)
  real_t spread = 0;  // normal: standard deviation [Pa], >= 0; weibull: shape modulus m [-], > 0
};

struct BondParams {
  real_t kn = 0;                        // normal stiffness per unit area kb_n [Pa/m], > 0
  real_t ks = 0;                        // shear stiffness per unit area kb_s [Pa/m], > 0
  real_t lambda = 1;                    // radius multiplier [-], > 0: Rb = lambda min(R_i, R_j)
  StrengthDistribution tensile, shear;  // sigma_c, tau_c [Pa]
  contact::bond::Criterion criterion = contact::bond::Criterion::tension_shear;
  std::uint64_t seed = 0;  // the case seed
};

// Throws std::invalid_argument naming the parameter, its value and what is expected.
inline void validate(const BondParams& p) {
  auto bad = [](const std::string& what, real_t v, const std::string& expect) {
    throw std::invalid_argument("bond parameter " + what + " = " + std::to_string(v) + ": expected " + expect);
  };
  if (!(p.kn > 0) || !std::isfinite(p.kn)) bad("normal_stiffness", p.kn, "a finite value > 0 [Pa/m]");
  if (!(p.ks > 0) || !std::isfinite(p.ks)) bad("shear_stiffness", p.ks, "a finite value > 0 [Pa/m]");
  if (!(p.lambda > 0) || !std::isfinite(p.lambda)) bad("radius_multiplier", p.lambda, "a finite value > 0");
  auto check = [&](const StrengthDistribution& d, const std::string& name) {
    if (!(d.mean > 0)) bad(name, d.mean, "a value > 0 [Pa] (inf: unbreakable)");
    if (d.kind == StrengthKind::normal && (!(d.spread >= 0) || !std::isfinite(d.spread)))
      bad(name + " standard deviation", d.spread, "a finite value >= 0 [Pa]");
    if (d.kind == StrengthKind::weibull && (!(d.spread > 0) || !std::isfinite(d.spread)))
      bad(name + " Weibull shape", d.spread, "a finite value > 0");
    if (d.kind != StrengthKind::constant && !std::isfinite(d.mean))
      bad(name, d.mean, "a finite mean for a normal or Weibull distribution [Pa]");
  };
  check(p.tensile, "tensile_strength");
  check(p.shear, "shear_strength");
}

// The strength of the bond (id_i, id_j) from distribution d; stream separates tensile and shear.
inline real_t draw_strength(const StrengthDistribution& d, std::uint64_t seed, std::uint64_t stream, ident_t id_i,
                            ident_t id_j) {
  const std::uint64_t s = hash3(seed, stream, static_cast<std::uint64_t>(id_i));
  const auto pair = static_cast<std::uint64_t>(id_j);
  switch (d.kind) {
    case StrengthKind::constant:
      return d.mean;
    case StrengthKind::normal:
      for (std::uint64_t k = 0; k < 64; ++k) {
        const real_t u1 = 1.0 - uniform01(s, pair, 2 * k), u2 = uniform01(s, pair, 2 * k + 1);
        const real_t x = d.mean + d.spread * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * pi * u2);
        if (x > 0) return x;
      }
      return d.mean;
    case StrengthKind::weibull: {
      const real_t scale = d.mean / std::tgamma(1.0 + 1.0 / d.spread);
      const real_t u = uniform01(s, pair, 0);
      return scale * std::pow(-std::log1p(-u), 1.0 / d.spread);
    }
  }
  return d.mean;
}

inline constexpr std::uint64_t kTensileStream = 0x626f6e6474656e73ULL;  // "bondtens"
inline constexpr std::uint64_t kShearStream = 0x626f6e6473686561ULL;    // "bondshea"

struct BondTable {
  std::vector<index_t> i, j;  // slots, re-resolved at every rebuild; -1 when a grain is gone
  std::vector<ident_t> id_i, id_j;
  std::vector<real_t> kn, ks, rb;             // [Pa/m], [Pa/m], bond radius [m]
  std::vector<real_t> sigma_c, tau_c;         // strengths [Pa]
  std::vector<std::uint8_t> criterion;        // contact::bond::Criterion
  std::vector<contact::bond::BondLoad> load;  // Fn, Fs, Mn, Ms and the last normal
  std::vector<std::uint8_t> intact;
  std::vector<std::uint8_t> mode;        // contact::bond::BreakMode
  std::vector<std::int64_t> break_step;  // step at which it broke, -1 while intact
  std::vector<Vec3> f, t_i, t_j;         // force on i [N], torques [N m] of this step
  // Gather lists: rows of slot s are refs[start[s] .. start[s+1]), each (row << 1 | is_j), sorted
  // by partner id.
  std::vector<std::int64_t> start, refs;

  std::size_t size() const { return id_i.size(); }
  void push_back(ident_t a, ident_t b, real_t kn_, real_t ks_, real_t rb_, real_t sc, real_t tc,
                 contact::bond::Criterion c) {
    i.push_back(-1);
    j.push_back(-1);
    id_i.push_back(a);
    id_j.push_back(b);
    kn.push_back(kn_);
    ks.push_back(ks_);
    rb.push_back(rb_);
    sigma_c.push_back(sc);
    tau_c.push_back(tc);
    criterion.push_back(static_cast<std::uint8_t>(c));
    load.push_back({});
    intact.push_back(1);
    mode.push_back(0);
    break_step.push_back(-1);
    f.push_back({});
    t_i.push_back({});
    t_j.push_back({});
  }
};

// One bond row as a whole, to send to another rank with its grains (sim/decomposition.cpp).
struct BondRecord {
  ident_t id_i = -1, id_j = -1;
  real_t kn = 0, ks = 0, rb = 0, sigma_c = 0, tau_c = 0;
  contact::bond::BondLoad load;
  Vec3 f, t_i, t_j;
  std::int64_t break_step = -1;
  std::uint8_t criterion = 0, intact = 1, mode = 0;
};

inline BondRecord record(const BondTable& t, std::size_t r) {
  return {t.id_i[r], t.id_j[r], t.kn[r],  t.ks[r],         t.rb[r],        t.sigma_c[r], t.tau_c[r], t.load[r],
          t.f[r],    t.t_i[r],  t.t_j[r], t.break_step[r], t.criterion[r], t.intact[r],  t.mode[r]};
}

inline void push_record(BondTable& t, const BondRecord& b) {
  t.push_back(b.id_i, b.id_j, b.kn, b.ks, b.rb, b.sigma_c, b.tau_c, static_cast<contact::bond::Criterion>(b.criterion));
  t.load.back() = b.load;
  t.f.back() = b.f;
  t.t_i.back() = b.t_i;
  t.t_j.back() = b.t_j;
  t.break_step.back() = b.break_step;
  t.intact.back() = b.intact;
  t.mode.back() = b.mode;
}

// The rows in order of their key (id_i, id_j), the order of one creation; flags (one per row, or
// empty) follow their rows.
inline void sort_by_key(BondTable& t, std::vector<std::uint8_t>& flags) {
  std::vector<std::size_t> order(t.size());
  for (std::size_t r = 0; r < order.size(); ++r) order[r] = r;
  auto key_less = [&](std::size_t a, std::size_t b) {
    return t.id_i[a] != t.id_i[b] ? t.id_i[a] < t.id_i[b] : t.id_j[a] < t.id_j[b];
  };
  if (std::is_sorted(order.begin(), order.end(), key_less)) return;
  std::sort(order.begin(), order.end(), key_less);
  BondTable sorted;
  std::vector<std::uint8_t> f;
  for (std::size_t r : order) {
    push_record(sorted, record(t, r));
    if (!flags.empty()) f.push_back(flags[r]);
  }
  t = std::move(sorted);
  flags.swap(f);
}

// Broken bonds by mode.
struct BondCounts {
  std::int64_t intact = 0, tension = 0, shear = 0, removed = 0;
};

}  // namespace granum::sim
