// The reader of a [[particles]] block: its source (file, dump, lattice, random), the keys of that
// kind of source, and the sub-tables (lattice, region, cylinder, diameter_distribution); every
// key, range, unit and default comes from the key tables of particles_keys.cpp.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/app/case_keys.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/section_readers.hpp"
#include "granum/core/error.hpp"

namespace granum::app::readers {

namespace {

void require_increasing(const TableReader& r, std::string_view key, const std::vector<real_t>& v, bool strict) {
  for (std::size_t k = 1; k < v.size(); ++k)
    if (strict ? !(v[k] > v[k - 1]) : v[k] < v[k - 1])
      r.fail(key, fmt::format("must {} (element {} does not)", strict ? "increase strictly" : "not decrease", k + 1));
}

const std::vector<std::string> distribution_kinds{"uniform_number", "uniform_volume", "sieve", "mixture"};

const KeyTable& distribution_kind_keys(const std::string& kind) {
  if (kind == "sieve") return distribution_sieve_keys();
  if (kind == "mixture") return distribution_mixture_keys();
  return distribution_uniform_keys();
}

DistributionSpec read_distribution(const TableReader& r) {
  auto all = *r.opt_table("diameter_distribution", {&distribution_keys(), &distribution_uniform_keys(),
                                                    &distribution_sieve_keys(), &distribution_mixture_keys()});
  DistributionSpec d;
  d.kind = all.choice("kind", distribution_kinds);
  const KeyTable& own = distribution_kind_keys(d.kind);
  const std::vector<std::string> own_keys = own.names();
  for (const auto& kind : distribution_kinds)
    for (const auto& k : distribution_kind_keys(kind).names())
      if (all.has(k) && std::find(own_keys.begin(), own_keys.end(), k) == own_keys.end())
        all.fail(k, fmt::format("does not apply to kind = \"{}\", which takes: {}", d.kind, join(own_keys)));
  const TableReader t(all.table(), all.path(), std::vector<const KeyTable*>{&own, &distribution_keys()});
  if (d.kind == "uniform_number" || d.kind == "uniform_volume") {
    d.d_min = t.number("d_min");
    d.d_max = t.number("d_max");
    if (d.d_max < d.d_min) t.fail("d_max", "must not be less than d_min");
  } else if (d.kind == "sieve") {
    if (!t.has("sizes"))
      t.fail_missing("sizes",
                     fmt::format("sieve sizes [{}], increasing, e.g. [0.3e-3, 0.6e-3, 1.18e-3]", t.unit_of("sizes")));
    if (!t.has("passing"))
      t.fail_missing("passing",
                     fmt::format("passing mass fractions [{}] at the sizes, from 0 to 1", t.unit_of("passing")));
    d.sizes = t.number_list("sizes", 2);
    d.passing = t.number_list("passing", 2);
    require_increasing(t, "sizes", d.sizes, true);
    require_increasing(t, "passing", d.passing, false);
    if (d.passing.size() != d.sizes.size())
      t.fail("passing", fmt::format("expected {} values, one per size", d.sizes.size()));
    if (d.passing.front() != 0) t.fail("passing", "must start at 0 (nothing passes the smallest sieve)");
    if (d.passing.back() != 1) t.fail("passing", "must end at 1 (everything passes the largest sieve)");
    d.d_min = d.sizes.front();
    d.d_max = d.sizes.back();
  } else {
    const KeyTable& fk = distribution_fraction_keys();
    const toml::node* n = t.node("fractions");
    if (!n) t.fail_missing("fractions", "[{ d_min = .., d_max = .., mass_share = .. }, ...]");
    const auto* a = n->as_array();
    const std::string each = fmt::format("{{ d_min [{}], d_max [{}], mass_share [{}] }}", fk.at("d_min").unit,
                                         fk.at("d_max").unit, fk.at("mass_share").unit);
    if (!a || a->empty()) t.fail("fractions", "expected a non-empty array of " + each);
    for (std::size_t k = 0; k < a->size(); ++k) {
      const auto* ft = a->get(k)->as_table();
      if (!ft) t.fail("fractions", fmt::format("element {} is not a table {{ d_min, d_max, mass_share }}", k + 1));
      TableReader fr(*ft, fmt::format("{}.fractions[{}]", t.path(), k + 1), fk);
      const real_t lo = fr.number("d_min"), hi = fr.number("d_max");
      if (hi < lo) fr.fail("d_max", "must not be less than d_min");
      d.fr_min.push_back(lo);
      d.fr_max.push_back(hi);
      d.fr_share.push_back(fr.number("mass_share"));
    }
    d.d_min = *std::min_element(d.fr_min.begin(), d.fr_min.end());
    d.d_max = *std::max_element(d.fr_max.begin(), d.fr_max.end());
  }
  d.report_sizes = t.number_list("report_sizes");
  require_increasing(t, "report_sizes", d.report_sizes, true);
  if (d.report_sizes.empty()) {
    if (d.kind == "sieve")
      d.report_sizes = d.sizes;
    else if (d.kind == "mixture") {
      d.report_sizes = d.fr_min;
      d.report_sizes.insert(d.report_sizes.end(), d.fr_max.begin(), d.fr_max.end());
      std::sort(d.report_sizes.begin(), d.report_sizes.end());
      d.report_sizes.erase(std::unique(d.report_sizes.begin(), d.report_sizes.end()), d.report_sizes.end());
    } else {
      for (int k = 0; k <= 4; ++k) d.report_sizes.push_back(d.d_min + (d.d_max - d.d_min) * k / 4);
      d.report_sizes.erase(std::unique(d.report_sizes.begin(), d.report_sizes.end()), d.report_sizes.end());
    }
  }
  return d;
}

void read_size(const TableReader& r, ParticleSourceSpec& s, bool range_allowed) {
  std::vector<std::string> keys{"radius", "diameter"};
  if (range_allowed) keys.insert(keys.end(), {"radius_range", "diameter_range"});
  const int k = r.exactly_one(keys);
  if (k <= 1) {
    const real_t v = r.number(keys[static_cast<std::size_t>(k)]);
    s.r_min = s.r_max = k == 0 ? v : 0.5 * v;
    return;
  }
  const std::string& key = keys[static_cast<std::size_t>(k)];
  const auto* a = r.node(key)->as_array();
  const auto lo = a && a->size() == 2 ? as_real(*a->get(0)) : std::nullopt;
  const auto hi = a && a->size() == 2 ? as_real(*a->get(1)) : std::nullopt;
  if (!lo || !hi || !std::isfinite(*lo) || !std::isfinite(*hi) || !(*lo > 0) || !(*hi >= *lo))
    r.fail(key, fmt::format("expected [min, max] with 0 < min <= max [{}] (sizes drawn uniformly in between)",
                            r.unit_of(key)));
  const real_t f = k == 2 ? 1.0 : 0.5;
  s.r_min = f * *lo;
  s.r_max = f * *hi;
}

void read_lattice(const TableReader& r, ParticleSourceSpec& s) {
  auto l = *r.opt_table("lattice", {&particles_lattice_keys()});
  s.origin = l.vec3("origin");
  s.spacing = l.vec3("spacing");
  for (int a = 0; a < 3; ++a)
    if (!(s.spacing[a] > 0)) l.fail("spacing", fmt::format("expected 3 positive spacings [{}]", l.unit_of("spacing")));
  const Range cr = particles_lattice_keys().at("counts").range;
  const std::string each = fmt::format("[nx, ny, nz], each an integer {}", cr.text());
  const toml::node* cn = l.node("counts");
  if (!cn) l.fail_missing("counts", each);
  const auto* ca = cn->as_array();
  if (!ca || ca->size() != 3) l.fail("counts", "expected " + each);
  for (int a = 0; a < 3; ++a) {
    const auto* i = ca->get(static_cast<std::size_t>(a))->as_integer();
    if (!i || !cr.contains(static_cast<double>(i->get()))) l.fail("counts", "expected " + each);
    s.counts[a] = static_cast<int>(i->get());
  }
  if (static_cast<double>(s.counts[0]) * s.counts[1] * s.counts[2] > 5e7)
    l.fail("counts", "more than 5e7 grains; expected a smaller lattice");
  s.material = r.string("material");
  read_size(r, s, false);
  for (int a = 0; a < 3; ++a)
    if (s.counts[a] > 1 && s.spacing[a] < 2 * s.r_min * (1 - 1e-12))
      l.fail("spacing",
             fmt::format("spacing along {} ({:g} m) is less than the grain diameter ({:g} m): the grains would overlap",
                         "xyz"[a], s.spacing[a], 2 * s.r_min));
  if (auto v = r.opt_vec3("velocity")) s.velocity = *v;
  if (auto w = r.opt_vec3("angular_velocity")) s.angular_velocity = *w;
}

void read_random(const TableReader& r, ParticleSourceSpec& s) {
  auto b = *r.opt_table("random", {&particles_region_keys()});
  s.material = r.string("material");
  if (r.has("diameter_distribution")) {
    r.at_most_one({"radius", "diameter", "radius_range", "diameter_range", "diameter_distribution"});
    s.dist = read_distribution(r);
    s.pour = true;
  } else {
    read_size(r, s, true);
  }
  const int region = b.exactly_one({"lo", "cylinder"});
  if (region == 0) {
    if (!b.has("hi"))
      b.fail_missing("hi", fmt::format("the upper corner [x, y, z] [{}] of the box region", b.unit_of("hi")));
    s.lo = b.vec3("lo");
    s.hi = b.vec3("hi");
    for (int a = 0; a < 3; ++a)
      if (!(s.hi[a] > s.lo[a])) b.fail("hi", fmt::format("must exceed lo along every axis (axis {} is not)", "xyz"[a]));
  } else {
    if (b.has("hi")) b.fail("hi", "applies to a box region (lo, hi), not to a cylinder");
    auto cy = *b.opt_table("cylinder", {&particles_cylinder_keys()});
    const auto c2 = cy.number_list("center", 2);
    if (c2.size() != 2)
      cy.fail(c2.empty() ? "radius" : "center",
              fmt::format("expected center = [x, y] [{}], the axis of the vertical cylinder", cy.unit_of("center")));
    s.cylinder = true;
    s.pour = true;
    s.cyl_radius = cy.number("radius");
    const real_t z0 = cy.number("z_min"), z1 = cy.number("z_max");
    if (!(z1 > z0)) cy.fail("z_max", "must exceed z_min");
    s.cyl_center = Vec3{c2[0], c2[1], z0};
    s.cyl_height = z1 - z0;
    s.lo = Vec3{c2[0] - s.cyl_radius, c2[1] - s.cyl_radius, z0};
    s.hi = Vec3{c2[0] + s.cyl_radius, c2[1] + s.cyl_radius, z1};
  }
  const real_t d_big = s.pour && !s.dist.kind.empty() ? s.dist.d_max : 2 * s.r_max;
  for (int a = 0; a < 3; ++a)
    if (s.hi[a] - s.lo[a] < d_big)
      b.fail(region == 0 ? "hi" : "cylinder",
             fmt::format("the region is narrower along {} ({:g} m) than the largest grain ({:g} m)", "xyz"[a],
                         s.hi[a] - s.lo[a], d_big));
  const int c = r.exactly_one({"count", "volume", "mass"});
  if (c == 0)
    s.count = *r.opt_integer("count");
  else if (c == 1)
    s.volume = r.number("volume");
  else {
    s.mass = r.number("mass");
    s.pour = true;
  }
  if (r.has("batch_every")) {
    s.batch_every = r.number("batch_every");
    s.pour = true;
  }
  s.max_attempts = r.opt_integer("max_attempts").value_or(0);  // 0: the default of a pour or an insertion
  if (s.pour && s.max_attempts > 1000000)
    r.fail("max_attempts", "a pour tries at most 1000000 times per grain and batch");
  if (auto v = r.opt_vec3("velocity")) s.velocity = *v;
  if (auto w = r.opt_vec3("angular_velocity")) s.angular_velocity = *w;
  if (s.pour && s.dist.kind.empty()) {  // radius, diameter or a range: uniform by number
    s.dist.kind = "uniform_number";
    s.dist.d_min = 2 * s.r_min;
    s.dist.d_max = 2 * s.r_max;
    s.dist.report_sizes = {s.dist.d_min, 0.5 * (s.dist.d_min + s.dist.d_max), s.dist.d_max};
    s.dist.report_sizes.erase(std::unique(s.dist.report_sizes.begin(), s.dist.report_sizes.end()),
                              s.dist.report_sizes.end());
  }
  if (s.pour) {
    s.r_min = 0.5 * s.dist.d_min;
    s.r_max = 0.5 * s.dist.d_max;
  }
}

// granule = { ... }: the builder's spec (generate::GranuleSpec); the granule is built by the case
// builder, not here, so that `granum check` stays fast.
void read_granule(const TableReader& r, ParticleSourceSpec& s, std::uint64_t seed) {
  auto g = *r.opt_table("granule", {&particles_granule_spec_keys()});
  s.material = r.string("material");
  s.granule_path = g.path();
  for (const auto& [k, v] : g.table()) s.where_key[std::string(k.str())] = where(v.source());
  generate::GranuleSpec& gs = s.granule;
  gs.diameter = g.number("diameter");
  gs.porosity = g.number_or_default("porosity");
  if (!g.has("primaries") && !g.has("diameter_distribution"))
    g.fail_missing("primaries",
                   "the number of primaries (an integer), or diameter_distribution = { kind = ... }, "
                   "or both");
  if (auto n = g.opt_integer("primaries")) gs.count = static_cast<std::size_t>(*n);
  if (g.has("diameter_distribution")) {
    s.dist = read_distribution(g);
    if (!(s.dist.d_max < gs.diameter))
      g.fail("diameter_distribution",
             fmt::format("its largest primary ({:g} m) must be smaller than the granule's diameter ({:g} m)",
                         s.dist.d_max, gs.diameter));
  }
  if (auto c = g.opt_vec3("center")) s.center = *c;
  gs.seed = g.has("seed") ? static_cast<std::uint64_t>(*g.opt_integer("seed")) : seed;
  gs.gap_tolerance = g.number_or_default("gap_tolerance");
  gs.growth_friction = g.number_or_default("growth_friction");
  gs.overlap_bound = g.number_or_default("overlap_bound");
  gs.max_steps = g.integer_or_default("max_steps");
  gs.strict = g.boolean_or("strict", true);
  if (auto f = g.opt_string("save")) {
    if (f->empty()) g.fail("save", "expected a file name");
    s.save = *f;
  }
}

// The key tables of a source kind, after the [[particles]] table itself.
std::vector<const KeyTable*> kind_tables(SourceKind k) {
  switch (k) {
    case SourceKind::file:
      return {&particles_import_keys()};
    case SourceKind::dump:
      return {&particles_import_keys(), &particles_dump_keys()};
    case SourceKind::lattice:
      return {&particles_grains_keys()};
    case SourceKind::random:
      return {&particles_grains_keys(), &particles_random_keys()};
    case SourceKind::granule:
      return {&particles_granule_keys()};
  }
  return {};
}

}  // namespace

std::vector<const KeyTable*> particles_tables() {
  return {&particles_keys(),        &particles_import_keys(), &particles_dump_keys(),
          &particles_grains_keys(), &particles_random_keys(), &particles_granule_keys()};
}

ParticleSourceSpec read_source(const toml::table& t, const std::string& path, std::uint64_t seed) {
  ParticleSourceSpec s;
  const std::vector<std::string> kinds{"file", "dump", "lattice", "random", "granule"};  // SourceKind's order
  int kind = -1;
  for (std::size_t k = 0; k < kinds.size(); ++k)
    if (t.contains(kinds[k])) {
      if (kind >= 0)
        throw InputError(
            fmt::format("{}: [{}] has both '{}' and '{}'; a [[particles]] block has exactly one source: {}",
                        where(t.source()), path, kinds[static_cast<std::size_t>(kind)], kinds[k], join(kinds)));
      kind = static_cast<int>(k);
    }
  if (kind < 0) {
    // an unknown key may be a misspelt source ("lattise"): let the reader say so
    TableReader probe(t, path, particles_tables());
    throw InputError(
        fmt::format("{}: [{}] needs exactly one particle source: file = \"grains.csv\", dump = \"dump.liggghts\", "
                    "lattice = {{ ... }}, random = {{ ... }} or granule = {{ ... }}",
                    where(t.source()), path));
  }
  s.kind = static_cast<SourceKind>(kind);
  const std::string& source = kinds[static_cast<std::size_t>(kind)];
  std::vector<const KeyTable*> tables{&particles_keys()};
  std::vector<std::string> allowed{source, "stage"};
  for (const KeyTable* k : kind_tables(s.kind)) {
    tables.push_back(k);
    for (const auto& n : k->names()) allowed.push_back(n);
  }
  TableReader r(t, path, tables, allowed);
  s.where = r.here();
  s.stage = r.opt_string("stage").value_or("");
  switch (s.kind) {
    case SourceKind::file:
    case SourceKind::dump: {
      s.path = r.string(source);
      if (s.path.empty()) r.fail(source, "expected a file name");
      s.overlap_tolerance = r.number_or_default("overlap_tolerance");
      s.overlap_tolerance_given = r.has("overlap_tolerance");
      if (s.kind == SourceKind::dump) {
        s.types = r.string_list("types");
        if (s.types.empty())
          r.fail_missing("types", "the material of each dump atom type, e.g. types = [\"glass\"] for type 1");
      }
      break;
    }
    case SourceKind::lattice:
      read_lattice(r, s);
      break;
    case SourceKind::random:
      read_random(r, s);
      break;
    case SourceKind::granule:
      read_granule(r, s, seed);
      break;
  }
  return s;
}

}  // namespace granum::app::readers
