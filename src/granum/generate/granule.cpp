// Granule builder by radius expansion in a sphere wall (granule.hpp has the method and sources).
#include "granum/generate/granule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "granum/core/error.hpp"
#include "granum/generate/insertion.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::generate {

state::Material GranuleSpec::default_material() {
  state::Material m;
  m.name = "primary";
  m.density = 2000;  // [kg/m^3]
  m.E = 1e9;         // only for the Rayleigh-step diagnostics; the linear spring uses k_n
  m.nu = 0.25;
  m.k_n = 1e4;  // [N/m]
  m.e_n = 0.5;
  return m;
}

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& value, const std::string& expected) {
  throw InputError(fmt::format("granule: {} = {}: {}", key, value, expected));
}

void validate(const GranuleSpec& s) {
  auto g = [](real_t v) { return fmt::format("{:g}", v); };
  if (!(s.diameter > 0) || !std::isfinite(s.diameter)) bad("diameter", g(s.diameter), "expected > 0 [m]");
  if (!(s.porosity > 0 && s.porosity < 1)) bad("porosity", g(s.porosity), "expected in (0, 1) [-]");
  if (!s.sizes && s.count < 2) bad("count", std::to_string(s.count), "expected >= 2 primaries, or a size distribution");
  if (s.count > 20000000) bad("count", std::to_string(s.count), "expected <= 2e7 primaries");
  if (!(s.material.density > 0)) bad("material.density", g(s.material.density), "expected > 0 [kg/m^3]");
  if (!(s.material.k_n >= 0)) bad("material.k_n", g(s.material.k_n), "expected >= 0 [N/m] (0: 1e4 N/m)");
  if (!(s.material.e_n > 0 && s.material.e_n <= 1)) bad("material.e_n", g(s.material.e_n), "expected in (0, 1]");
  if (!(s.growth_friction >= 0 && s.growth_friction <= 10))
    bad("growth_friction", g(s.growth_friction), "expected in [0, 10] [-]");
  if (!(s.gap_tolerance >= 0 && s.gap_tolerance <= 1))
    bad("gap_tolerance", g(s.gap_tolerance), "expected in [0, 1] [-]");
  if (!(s.overlap_bound > 0 && s.overlap_bound <= 0.05))
    bad("overlap_bound", g(s.overlap_bound), "expected in (0, 0.05] [-]");
  if (!(s.initial_scale > 0.05 && s.initial_scale <= 1))
    bad("initial_scale", g(s.initial_scale), "expected in (0.05, 1] [-]");
  if (!(s.growth_step > 0 && s.growth_step <= 0.1)) bad("growth_step", g(s.growth_step), "expected in (0, 0.1] [-]");
  if (!(s.local_damping >= 0 && s.local_damping < 1))
    bad("local_damping", g(s.local_damping), "expected in [0, 1) [-]");
  if (!(s.ke_tolerance > 0)) bad("ke_tolerance", g(s.ke_tolerance), "expected > 0 [-]");
  if (s.max_steps < 1) bad("max_steps", std::to_string(s.max_steps), "expected >= 1");
}

// Final diameters [m] for the target solid volume (method step 1).
std::vector<real_t> final_diameters(const GranuleSpec& s) {
  const real_t v_solid = (1 - s.porosity) * pi / 6 * s.diameter * s.diameter * s.diameter;
  std::vector<real_t> d;
  if (!s.sizes)
    d.assign(s.count, s.diameter * std::cbrt((1 - s.porosity) / static_cast<real_t>(s.count)));
  else if (s.count > 0)
    d = draw_count(*s.sizes, s.count, s.seed, 1);
  else {
    const real_t expect = v_solid / (pi / 6 * s.sizes->mean_d3());
    if (expect > 2e7)
      bad("sizes", "(distribution)", fmt::format("about {:.3g} primaries fill the granule; expected <= 2e7", expect));
    d = draw_to_volume(*s.sizes, v_solid, s.seed, 1);
    if (d.size() < 2)
      bad("sizes", "(distribution)", "fewer than 2 primaries fill the granule; expected primaries smaller than D");
  }
  // one common factor so that the solid volume is exact (the distribution's shape is kept)
  real_t v = 0;
  for (real_t x : d) v += pi / 6 * x * x * x;
  const real_t c = std::cbrt(v_solid / v);
  for (real_t& x : d) x *= c;
  return d;
}

// Mean and max overlap / min radius over touching pair and wall rows of the simulation.
struct OverlapStats {
  real_t mean = 0, max = 0;
  std::int64_t n = 0;
};
OverlapStats overlap_stats(const sim::Simulation& sim) {
  OverlapStats o;
  const auto& pc = sim.pair_contacts();
  const auto& wc = sim.wall_contacts();
  const auto& p = sim.particles();
  real_t sum = 0;
  const std::vector<index_t> row_i = pc.first_grains();
  for (std::size_t r = 0; r < pc.size(); ++r) {
    if (!pc.touching[r]) continue;
    const real_t q = sim.pair_overlap(r, row_i[r]) / std::min(p.radius[static_cast<std::size_t>(row_i[r])],
                                                              p.radius[static_cast<std::size_t>(pc.j[r])]);
    sum += q;
    o.max = std::max(o.max, q);
    ++o.n;
  }
  for (std::size_t r = 0; r < wc.size(); ++r) {
    if (!wc.touching[r]) continue;
    const real_t q = wc.overlap[r] / p.radius[static_cast<std::size_t>(wc.p[r])];
    sum += q;
    o.max = std::max(o.max, q);
    ++o.n;
  }
  o.mean = o.n ? sum / static_cast<real_t>(o.n) : 0;
  return o;
}

// The DEM of the build: one material for the primaries, a rigid one for the container.
struct Build {
  const GranuleSpec& spec;
  real_t rc;      // container radius [m]
  real_t k_n;     // [N/m]
  real_t dt = 0;  // [s]
  std::int64_t steps = 0;

  sim::Simulation make(real_t mu) const {
    state::MaterialTable mats;
    state::Material m = spec.material;
    m.k_n = k_n;
    m.mu = mu;
    m.mu_roll = 0;
    m.rigid = false;
    mats.add(m);
    state::Material w;
    w.name = "container";
    w.rigid = true;
    w.density = 1;
    w.E = 1;
    w.e_n = m.e_n;
    w.mu = mu;
    mats.add(w);
    sim::SimulationConfig cfg;
    cfg.law = contact::ContactLawConfig::preset("linear");
    const real_t big = 1.05 * rc;  // the cell list spans the domain: no wider than the container
    cfg.domain.lo = {-big, -big, -big};
    cfg.domain.hi = {big, big, big};
    cfg.gravity = {};
    cfg.dt = dt;
    cfg.local_damping = spec.local_damping;
    cfg.max_overlap = 0.2;
    cfg.parallel_min = spec.parallel_min;
    sim::Simulation s(std::move(mats), cfg);
    walls::Wall c;
    c.name = "container";
    c.kind = walls::WallKind::sphere;
    c.material = 1;
    c.point = {};
    c.radius = rc;
    s.add_wall(c);
    return s;
  }

  // A fresh simulation at friction mu holding the grains of `from` (by id; history dropped).
  sim::Simulation with_friction(const sim::Simulation& from, real_t mu) const {
    sim::Simulation s = make(mu);
    const auto& p = from.particles();
    for (index_t slot : p.by_id()) {
      const auto k = static_cast<std::size_t>(slot);
      state::ParticleInit in;
      in.id = p.id[k];
      in.radius = p.radius[k];
      in.x = p.x[k];
      in.v = p.v[k];
      in.omega = p.omega[k];
      s.add_particle(in);
    }
    return s;
  }

  // Radii r = scale * final (by id), with mass and inertia of solid spheres.
  static void set_radii(sim::Simulation& s, const std::vector<real_t>& final_r, real_t scale, real_t density) {
    auto& p = s.particles();
    for (std::size_t k = 0; k < p.n_owned(); ++k) {
      const real_t r = scale * final_r[static_cast<std::size_t>(p.id[k])];
      const real_t m = density * (4.0 / 3.0) * pi * r * r * r;
      p.radius[k] = r;
      p.mass[k] = m;
      p.inv_mass[k] = 1.0 / m;
      p.inv_inertia[k] = 1.0 / (0.4 * m * r * r);
    }
    s.invalidate_neighbors();
  }

  void run(sim::Simulation& s, std::int64_t n) {
    if (steps + n > spec.max_steps)
      throw InputError(
          fmt::format("granule: max_steps = {}: the build needs more steps; expected a larger max_steps, "
                      "a larger growth_step or a smaller granule",
                      spec.max_steps));
    s.run(n);
    steps += n;
  }
};

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> gap_pairs(const std::vector<Vec3>& x, const std::vector<real_t>& r,
                                                           real_t tol) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (x.empty()) return out;
  real_t r_max = 0;
  for (real_t v : r) r_max = std::max(r_max, v);
  const real_t edge = 2 * r_max * (1 + tol);  // a pair within reach is at most one cell apart
  auto cell = [&](const Vec3& p) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x / edge)),
                                       static_cast<std::int64_t>(std::floor(p.y / edge)),
                                       static_cast<std::int64_t>(std::floor(p.z / edge))};
  };
  auto pack = [](std::int64_t a, std::int64_t b, std::int64_t c) {
    return ((a & 0x1FFFFF) << 42) | ((b & 0x1FFFFF) << 21) | (c & 0x1FFFFF);
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto c = cell(x[k]);
    grid[pack(c[0], c[1], c[2])].push_back(k);
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto c = cell(x[i]);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = grid.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (j <= i) continue;
            const real_t gap = norm(x[i] - x[j]) - r[i] - r[j];
            if (gap <= tol * std::min(r[i], r[j])) out.emplace_back(i, j);
          }
        }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Granule build_granule(const GranuleSpec& spec) {
  validate(spec);
  const auto t0 = std::chrono::steady_clock::now();
  const real_t rc = 0.5 * spec.diameter;
  const std::vector<real_t> d = final_diameters(spec);
  real_t d_max = 0, d_min = d.front();
  for (real_t v : d) d_max = std::max(d_max, v), d_min = std::min(d_min, v);
  if (d_max > rc)
    bad("sizes", "(distribution)",
        fmt::format("the largest primary ({:g} m) is wider than D/2; expected smaller", d_max));

  // 2. random placement at s0 times the final diameters, largest first
  const real_t s0 = spec.initial_scale;
  std::vector<real_t> d0(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) d0[k] = s0 * d[k];
  Region region;
  region.kind = Region::Kind::sphere;
  region.radius = rc;
  std::uint64_t counter = 0;
  const Placed placed = place_random(state::ParticleStore{}, region, d0, 0, spec.seed, 2, counter, 5000);
  if (!placed.left_over.empty())
    bad("initial_scale", fmt::format("{:g}", s0),
        fmt::format("{} of {} primaries found no free place at this scale; expected a smaller initial_scale",
                    placed.left_over.size(), d.size()));
  const std::size_t n = placed.x.size();
  std::vector<real_t> final_r(n);
  for (std::size_t k = 0; k < n; ++k) final_r[k] = 0.5 * placed.diameter[k] / s0;

  Build b{spec, rc, spec.material.k_n > 0 ? spec.material.k_n : 1e4};
  // Linear-spring contact time of the lightest primary, t_c = pi sqrt(m/k_n) (pair: m* = m/2 with
  // k* = k_n/2; wall: m with k_n); 15 steps per contact.
  const real_t m_min = spec.material.density * pi / 6 * d_min * d_min * d_min;
  b.dt = pi * std::sqrt(m_min / b.k_n) / 15;

  real_t mu = spec.growth_friction;
  sim::Simulation s = b.make(mu);
  for (std::size_t k = 0; k < n; ++k) {
    state::ParticleInit in;
    in.id = static_cast<ident_t>(k);
    in.radius = s0 * final_r[k];
    in.x = placed.x[k];
    s.add_particle(in);
  }

  Granule g;
  g.spec = spec;
  const real_t bound = spec.overlap_bound;
  const std::int64_t chunk = 20;
  // Giving up on one increment after this many steps means it jammed: about 10 times the time a
  // disturbance crosses the granule (15 steps per contact time, primaries across the radius).
  const std::int64_t patience =
      std::max<std::int64_t>(300, static_cast<std::int64_t>(10 * 15 * rc / (0.5 * (d_min + d_max))));
  // 5. relaxed at the final radii: translational kinetic energy per primary below ke_tolerance times the elastic
  // energy of a contact at the overlap bound, 0.5 k_n (bound r_min)^2, and mean overlap below bound
  const real_t e_ref = 0.5 * b.k_n * (bound * 0.5 * d_min) * (bound * 0.5 * d_min);
  auto settled = [&](real_t& ov) {
    ov = overlap_stats(s).mean;
    // translational only: without friction a spin is never damped, and it moves no grain
    return ov < bound && s.kinetic_energy() < spec.ke_tolerance * e_ref * static_cast<real_t>(n);
  };
  // A relaxing packing sheds a good part of its overlap each time a disturbance crosses it; one
  // that has shed less than 5 % over the last crossing, after two, is stuck: jammed. Waiting the
  // full patience on every jam cost most of a large build's steps.
  const std::int64_t crossing = std::max<std::int64_t>(chunk, patience / 10 / chunk * chunk);
  // Without friction a jam is final (the target is unreachable), so there the full patience is given.
  auto stalled = [&](std::int64_t used, std::vector<real_t>& at_crossing, real_t now) {
    if (mu == 0 || used % crossing != 0) return false;
    at_crossing.push_back(now);
    const std::size_t k = at_crossing.size();
    return k >= 3 && now > 0.95 * at_crossing[k - 2];
  };
  real_t scale = s0, ov = 0;
  std::vector<real_t> trail;
  for (;;) {
    bool ok = false, stuck = false;
    trail.clear();
    if (scale < 1) {  // 3. one growth increment
      const real_t next = std::min<real_t>(1, scale * (1 + spec.growth_step));
      Build::set_radii(s, final_r, next, spec.material.density);
      for (std::int64_t used = 0; used < patience && !ok && !stuck;) {
        b.run(s, chunk);
        used += chunk;
        ov = overlap_stats(s).mean;
        ok = ov < spec.growth_overlap;
        stuck = !ok && stalled(used, trail, ov);
      }
      if (spec.log)
        spec.log(fmt::format("grow s {:.4f} mean overlap {:.3g} mu {:g} steps {} ({})", next, ov, mu, b.steps,
                             ok ? "relaxed" : "jammed"));
      if (ok) {
        scale = next;
        continue;
      }
    } else {  // 5. the final relaxation
      for (std::int64_t used = 0; used < 10 * patience && !ok && !stuck;) {
        b.run(s, chunk);
        used += chunk;
        ok = settled(ov);
        // the kinetic energy may take long to fade; a mean overlap that no longer falls is a jam
        stuck = !ok && ov >= bound && stalled(used, trail, ov);
      }
      if (spec.log)
        spec.log(fmt::format("final relaxation: mean overlap {:.3g} E_kin {:.3g} J mu {:g} steps {} ({})", ov,
                             s.kinetic_energy(), mu, b.steps, ok ? "relaxed" : "jammed"));
      if (ok) break;
    }
    // 4. jammed at this scale: lower the friction and go on, or report. The solid fraction at
    // which it jammed is that of radii shrunk by half the mean overlap.
    const real_t sj = scale * (1 - 0.5 * ov);
    const real_t phi_jam = 1 - (1 - spec.porosity) * sj * sj * sj;
    if (mu > 0) {
      mu = mu >= 0.02 ? 0.5 * mu : 0;
      ++g.jams;
      if (scale < 1) Build::set_radii(s, final_r, scale, spec.material.density);
      s = b.with_friction(s, mu);
      continue;
    }
    const std::string why = fmt::format(
        "the {} primaries jam without friction at a porosity of about {:.3f}, above the target: the densest packing "
        "this growth reaches in the sphere; expected porosity >= {:.2f}",
        n, phi_jam, phi_jam + 0.005);
    if (spec.strict) bad("porosity", fmt::format("{:g}", spec.porosity), why);
    g.warnings.push_back("porosity not reached: " + why +
                         fmt::format("; the granule stops jammed at a mean overlap of "
                                     "{:.3g} of the radius",
                                     ov));
    if (scale < 1) {
      Build::set_radii(s, final_r, scale, spec.material.density);
      b.run(s, patience);
    }
    break;
  }
  g.final_friction = mu;
  g.steps = b.steps;
  g.dt = b.dt;

  // results, by id
  const auto& p = s.particles();
  g.id.resize(n);
  g.x.resize(n);
  g.radius.resize(n);
  for (index_t slot : p.by_id()) {
    const auto k = static_cast<std::size_t>(slot);
    const auto i = static_cast<std::size_t>(p.id[k]);
    g.id[i] = p.id[k];
    g.x[i] = p.x[k];
    g.radius[i] = p.radius[k];
  }
  real_t v_grains = 0, v_lens = 0, ov_sum = 0;
  std::int64_t ov_n = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v_grains += (4.0 / 3.0) * pi * g.radius[i] * g.radius[i] * g.radius[i];
    const real_t out = norm(g.x[i]) + g.radius[i] - rc;  // overlap with the container
    if (out > 0) {
      const real_t q = out / g.radius[i];
      ov_sum += q, ++ov_n, g.max_overlap = std::max(g.max_overlap, q);
    }
  }
  for (auto [i, j] : gap_pairs(g.x, g.radius, 0)) {
    const real_t dist = norm(g.x[i] - g.x[j]), ri = g.radius[i], rj = g.radius[j];
    const real_t delta = ri + rj - dist;
    if (!(delta > 0)) continue;
    ++g.contacts;
    const real_t q = delta / std::min(ri, rj);
    ov_sum += q, ++ov_n, g.max_overlap = std::max(g.max_overlap, q);
    // lens volume of two overlapping spheres: pi (ri + rj - d)^2 (d^2 + 2 d (ri + rj) - 3 (ri - rj)^2) / (12 d)
    v_lens += pi * delta * delta * (dist * dist + 2 * dist * (ri + rj) - 3 * (ri - rj) * (ri - rj)) / (12 * dist);
  }
  const real_t v_sphere = pi / 6 * spec.diameter * spec.diameter * spec.diameter;
  g.porosity = 1 - v_grains / v_sphere;
  g.porosity_lens_corrected = 1 - (v_grains - v_lens) / v_sphere;
  g.mean_overlap = ov_n ? ov_sum / static_cast<real_t>(ov_n) : 0;
  g.coordination = 2.0 * static_cast<real_t>(g.contacts) / static_cast<real_t>(n);
  const auto bonds = gap_pairs(g.x, g.radius, spec.gap_tolerance);
  g.bond_pairs = static_cast<std::int64_t>(bonds.size());
  g.bond_coordination = 2.0 * static_cast<real_t>(g.bond_pairs) / static_cast<real_t>(n);
  std::vector<char> bonded(n, 0);
  for (auto [i, j] : bonds) bonded[i] = bonded[j] = 1;
  for (char c : bonded) g.isolated += !c;
  g.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // too loose: the growth ended below the jamming point of its friction
  if (static_cast<real_t>(g.isolated) > 0.05 * static_cast<real_t>(n)) {
    const std::string why = fmt::format(
        "{} of {} primaries have no neighbour within the gap tolerance at the end (bond coordination {:.2f}): the "
        "target is looser than the packing jams at growth_friction = {:g}; expected a higher growth_friction, a lower "
        "porosity or a larger gap_tolerance",
        g.isolated, n, g.bond_coordination, spec.growth_friction);
    if (spec.strict) bad("porosity", fmt::format("{:g}", spec.porosity), why);
    g.warnings.push_back(why);
  }
  return g;
}

}  // namespace granum::generate
