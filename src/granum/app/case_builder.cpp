#include "granum/app/case_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "granum/app/bond_section.hpp"
#include "granum/app/initial_overlaps.hpp"
#include "granum/app/particle_insertion.hpp"
#include "granum/app/preflight.hpp"
#include "granum/app/unit_sanity.hpp"
#include "granum/core/error.hpp"
#include "granum/integrate/time_step.hpp"
#include "granum/io/granule_file.hpp"
#include "granum/io/particle_io.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

std::vector<walls::Wall> make_walls(const WallSpec& s, int material) {
  std::vector<walls::Wall> out;
  walls::Wall w;
  w.material = material;
  w.motion = s.motion.motion;
  if (s.type == "box") {
    const char* faces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
    for (int f = 0; f < 6; ++f) {
      if (std::find(s.open.begin(), s.open.end(), faces[f]) != s.open.end()) continue;
      const int a = f / 2;
      const bool hi = f % 2;
      walls::Wall p = w;
      p.name = s.name + "_" + faces[f];
      p.kind = walls::WallKind::plane;
      p.point = hi ? s.hi : s.lo;
      p.normal = Vec3{};
      p.normal[a] = hi ? -1 : 1;  // into the box
      out.push_back(p);
    }
    return out;
  }
  w.name = s.name;
  w.kind = s.type == "plane"    ? walls::WallKind::plane
           : s.type == "disk"   ? walls::WallKind::disk
           : s.type == "sphere" ? walls::WallKind::sphere
                                : walls::WallKind::cylinder;
  w.point = s.point;
  w.normal = s.normal;
  w.radius = s.radius;
  w.length = s.length;
  out.push_back(w);
  return out;
}

namespace {

int find_material(const CaseConfig& c, const std::string& name) {
  for (std::size_t k = 0; k < c.materials.size(); ++k)
    if (c.materials[k].m.name == name) return static_cast<int>(k);
  return -1;
}

// The index of a material the parser has checked; a name it let through (a config built in code)
// is an error here, never index -1 into the material table.
int material_index(const CaseConfig& c, const std::string& name) {
  const int m = find_material(c, name);
  if (m < 0) throw InputError(fmt::format("{}: no [[material]] is named '{}'", c.path, name));
  return m;
}

Domain check_box(const CaseConfig& c) {
  if (c.has_domain) return c.domain;
  Domain d;
  d.lo = Vec3{-1e300, -1e300, -1e300};
  d.hi = Vec3{1e300, 1e300, 1e300};
  return d;
}

// A `file = ...` that is plainly another format, said as such rather than as a bad CSV header:
// binary bytes (a control character other than tab, CR, LF in the first 4 KiB: a checkpoint, an
// image, a compressed file) or a LIGGGHTS/LAMMPS dump. Empty when it may be granum's CSV.
std::string foreign_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  char buf[4096];
  in.read(buf, sizeof buf);
  const std::streamsize n = in.gcount();
  int line = 1;
  for (std::streamsize k = 0; k < n; ++k) {
    const auto b = static_cast<unsigned char>(buf[k]);
    if (b == '\n') ++line;
    if ((b < 0x20 && b != '\t' && b != '\n' && b != '\r') || b == 0x7f)
      return fmt::format(
          "{}:{}: byte {} is 0x{:02x}: a binary file, not a text file; expected granum's particle CSV "
          "(id,radius,material,x,y,z,...) or a granule file (first line '# granum granule 1')",
          path, line, k + 1, b);
  }
  if (std::string(buf, static_cast<std::size_t>(n)).rfind("ITEM: TIMESTEP", 0) == 0)
    return fmt::format(
        "{}:1: a LIGGGHTS/LAMMPS dump, not granum's particle CSV; load it with dump = \"{}\" and "
        "types = [...] (docs/case-file.md)",
        path, path);
  return {};
}

std::vector<io::ImportedParticle> import(const CaseConfig& c, const ParticleSourceSpec& s) {
  if (s.kind == SourceKind::file)
    if (const std::string why = foreign_format(s.path); !why.empty())
      throw InputError(fmt::format("{}\n  (imported by the [[particles]] block at {})", why, s.where));
  std::vector<io::ImportedParticle> ps;
  try {
    // a granule file is read with its header: its version, count and last line are checked
    // (a truncated or edited granule is an error, not fewer primaries)
    if (s.kind == SourceKind::file && is_granule_file(s.path))
      ps = io::read_granule(s.path).primaries;
    else
      ps = s.kind == SourceKind::file ? io::read_particles_csv(s.path) : io::read_liggghts_dump(s.path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}\n  (imported by the [[particles]] block at {})", e.what(), s.where));
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: cannot import particles from '{}': {}", s.where, s.path, e.what()));
  }
  if (ps.empty()) throw InputError(fmt::format("{}: '{}' holds no particles", s.where, s.path));
  for (auto& p : ps) {
    if (s.kind == SourceKind::file) {
      const int m = find_material(c, p.material_name);
      if (m < 0) {
        std::string all;
        for (const auto& mm : c.materials) all += (all.empty() ? "" : ", ") + mm.m.name;
        throw InputError(fmt::format("{}:{}: material '{}' is not defined in the case (defined: {})", s.path, p.line,
                                     p.material_name, all));
      }
      p.init.material = m;
    } else {
      const int type = p.init.material + 1;
      if (type < 1 || type > static_cast<int>(s.types.size()))
        throw InputError(fmt::format(
            "{}:{}: atom type {} has no material; the [[particles]] block at {} maps types 1..{} (types = [...])",
            s.path, p.line, type, s.where, s.types.size()));
      p.init.material = material_index(c, s.types[static_cast<std::size_t>(type - 1)]);
    }
    if (c.materials[static_cast<std::size_t>(p.init.material)].m.rigid)
      throw InputError(fmt::format("{}:{}: grain of rigid material '{}'; a rigid material is for walls only", s.path,
                                   p.line, c.materials[static_cast<std::size_t>(p.init.material)].m.name));
  }
  const real_t tol = overlap_tolerance_of(s);
  const bool granule_default = !s.overlap_tolerance_given && tol != s.overlap_tolerance;
  const std::string rep = io::check_imported(ps, check_box(c), tol);
  if (!rep.empty())
    throw InputError(fmt::format(
        "{}: the particles imported from '{}' are not a valid start:\n{}(overlap_tolerance = {:g}{}; fix the file, or "
        "use a random insertion and let the grains settle)",
        s.where, s.path, rep, tol,
        granule_default ? ", the default of a granule file: 1.5 x its recorded max_overlap, or 0.01 without one" : ""));
  return ps;
}

}  // namespace

bool is_granule_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  return in && std::getline(in, line) && line.rfind("# granum granule", 0) == 0;
}

real_t overlap_tolerance_of(const ParticleSourceSpec& s) {
  if (s.kind != SourceKind::file || s.overlap_tolerance_given || !is_granule_file(s.path)) return s.overlap_tolerance;
  // the file's recorded max_overlap (io::read_granule); a malformed file is reported by the import
  try {
    const real_t m = io::read_granule(s.path).max_overlap;
    if (m >= 0) return std::max<real_t>(1e-6, 1.5 * m);
  } catch (const InputError&) {
  }
  return 10 * generate::GranuleSpec{}.overlap_bound;  // 0.01: the rule of a granule built in the case
}

// Allowed depth of a grain in a wall, as a fraction of its radius. Generated grains (lattice,
// random) get 1e-9 R (rounding); imported grains the source's overlap_tolerance, since a settled
// packing (particles_final.csv) rests on its walls with the small overlap that carries its weight.
real_t wall_tolerance(const ParticleSourceSpec& s) {
  // a granule's primaries rest on its container with the overlaps the builder relaxed
  if (s.kind == SourceKind::granule) return 10 * s.granule.overlap_bound;
  const bool imported = s.kind == SourceKind::file || s.kind == SourceKind::dump;
  return imported ? std::max<real_t>(1e-9, overlap_tolerance_of(s)) : 1e-9;
}

// Grains that lie in a wall leave the wall no room: an error naming both.
void check_room(const CaseConfig& c, const ParticleSourceSpec& s, const std::vector<state::ParticleInit>& ps,
                const sim::Simulation& sim, const std::vector<int>& wall_spec) {
  const real_t tol = wall_tolerance(s);
  // the ids the grains have (or will get: the store numbers id-less grains on from next_id())
  std::vector<ident_t> ids(ps.size());
  ident_t next = sim.particles().next_id();
  for (std::size_t k = 0; k < ps.size(); ++k) {
    ids[k] = ps[k].id >= 0 ? ps[k].id : next;
    next = std::max(next, ids[k] + 1);
  }
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    const walls::Wall& wall = sim.walls()[w];
    std::int64_t bad = 0;
    std::size_t first = 0;
    real_t worst = 0;
    std::string listed;
    for (std::size_t k = 0; k < ps.size(); ++k) {
      Vec3 n;
      const real_t g = wall.gap(ps[k].x, ps[k].radius, n);
      if (g < -tol * ps[k].radius) {
        if (bad == 0 || g < worst) {
          first = k;
          worst = g;
        }
        if (bad < 8) listed += fmt::format("{}{}", bad ? ", " : "", ids[k]);
        ++bad;
      }
    }
    if (!bad) continue;
    const auto& p = ps[first];
    const WallSpec& ws = c.walls[static_cast<std::size_t>(wall_spec[w])];
    throw InputError(fmt::format(
        "{}: {} of {} grains of this [[particles]] block lie in wall '{}' ({}, {}), which leaves them no room (grain "
        "ids {}{}); the worst, grain {} with centre ({:.6g}, {:.6g}, {:.6g}) m and radius {:.4g} m, is {:.4g} m = "
        "{:.3g} R into it (allowed: {:.3g} R{}). Move the grains or the wall (a plane's normal points into the space "
        "the grains may occupy; a cylinder holds grains inside its radius)",
        s.where, bad, ps.size(), wall.name, ws.type, ws.where, listed, bad > 8 ? ", ..." : "", ids[first], p.x.x, p.x.y,
        p.x.z, p.radius, -worst, -worst / p.radius, tol,
        s.kind == SourceKind::file || s.kind == SourceKind::dump ? ", the source's overlap_tolerance" : ""));
  }
  if (c.has_domain) {
    for (const auto& p : ps)
      for (int a = 0; a < 3; ++a) {
        const bool out = c.domain.periodic[a]
                             ? (p.x[a] < c.domain.lo[a] || p.x[a] >= c.domain.hi[a])
                             : (p.x[a] - p.radius < c.domain.lo[a] || p.x[a] + p.radius > c.domain.hi[a]);
        if (out)
          throw InputError(fmt::format(
              "{}: a grain at ({:.6g}, {:.6g}, {:.6g}) m, radius {:.4g} m, is outside [domain] lo..hi along {}",
              s.where, p.x.x, p.x.y, p.x.z, p.radius, "xyz"[a]));
      }
  }
}

namespace {

std::vector<int> wall_spec_of(const CaseConfig& c, const sim::Simulation& sim) {
  std::vector<int> out;
  for (std::size_t k = 0; k < c.walls.size(); ++k) {
    const std::size_t n = make_walls(c.walls[k], 0).size();
    for (std::size_t j = 0; j < n; ++j) out.push_back(static_cast<int>(k));
  }
  out.resize(sim.walls().size(), 0);
  return out;
}

// E[r^3] of r uniform in [a, b] [m^3]
real_t mean_cube(real_t a, real_t b) { return b > a ? (b * b * b * b - a * a * a * a) / (4 * (b - a)) : a * a * a; }

real_t granule_r_min(const CaseConfig& c, std::size_t k, GranuleCache& cache);  // below
void check_granule_walls(const CaseConfig& c, const ParticleSourceSpec& s);     // below

// Rayleigh step of the smallest grain of a source [s]; for a file or dump, `imported` its grains
// and `bond_dt` the smallest bond time scale among them (with [bonds]; bond_section.hpp) [s].
real_t source_rayleigh(const CaseConfig& c, std::size_t k, GranuleCache& cache, std::int64_t& imported,
                       real_t& bond_dt) {
  const ParticleSourceSpec& s = c.sources[k];
  auto step = [&](real_t r, int m) {
    const state::Material& mm = c.materials[static_cast<std::size_t>(m)].m;
    return integrate::rayleigh_step(r, mm.density, mm.shear_modulus(), mm.nu);
  };
  if (s.kind == SourceKind::lattice || s.kind == SourceKind::random)
    return step(s.r_min, material_index(c, s.material));
  if (s.kind == SourceKind::granule) return step(granule_r_min(c, k, cache), material_index(c, s.material));
  real_t best = std::numeric_limits<real_t>::max();
  const auto ps = import(c, s);
  imported = static_cast<std::int64_t>(ps.size());
  for (const auto& p : ps) {
    best = std::min(best, step(p.init.radius, p.init.material));
    if (c.bonds)
      bond_dt = std::min(bond_dt, bond_step(c.bonds->params, p.init.radius,
                                            c.materials[static_cast<std::size_t>(p.init.material)].m.density));
  }
  return best;
}

void add_walls(const CaseConfig& c, BuiltCase& b) {
  for (std::size_t k = 0; k < c.walls.size(); ++k) {
    for (const auto& w : make_walls(c.walls[k], material_index(c, c.walls[k].material))) {
      const int idx = b.sim->add_wall(w);
      b.walls[w.name].push_back(idx);
      if (w.name != c.walls[k].name) b.walls[c.walls[k].name].push_back(idx);
      b.wall_spec.push_back(static_cast<int>(k));
    }
  }
}

// The builder's InputError ("granule: KEY = VALUE: why") at the key of the case file.
[[noreturn]] void granule_error(const ParticleSourceSpec& s, const std::string& what) {
  std::string msg = what.rfind("granule: ", 0) == 0 ? what.substr(9) : what;
  std::string key = msg.substr(0, msg.find(' '));
  const std::string spec_key = key;
  if (key == "count") key = "primaries";
  if (key == "sizes") key = "diameter_distribution";
  if (key != spec_key) msg = key + msg.substr(spec_key.size());
  const auto it = s.where_key.find(key);
  const std::string at = it != s.where_key.end() ? it->second : s.where;
  throw InputError(fmt::format("{}: {}.{}", at, s.granule_path, msg));
}

}  // namespace

real_t planned_granule_r_min(const ParticleSourceSpec& s) {
  const generate::GranuleSpec& g = s.granule;
  if (s.dist.kind.empty()) return 0.5 * g.diameter * std::cbrt((1 - g.porosity) / static_cast<real_t>(g.count));
  if (g.count == 0) return 0.5 * s.dist.d_min;
  const real_t v_solid = (1 - g.porosity) * g.diameter * g.diameter * g.diameter;  // x pi/6
  return 0.5 * s.dist.d_min * std::cbrt(v_solid / (static_cast<real_t>(g.count) * make_distribution(s.dist).mean_d3()));
}

namespace {

// Smallest primary radius of a granule source: the built granule's, or (not built: granum check)
// planned_granule_r_min [m].
real_t granule_r_min(const CaseConfig& c, std::size_t k, GranuleCache& cache) {
  if (cache.build) {
    const auto& r = granule_of(c, k, cache).radius;
    return *std::min_element(r.begin(), r.end());
  }
  return planned_granule_r_min(c.sources[k]);
}

// A wall that cuts a granule's container sphere (centre, D/2) by more than one primary radius
// would hold the granule's outer primaries inside it: the builder packs them against the
// container, so at that depth some of them lie in the wall. Refused before the build (which takes
// seconds to minutes), for `granum check` too, which does not build; a shallower cut is left to
// the exact check of the built primaries (check_room) in `granum run`.
void check_granule_walls(const CaseConfig& c, const ParticleSourceSpec& s) {
  if (!s.stage.empty()) return;  // the walls may have moved by then
  const real_t R = 0.5 * s.granule.diameter, r = planned_granule_r_min(s);
  for (const auto& ws : c.walls)
    for (const auto& w : make_walls(ws, 0)) {
      Vec3 n;
      const real_t gap = w.gap(s.center, R, n);
      if (!(gap < -r)) continue;
      const auto it = s.where_key.find("center");
      throw InputError(fmt::format(
          "{}: {}.center = [{:g}, {:g}, {:g}]: wall '{}' ({}, {}) cuts the granule's sphere (D = {:g} m) by {:.4g} m, "
          "more than a primary radius ({:.4g} m): the granule's outer primaries would start inside the wall{}. Move "
          "the granule's center or the wall",
          it != s.where_key.end() ? it->second : s.where, s.granule_path, s.center.x, s.center.y, s.center.z, w.name,
          ws.type, ws.where, s.granule.diameter, -gap, r,
          std::any_of(c.lab_tests.begin(), c.lab_tests.end(), [](const auto& l) { return l->section() == "crush"; })
              ? " (a [crush] plate must start outside the granule)"
              : ""));
    }
}

// Primaries of a granule source (built, or not built: none), planned count when not built.
std::int64_t granule_count(const CaseConfig& c, std::size_t k, GranuleCache& cache) {
  const ParticleSourceSpec& s = c.sources[k];
  if (cache.build) return static_cast<std::int64_t>(granule_of(c, k, cache).x.size());
  if (s.granule.count > 0 || s.dist.kind.empty()) return static_cast<std::int64_t>(s.granule.count);
  const real_t d = s.granule.diameter;
  return std::llround((1 - s.granule.porosity) * d * d * d / make_distribution(s.dist).mean_d3());
}

}  // namespace

const generate::Granule& granule_of(const CaseConfig& c, std::size_t k, GranuleCache& cache) {
  if (auto it = cache.built.find(k); it != cache.built.end()) return it->second;
  const ParticleSourceSpec& s = c.sources[k];
  generate::GranuleSpec spec = s.granule;
  if (!s.dist.kind.empty()) spec.sizes = make_distribution(s.dist);
  // a large build takes minutes: its progress goes to stderr, as the stages' does
  if (cache.log)
    spec.log = [where = s.where](const std::string& line) {
      std::fprintf(stderr, "[granule %s] %s\n", where.c_str(), line.c_str());
    };
  generate::Granule g;
  try {
    g = generate::build_granule(spec);
  } catch (const InputError& e) {
    granule_error(s, e.what());
  }
  std::string saved;
  if (!s.save.empty() && cache.save) {
    try {
      io::write_granule(s.save, g, s.material);
    } catch (const std::exception& e) {
      const auto it = s.where_key.find("save");
      throw InputError(fmt::format("{}: {}.save: cannot write the granule file '{}': {}",
                                   it != s.where_key.end() ? it->second : s.where, s.granule_path, s.save, e.what()));
    }
    saved = fmt::format("; saved to {}", s.save);
  }
  cache.events.emplace_back(
      "granule",
      fmt::format("{}: built a granule of {} primaries, D = {:.6g} m: porosity {:.6f} (target {:.6g}, lens-corrected "
                  "{:.6f}), coordination {:.4g} touching, {} bond pairs within gap {:.3g} (coordination {:.4g}), {} "
                  "isolated, mean/max overlap {:.3g}/{:.3g} R, {} jams (final friction {:.3g}), {} steps, {:.3g} s{}",
                  s.where, g.x.size(), spec.diameter, g.porosity, spec.porosity, g.porosity_lens_corrected,
                  g.coordination, g.bond_pairs, spec.gap_tolerance, g.bond_coordination, g.isolated, g.mean_overlap,
                  g.max_overlap, g.jams, g.final_friction, g.steps, g.wall_time, saved));
  for (const auto& w : g.warnings) cache.events.emplace_back("warning", fmt::format("{}: granule: {}", s.where, w));
  return cache.built.emplace(k, std::move(g)).first->second;
}

std::int64_t insert_sources(const CaseConfig& c, sim::Simulation& sim, const std::string& stage,
                            GranuleCache& granules) {
  const std::vector<int> wall_spec = wall_spec_of(c, sim);
  std::int64_t added = 0;
  const std::size_t first_new = sim.particles().n_owned();
  std::vector<GrainOrigin> origin;  // per added grain, in slot order
  for (std::size_t k = 0; k < c.sources.size(); ++k) {
    const ParticleSourceSpec& s = c.sources[k];
    if (s.stage != stage || s.pour) continue;  // pours are run by the runner, in batches
    std::vector<state::ParticleInit> ps;
    std::vector<int> lines;
    if (s.kind == SourceKind::granule) {
      if (!granules.build) continue;
      const generate::Granule& g = granule_of(c, k, granules);
      const int m = material_index(c, s.material);
      ps.reserve(g.x.size());
      for (std::size_t j = 0; j < g.x.size(); ++j) {
        state::ParticleInit p;
        p.radius = g.radius[j];
        p.material = m;
        p.x = g.x[j] + s.center;
        ps.push_back(p);
      }
    } else if (s.kind == SourceKind::lattice) {
      ps = lattice_particles(s, material_index(c, s.material));
    } else if (s.kind == SourceKind::random) {
      // one stream per source, so that adding a source leaves the others' grains unchanged
      const auto r = random_particles(s, material_index(c, s.material), sim, c.simulation.seed, source_stream(k));
      if (!r.complete) {
        const real_t region = (s.hi.x - s.lo.x) * (s.hi.y - s.lo.y) * (s.hi.z - s.lo.z);
        real_t vol = 0;
        for (const auto& g : r.grains) vol += (4.0 / 3.0) * pi * g.radius * g.radius * g.radius;
        throw InputError(
            fmt::format("{}: random insertion placed only {} grains ({} requested) in the region after {} attempts: "
                        "solid fraction reached {:.3f} "
                        "of the region. Random insertion jams near 0.3; enlarge the region (e.g. pour from a taller "
                        "one), lower count/volume, or "
                        "insert in several stages",
                        s.where, r.grains.size(),
                        s.count > 0 ? fmt::format("{}", s.count) : fmt::format("volume {:g} m^3", s.volume), r.attempts,
                        vol / region));
      }
      ps = r.grains;
    } else {
      for (const auto& p : import(c, s)) {
        ps.push_back(p.init);
        lines.push_back(p.line);
      }
    }
    check_room(c, s, ps, sim, wall_spec);
    try {
      for (const auto& p : ps) sim.add_particle(p);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: {}", s.where, e.what()));
    }
    for (std::size_t j = 0; j < ps.size(); ++j)
      origin.push_back({static_cast<int>(k), j < lines.size() ? lines[j] : 0});
    added += static_cast<std::int64_t>(ps.size());
  }
  // across all sources of this stage and the grains already in: once, with the import rule
  check_initial_overlaps(c, sim, first_new, origin, stage);
  return added;
}

namespace {
// A periodic axis must be longer than twice the interaction range 2 R_max + skin, else a pair would
// meet through two of its images (neighbor/neighbor_list.hpp): refused here with the keys rather
// than at a step. The range is bounded over the run: R_max over the grains placed and the pours'
// largest sizes; the default skin (0.2 R_min, Simulation::prepare) is largest at the first step,
// which sees the grains placed alone (pours come later and only lower R_min), or, with pours alone,
// at most 0.2 of their largest radius.
void check_periodic_length(const CaseConfig& c, const sim::Simulation& sim) {
  if (!c.has_domain || !c.domain.any_periodic()) return;
  real_t r_max = 0, r_min_placed = std::numeric_limits<real_t>::max(), r_max_poured = 0;
  const auto& p = sim.particles();
  for (std::size_t k = 0; k < p.n_owned(); ++k) {
    r_max = std::max(r_max, p.radius[k]);
    r_min_placed = std::min(r_min_placed, p.radius[k]);
  }
  for (const auto& s : c.sources)
    if (s.pour) r_max_poured = std::max(r_max_poured, make_distribution(s.dist).d_max() / 2);
  r_max = std::max(r_max, r_max_poured);
  if (!(r_max > 0)) return;
  const real_t skin = c.simulation.skin > 0 ? c.simulation.skin : 0.2 * (p.n_owned() > 0 ? r_min_placed : r_max_poured);
  const real_t range = 2 * r_max + skin;
  for (int a = 0; a < 3; ++a)
    if (c.domain.periodic[a] && c.domain.length(a) < 2 * range)
      throw InputError(fmt::format(
          "{}: [domain] is periodic along {}, but hi - lo = {:.6g} m there is shorter than twice the interaction "
          "range, 2 (2 R_max + skin) = {:.6g} m (largest grain radius R_max = {:.4g} m, skin = {:.4g} m): a pair "
          "would meet through two of its periodic images. Expected hi - lo >= {:.6g} m along {}, or periodic = false "
          "along it",
          c.where_domain, "xyz"[a], c.domain.length(a), 2 * range, r_max, skin, 2 * range, "xyz"[a]));
}
}  // namespace

BuiltCase build_case(const CaseConfig& c, const BuildOptions& opt) {
  BuiltCase b;
  state::MaterialTable mats;
  for (const auto& m : c.materials) mats.add(m.m);
  for (const auto& p : c.pairs) mats.set_override(p.o);

  // The time step comes first: the engine needs it to exist.
  if (!opt.particles) {
    // a restart: the checkpoint brings dt (and the runner state dt_R); imported files need not exist
    sim::SimulationConfig cfg;
    cfg.law = c.law;
    cfg.domain = c.domain;
    cfg.gravity = c.simulation.gravity;
    cfg.dt = 1;
    cfg.skin = c.simulation.skin;
    cfg.local_damping = c.simulation.local_damping;
    cfg.max_overlap = c.simulation.max_overlap;
    b.sim = std::make_unique<sim::Simulation>(std::move(mats), cfg);
    add_walls(c, b);
    return b;
  }
  b.warnings = unit_warnings(c);  // first: a unit slip is the likely cause of what follows
  b.dt_rayleigh = std::numeric_limits<real_t>::max();
  real_t dt_bond = std::numeric_limits<real_t>::max();  // [bonds] (bond_section.hpp)
  b.granules.build = opt.granules;
  b.granules.log = opt.granule_log;
  b.granules.save = opt.granule_save;
  for (const auto& s : c.sources)
    if (s.kind == SourceKind::granule) check_granule_walls(c, s);
  for (std::size_t k = 0; k < c.sources.size(); ++k) {
    const ParticleSourceSpec& s = c.sources[k];
    // requests that cannot be placed are refused before any work (initial_overlaps.hpp)
    if (s.pour)
      check_source_bounded(s, pi / 6 * make_distribution(s.dist).mean_d3());
    else if (s.kind == SourceKind::random)
      check_source_bounded(s, (4.0 / 3.0) * pi * mean_cube(s.r_min, s.r_max));
    std::int64_t imported = 0;
    b.dt_rayleigh = std::min(b.dt_rayleigh, source_rayleigh(c, k, b.granules, imported, dt_bond));
    b.planned_particles += imported;
    if (c.bonds && (s.kind == SourceKind::lattice || s.kind == SourceKind::random || s.kind == SourceKind::granule))
      dt_bond = std::min(
          dt_bond, bond_step(c.bonds->params, s.kind == SourceKind::granule ? granule_r_min(c, k, b.granules) : s.r_min,
                             c.materials[static_cast<std::size_t>(material_index(c, s.material))].m.density));
    if (s.kind == SourceKind::granule)
      b.planned_particles += granule_count(c, k, b.granules);
    else if (s.kind == SourceKind::lattice)
      b.planned_particles += static_cast<std::int64_t>(s.counts[0]) * s.counts[1] * s.counts[2];
    else if (s.pour)
      b.planned_particles +=
          s.count > 0
              ? s.count
              : static_cast<std::int64_t>(std::llround(s.volume / (pi / 6 * make_distribution(s.dist).mean_d3())));
    else if (s.kind == SourceKind::random)
      b.planned_particles += s.count > 0 ? s.count
                                         : static_cast<std::int64_t>(std::ceil(
                                               s.volume / ((4.0 / 3.0) * pi * std::pow(0.5 * (s.r_min + s.r_max), 3))));
  }
  const SimulationSpec& ss = c.simulation;
  b.dt = ss.dt ? *ss.dt : *ss.dt_rayleigh_fraction * b.dt_rayleigh;
  const real_t ratio = b.dt / b.dt_rayleigh;
  if (ratio > 1)
    throw InputError(with_unit_note(
        fmt::format("{}: simulation.dt = {:.4g} s exceeds the Rayleigh step of the smallest grain, dt_R = {:.4g} s "
                    "(dt/dt_R = {:.3g}); the integration would be unstable. Expected dt <= 0.3 dt_R = {:.4g} s",
                    ss.where_dt, b.dt, b.dt_rayleigh, ratio, 0.3 * b.dt_rayleigh),
        b.warnings));
  if (ratio > 0.3)
    b.warnings.push_back(fmt::format(
        "{}: dt = {:.4g} s is {:.3g} of the Rayleigh step dt_R = {:.4g} s; practice is 0.1-0.3 dt_R, above that "
        "dense packings may blow up",
        ss.where_dt, b.dt, ratio, b.dt_rayleigh));
  if (b.dt > 0.3 * dt_bond)
    b.warnings.push_back(fmt::format(
        "{}: dt = {:.4g} s is {:.3g} of the bonds' time scale sqrt(m / (kb_n A)) = {:.4g} s of the smallest grain "
        "([bonds] normal_stiffness); above 0.3 of it bonded grains may blow up",
        ss.where_dt, b.dt, b.dt / dt_bond, dt_bond));

  sim::SimulationConfig cfg;
  cfg.law = c.law;
  cfg.domain = c.domain;
  cfg.gravity = ss.gravity;
  cfg.dt = b.dt;
  cfg.skin = ss.skin;
  cfg.local_damping = ss.local_damping;
  cfg.max_overlap = ss.max_overlap;
  b.sim = std::make_unique<sim::Simulation>(std::move(mats), cfg);
  add_walls(c, b);
  insert_sources(c, *b.sim, "", b.granules);
  check_periodic_length(c, *b.sim);
  for (auto& w : check_end_conditions(c, b)) b.warnings.push_back(std::move(w));
  return b;
}

}  // namespace granum::app
