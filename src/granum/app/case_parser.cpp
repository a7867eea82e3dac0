#include "granum/app/case_parser.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "granum/app/toml_reader.hpp"
#include "granum/core/error.hpp"

namespace granum::app {

std::string to_string(EndKind k) {
  switch (k) {
    case EndKind::time: return "time";
    case EndKind::steps: return "steps";
    case EndKind::kinetic_energy_below: return "kinetic_energy_below";
    case EndKind::wall_force_above: return "wall_force_above";
    case EndKind::wall_pressure_above: return "wall_pressure_above";
    case EndKind::wall_displacement: return "wall_displacement";
  }
  return "?";
}

namespace {

const std::vector<std::string> box_faces{"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// ---- --set KEY=VALUE ------------------------------------------------------------------------

// One segment of a dotted key: a name, optionally with a 1-based index, "stage[2]".
struct Segment {
  std::string name;
  int index = 0;  // 0: none
};

std::vector<Segment> split_key(const std::string& key, const std::string& ov) {
  std::vector<Segment> out;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) {
    Segment s;
    const auto lb = part.find('[');
    if (lb != std::string::npos) {
      const auto rb = part.find(']', lb);
      if (rb == std::string::npos || rb != part.size() - 1)
        throw InputError(fmt::format("--set {}: malformed index in '{}'; expected e.g. stage[2].time=0.1", ov, part));
      try {
        s.index = std::stoi(part.substr(lb + 1, rb - lb - 1));
      } catch (...) {
        throw InputError(fmt::format("--set {}: malformed index in '{}'; expected a number from 1, e.g. stage[2]", ov, part));
      }
      if (s.index < 1) throw InputError(fmt::format("--set {}: index in '{}' counts from 1", ov, part));
      part = part.substr(0, lb);
    }
    if (part.empty()) throw InputError(fmt::format("--set {}: empty key segment; expected dotted keys, e.g. simulation.dt=1e-7", ov));
    s.name = part;
    out.push_back(s);
  }
  if (out.empty()) throw InputError(fmt::format("--set {}: empty key; expected KEY=VALUE, e.g. simulation.dt=1e-7", ov));
  return out;
}

void apply_override(toml::table& root, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set {}: expected KEY=VALUE, e.g. --set simulation.dt=1e-7", ov));
  const std::string key = ov.substr(0, eq), value = ov.substr(eq + 1);
  const std::string src = "--set " + ov;
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, src);
  } catch (const toml::parse_error&) {
    // a bare word (--set contact.preset=linear) is meant as a string
    std::string quoted;
    for (char ch : value) {
      if (ch == '"' || ch == '\\') quoted += '\\';
      quoted += ch;
    }
    try {
      parsed = toml::parse("v = \"" + quoted + "\"", src);
    } catch (const toml::parse_error& e) {
      throw InputError(fmt::format("--set {}: the value is neither TOML nor a plain word: {}", ov, e.description()));
    }
  }
  const auto segs = split_key(key, ov);
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < segs.size(); ++k) {
    const Segment& s = segs[k];
    toml::node* n = t->get(s.name);
    if (!n) {
      if (s.index) throw InputError(fmt::format("--set {}: there is no [[{}]] in the case file", ov, s.name));
      t->insert(s.name, toml::table{});
      n = t->get(s.name);
    }
    if (auto* a = n->as_array()) {
      toml::table* found = nullptr;
      if (s.index) {
        if (static_cast<std::size_t>(s.index) > a->size())
          throw InputError(fmt::format("--set {}: {}[{}] does not exist; the case file has {} [[{}]]", ov, s.name, s.index, a->size(), s.name));
        found = a->get(static_cast<std::size_t>(s.index - 1))->as_table();
      } else if (k + 1 < segs.size()) {
        // select an element of an array of tables by its name: material.glass.density
        const std::string& want = segs[k + 1].name;
        for (auto& e : *a)
          if (auto* et = e.as_table(); et && et->get_as<std::string>("name") && et->get_as<std::string>("name")->get() == want)
            found = et;
        if (!found)
          throw InputError(fmt::format("--set {}: no [[{}]] has name = \"{}\"; select one by name or by index, e.g. {}[1].KEY", ov,
                                       s.name, want, s.name));
        ++k;  // the name segment is used up
        if (k + 1 >= segs.size()) throw InputError(fmt::format("--set {}: missing the key after {}.{}", ov, s.name, want));
      }
      if (!found) throw InputError(fmt::format("--set {}: {} is an array; select an element, e.g. {}[1].KEY", ov, s.name, s.name));
      t = found;
      continue;
    }
    if (s.index) throw InputError(fmt::format("--set {}: {} is not an array of tables", ov, s.name));
    t = n->as_table();
    if (!t) throw InputError(fmt::format("--set {}: {} is a value, not a table", ov, s.name));
  }
  if (segs.back().index) throw InputError(fmt::format("--set {}: the last key may not have an index", ov));
  // moved, not copied, so that the value keeps its source ("--set ...") for messages
  parsed.get("v")->visit([&](auto& v) { t->insert_or_assign(segs.back().name, std::move(v)); });
}

// ---- sections -------------------------------------------------------------------------------

// The tables of an array of tables [[name]]; an error when `name` is something else.
std::vector<const toml::table*> table_array(const toml::table& root, const std::string& name) {
  std::vector<const toml::table*> out;
  const toml::node* n = root.get(name);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    throw InputError(fmt::format("{}: '{}' must be an array of tables, written [[{}]] (one block per entry)", where(n->source()), name, name));
  for (const auto& e : *a) out.push_back(e.as_table());
  return out;
}

std::string indexed(const std::string& name, std::size_t k) { return fmt::format("{}[{}]", name, k + 1); }

void read_simulation(const TableReader& r, SimulationSpec& s) {
  const int which = r.exactly_one({"dt", "dt_rayleigh_fraction"});
  if (which == 0) s.dt = r.number("dt", Range::positive(), "s");
  else s.dt_rayleigh_fraction = r.number("dt_rayleigh_fraction", Range::open_closed(0, 1), "-");
  s.where_dt = where(r.node(which == 0 ? "dt" : "dt_rayleigh_fraction")->source());
  if (auto g = r.opt_vec3("gravity", "m/s^2")) s.gravity = *g;
  s.skin = r.number_or("skin", 0, Range::non_negative(), "m");
  s.local_damping = r.number_or("local_damping", 0, Range::closed_open(0, 1), "-");
  s.max_overlap = r.number_or("max_overlap", 0.1, Range::open_closed(0, 1), "-");
  if (auto v = r.opt_integer("seed", 0, INT64_MAX)) s.seed = static_cast<std::uint64_t>(*v);
  if (auto v = r.opt_integer("threads", 0, 4096)) s.threads = static_cast<int>(*v);
}

void read_domain(const TableReader& r, CaseConfig& c) {
  c.has_domain = true;
  c.domain.lo = r.vec3("lo", "m");
  c.domain.hi = r.vec3("hi", "m");
  for (int a = 0; a < 3; ++a)
    if (!(c.domain.hi[a] > c.domain.lo[a])) r.fail("hi", fmt::format("must exceed lo along every axis (axis {} is not)", "xyz"[a]));
  if (const toml::node* n = r.node("periodic")) {
    const auto* a = n->as_array();
    const std::string exp = "an array of 3 booleans, e.g. [true, true, false]";
    if (!a || a->size() != 3) r.fail("periodic", "expected " + exp);
    for (int k = 0; k < 3; ++k) {
      const auto* b = a->get(static_cast<std::size_t>(k))->as_boolean();
      if (!b) r.fail("periodic", "expected " + exp);
      c.domain.periodic[k] = b->get();
    }
  }
}

void read_contact(const TableReader& r, CaseConfig& c) {
  c.preset = r.choice("preset", contact::preset_names());
  c.law = contact::ContactLawConfig::preset(c.preset);
  if (auto s = r.opt_choice("normal", contact::normal_names())) c.law.normal = contact::parse_normal(*s);
  if (auto s = r.opt_choice("damping", contact::damping_names())) c.law.damping = contact::parse_damping(*s);
  if (auto s = r.opt_choice("tangential", contact::tangential_names())) c.law.tangential = contact::parse_tangential(*s);
  if (auto s = r.opt_choice("rolling", contact::rolling_names())) c.law.rolling = contact::parse_rolling(*s);
}

MaterialSpec read_material(const TableReader& r) {
  MaterialSpec s;
  s.where = r.here();
  state::Material& m = s.m;
  m.name = r.string("name");
  if (m.name.empty()) r.fail("name", "expected a non-empty name");
  m.rigid = r.boolean_or("rigid", false);
  if (m.rigid) {
    // a rigid body drops out of E* and G*; its elastic constants are accepted but unused
    m.density = r.number_or("density", 0, Range::non_negative(), "kg/m^3");
    m.E = r.number_or("youngs_modulus", 1, Range::positive(), "Pa");
    m.nu = r.number_or("poisson_ratio", 0, Range::open(-1, 0.5), "-");
  } else {
    m.density = r.number("density", Range::positive(), "kg/m^3");
    m.E = r.number("youngs_modulus", Range::positive(), "Pa");
    m.nu = r.number("poisson_ratio", Range::open(-1, 0.5), "-");
  }
  m.G = r.number_or("shear_modulus", 0, Range::positive(), "Pa");
  m.e_n = r.number("restitution", Range::open_closed(0, 1), "-");
  m.mu = r.number("friction", Range::non_negative(), "-");
  m.mu_roll = r.number_or("rolling_friction", 0, Range::non_negative(), "-");
  m.k_n = r.number_or("k_n", 0, Range::positive(), "N/m");
  m.k_t = r.number_or("k_t", 0, Range::positive(), "N/m");
  m.kappa = r.number_or("kappa", 1, Range::positive(), "-");
  m.eta_roll = r.number_or("eta_roll", 0.3, Range::non_negative(), "-");
  return s;
}

PairSpec read_pair(const TableReader& r) {
  PairSpec s;
  s.where = r.here();
  s.o.a = r.string("a");
  s.o.b = r.string("b");
  s.o.e_n = r.opt_number("restitution", Range::open_closed(0, 1), "-");
  s.o.mu = r.opt_number("friction", Range::non_negative(), "-");
  s.o.mu_roll = r.opt_number("rolling_friction", Range::non_negative(), "-");
  s.o.k_n = r.opt_number("k_n", Range::positive(), "N/m");
  s.o.k_t = r.opt_number("k_t", Range::positive(), "N/m");
  return s;
}

// velocity | velocity_table | servo in a wall or a stage's wall entry; none: fixed.
MotionSpec read_motion(const TableReader& r, bool servo_allowed) {
  MotionSpec m;
  m.where = r.here();
  const int which = r.at_most_one({"velocity", "velocity_table", "servo", "fixed"});
  if (which == 0) {
    m.motion.kind = walls::MotionKind::constant;
    m.motion.velocity = r.vec3("velocity", "m/s");
  } else if (which == 1) {
    auto t = *r.opt_table("velocity_table", {"times", "velocities"});
    m.motion.kind = walls::MotionKind::table;
    const auto* times = t.node("times") ? t.node("times")->as_array() : nullptr;
    const auto* vels = t.node("velocities") ? t.node("velocities")->as_array() : nullptr;
    if (!t.has("times")) t.fail_missing("times", "an array of increasing times [s]");
    if (!t.has("velocities")) t.fail_missing("velocities", "an array of [vx, vy, vz] [m/s], one per time");
    if (!times || times->empty()) t.fail("times", "expected a non-empty array of increasing times [s]");
    if (!vels || vels->size() != times->size())
      t.fail("velocities", fmt::format("expected an array of {} velocities [vx, vy, vz] [m/s], one per time", times->size()));
    for (std::size_t k = 0; k < times->size(); ++k) {
      const auto tv = as_real(*times->get(k));
      if (!tv || !std::isfinite(*tv)) t.fail("times", fmt::format("element {} is not a finite number [s]", k + 1));
      if (k > 0 && !(*tv > m.motion.times.back())) t.fail("times", fmt::format("must increase strictly (element {} does not)", k + 1));
      m.motion.times.push_back(*tv);
      const auto* va = vels->get(k)->as_array();
      if (!va || va->size() != 3) t.fail("velocities", fmt::format("element {} is not an array of 3 numbers [m/s]", k + 1));
      Vec3 v;
      for (int a = 0; a < 3; ++a) {
        const auto x = as_real(*va->get(static_cast<std::size_t>(a)));
        if (!x || !std::isfinite(*x)) t.fail("velocities", fmt::format("element {} is not an array of 3 numbers [m/s]", k + 1));
        v[a] = *x;
      }
      m.motion.velocities.push_back(v);
    }
  } else if (which == 2) {
    if (!servo_allowed) r.fail("servo", "a servo needs a plane or disk wall (it moves along the wall normal)");
    auto t = *r.opt_table("servo", {"force", "pressure", "area", "gain", "max_speed"});
    ServoSpec s;
    const int f = t.exactly_one({"force", "pressure"});
    if (f == 0) {
      s.target_force = t.number("force", Range::positive(), "N");
    } else {
      s.target_force = t.number("pressure", Range::positive(), "Pa") * t.number("area", Range::positive(), "m^2");
    }
    s.gain = t.number("gain", Range::positive(), "m/(s N)");
    s.max_speed = t.number("max_speed", Range::positive(), "m/s");
    m.motion.kind = walls::MotionKind::controlled;
    m.servo = s;
  } else if (which == 3) {
    if (!r.boolean_or("fixed", true)) r.fail("fixed", "only fixed = true is meaningful; give a velocity to move the wall");
  }
  return m;
}

Vec3 unit_normal(const TableReader& r, const char* key) {
  const Vec3 n = r.vec3(key, "-");
  const real_t l = norm(n);
  if (!(l > 0)) r.fail(key, "must not be the zero vector; expected a direction [-]");
  return n / l;
}

WallSpec read_wall(const TableReader& r) {
  WallSpec w;
  w.where = r.here();
  w.name = r.string("name");
  if (w.name.empty()) r.fail("name", "expected a non-empty name");
  w.type = r.choice("type", {"plane", "disk", "cylinder", "box"});
  w.material = r.string("material");
  const std::vector<std::string> own_keys = [&]() -> std::vector<std::string> {
    if (w.type == "plane") return {"point", "normal"};
    if (w.type == "disk") return {"point", "normal", "radius"};
    if (w.type == "cylinder") return {"point", "axis", "radius", "length"};
    return {"lo", "hi", "open"};
  }();
  for (const std::string k : {"point", "normal", "axis", "radius", "length", "lo", "hi", "open"})
    if (r.has(k) && std::find(own_keys.begin(), own_keys.end(), k) == own_keys.end())
      r.fail(k, fmt::format("does not apply to a {} wall; a {} takes: {}", w.type, w.type, join(own_keys)));
  if (w.type == "box") {
    w.lo = r.vec3("lo", "m");
    w.hi = r.vec3("hi", "m");
    for (int a = 0; a < 3; ++a)
      if (!(w.hi[a] > w.lo[a])) r.fail("hi", fmt::format("must exceed lo along every axis (axis {} is not)", "xyz"[a]));
    w.open = r.string_list("open");
    for (const auto& f : w.open)
      if (std::find(box_faces.begin(), box_faces.end(), f) == box_faces.end()) {
        const std::string near = nearest(f, box_faces);
        r.fail("open", fmt::format("unknown face \"{}\"{}; expected faces among: {}", f,
                                   near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near), join(box_faces)));
      }
  } else {
    w.point = r.vec3("point", "m");
    w.normal = unit_normal(r, w.type == "cylinder" ? "axis" : "normal");
    if (w.type != "plane") w.radius = r.number("radius", Range::positive(), "m");
    if (w.type == "cylinder") w.length = r.number("length", Range::positive(), "m");
  }
  w.motion = read_motion(r, w.type == "plane" || w.type == "disk");
  return w;
}

const std::vector<std::string> wall_keys{"name", "type", "material", "point", "normal", "axis", "radius", "length", "lo", "hi",
                                         "open", "velocity", "velocity_table", "servo", "fixed"};

void read_size(const TableReader& r, ParticleSourceSpec& s, bool range_allowed) {
  std::vector<std::string> keys{"radius", "diameter"};
  if (range_allowed) keys.insert(keys.end(), {"radius_range", "diameter_range"});
  const int k = r.exactly_one(keys);
  if (k <= 1) {
    const real_t v = r.number(keys[static_cast<std::size_t>(k)], Range::positive(), "m");
    s.r_min = s.r_max = k == 0 ? v : 0.5 * v;
    return;
  }
  const std::string& key = keys[static_cast<std::size_t>(k)];
  const auto* a = r.node(key)->as_array();
  const auto lo = a && a->size() == 2 ? as_real(*a->get(0)) : std::nullopt;
  const auto hi = a && a->size() == 2 ? as_real(*a->get(1)) : std::nullopt;
  if (!lo || !hi || !std::isfinite(*lo) || !std::isfinite(*hi) || !(*lo > 0) || !(*hi >= *lo))
    r.fail(key, "expected [min, max] with 0 < min <= max [m] (sizes drawn uniformly in between)");
  const real_t f = k == 2 ? 1.0 : 0.5;
  s.r_min = f * *lo;
  s.r_max = f * *hi;
}

ParticleSourceSpec read_source(const toml::table& t, const std::string& path) {
  ParticleSourceSpec s;
  const std::vector<std::string> kinds{"file", "dump", "lattice", "random"};
  int kind = -1;
  for (std::size_t k = 0; k < kinds.size(); ++k)
    if (t.contains(kinds[k])) {
      if (kind >= 0)
        throw InputError(fmt::format("{}: [{}] has both '{}' and '{}'; a [[particles]] block has exactly one source: {}", where(t.source()),
                                     path, kinds[static_cast<std::size_t>(kind)], kinds[k], join(kinds)));
      kind = static_cast<int>(k);
    }
  if (kind < 0) {
    // an unknown key may be a misspelt source ("lattise"): let the reader say so
    TableReader probe(t, path, {"file", "dump", "lattice", "random", "stage", "types", "material", "radius", "diameter", "radius_range",
                                "diameter_range", "velocity", "count", "volume", "max_attempts", "overlap_tolerance"});
    throw InputError(fmt::format("{}: [{}] needs exactly one particle source: file = \"grains.csv\", dump = \"dump.liggghts\", "
                                 "lattice = {{ ... }} or random = {{ ... }}",
                                 where(t.source()), path));
  }
  s.kind = static_cast<SourceKind>(kind);
  std::vector<std::string> keys{kinds[static_cast<std::size_t>(kind)], "stage"};
  if (s.kind == SourceKind::file) keys.insert(keys.end(), {"overlap_tolerance"});
  if (s.kind == SourceKind::dump) keys.insert(keys.end(), {"types", "overlap_tolerance"});
  if (s.kind == SourceKind::lattice) keys.insert(keys.end(), {"material", "radius", "diameter", "velocity"});
  if (s.kind == SourceKind::random)
    keys.insert(keys.end(), {"material", "radius", "diameter", "radius_range", "diameter_range", "velocity", "count", "volume", "max_attempts"});
  TableReader r(t, path, keys);
  s.where = r.here();
  s.stage = r.opt_string("stage").value_or("");
  switch (s.kind) {
    case SourceKind::file:
    case SourceKind::dump: {
      s.path = r.string(kinds[static_cast<std::size_t>(kind)]);
      if (s.path.empty()) r.fail(kinds[static_cast<std::size_t>(kind)], "expected a file name");
      s.overlap_tolerance = r.number_or("overlap_tolerance", 1e-6, Range::non_negative(), "-");
      if (s.kind == SourceKind::dump) {
        s.types = r.string_list("types");
        if (s.types.empty()) r.fail_missing("types", "the material of each dump atom type, e.g. types = [\"glass\"] for type 1");
      }
      break;
    }
    case SourceKind::lattice: {
      auto l = *r.opt_table("lattice", {"origin", "spacing", "counts"});
      s.origin = l.vec3("origin", "m");
      s.spacing = l.vec3("spacing", "m");
      for (int a = 0; a < 3; ++a)
        if (!(s.spacing[a] > 0)) l.fail("spacing", "expected 3 positive spacings [m]");
      const toml::node* cn = l.node("counts");
      if (!cn) l.fail_missing("counts", "[nx, ny, nz], each an integer >= 1");
      const auto* ca = cn->as_array();
      if (!ca || ca->size() != 3) l.fail("counts", "expected [nx, ny, nz], each an integer >= 1");
      for (int a = 0; a < 3; ++a) {
        const auto* i = ca->get(static_cast<std::size_t>(a))->as_integer();
        if (!i || i->get() < 1 || i->get() > 100000) l.fail("counts", "expected [nx, ny, nz], each an integer in [1, 100000]");
        s.counts[a] = static_cast<int>(i->get());
      }
      if (static_cast<double>(s.counts[0]) * s.counts[1] * s.counts[2] > 5e7)
        l.fail("counts", "more than 5e7 grains; expected a smaller lattice");
      s.material = r.string("material");
      read_size(r, s, false);
      for (int a = 0; a < 3; ++a)
        if (s.counts[a] > 1 && s.spacing[a] < 2 * s.r_min * (1 - 1e-12))
          l.fail("spacing", fmt::format("spacing along {} ({:g} m) is less than the grain diameter ({:g} m): the grains would overlap",
                                        "xyz"[a], s.spacing[a], 2 * s.r_min));
      if (auto v = r.opt_vec3("velocity", "m/s")) s.velocity = *v;
      break;
    }
    case SourceKind::random: {
      auto b = *r.opt_table("random", {"lo", "hi"});
      s.lo = b.vec3("lo", "m");
      s.hi = b.vec3("hi", "m");
      for (int a = 0; a < 3; ++a)
        if (!(s.hi[a] > s.lo[a])) b.fail("hi", fmt::format("must exceed lo along every axis (axis {} is not)", "xyz"[a]));
      s.material = r.string("material");
      read_size(r, s, true);
      for (int a = 0; a < 3; ++a)
        if (s.hi[a] - s.lo[a] < 2 * s.r_max)
          b.fail("hi", fmt::format("the region is narrower along {} ({:g} m) than the largest grain ({:g} m)", "xyz"[a], s.hi[a] - s.lo[a],
                                   2 * s.r_max));
      const int c = r.exactly_one({"count", "volume"});
      if (c == 0) s.count = r.integer("count", 1, 50000000);
      else s.volume = r.number("volume", Range::positive(), "m^3");
      s.max_attempts = r.opt_integer("max_attempts", 1, INT64_MAX).value_or(0);
      if (auto v = r.opt_vec3("velocity", "m/s")) s.velocity = *v;
      break;
    }
  }
  return s;
}

StageSpec read_stage(const TableReader& r, const CaseConfig& c) {
  StageSpec s;
  s.where = r.here();
  s.name = r.string("name");
  if (s.name.empty()) r.fail("name", "expected a non-empty name");
  s.kind = r.opt_string("kind").value_or("");
  const std::vector<std::string> ends{"time", "steps", "kinetic_energy_below", "wall_force_above", "wall_pressure_above", "wall_displacement"};
  const int k = r.at_most_one(ends);
  if (k < 0)
    throw InputError(fmt::format("{}: stage '{}' has no end condition; give exactly one of: {} (e.g. time = 0.5 for 0.5 s)", r.here(),
                                 s.name, join(ends)));
  s.end = static_cast<EndKind>(k);
  switch (s.end) {
    case EndKind::time: s.value = r.number("time", Range::positive(), "s"); break;
    case EndKind::steps: s.value = static_cast<real_t>(r.integer("steps", 1, INT64_MAX / 2)); break;
    case EndKind::kinetic_energy_below: s.value = r.number("kinetic_energy_below", Range::positive(), "J"); break;
    case EndKind::wall_force_above: {
      auto t = *r.opt_table("wall_force_above", {"wall", "value", "component"});
      s.wall = t.string("wall");
      s.value = t.number("value", Range::positive(), "N");
      s.component = t.opt_choice("component", {"normal", "x", "y", "z", "magnitude"}).value_or("normal");
      break;
    }
    case EndKind::wall_pressure_above: {
      auto t = *r.opt_table("wall_pressure_above", {"wall", "value", "area"});
      s.wall = t.string("wall");
      s.value = t.number("value", Range::positive(), "Pa");
      s.area = t.opt_number("area", Range::positive(), "m^2").value_or(0);
      break;
    }
    case EndKind::wall_displacement: {
      auto t = *r.opt_table("wall_displacement", {"wall", "value"});
      s.wall = t.string("wall");
      s.value = t.number("value", Range::positive(), "m");
      break;
    }
  }
  const bool conditional = s.end != EndKind::time && s.end != EndKind::steps;
  for (const char* key : {"min_time", "max_time"})
    if (!conditional && r.has(key)) r.fail(key, fmt::format("applies only to stages that end on a condition, not on {}", to_string(s.end)));
  if (s.end != EndKind::kinetic_energy_below && r.has("check_every")) r.fail("check_every", "applies only to kinetic_energy_below");
  s.min_time = r.number_or("min_time", 0, Range::non_negative(), "s");
  s.max_time = r.opt_number("max_time", Range::positive(), "s");
  if (s.max_time && *s.max_time < s.min_time) r.fail("max_time", "must not be less than min_time");
  s.check_every = r.opt_integer("check_every", 1, 1000000000).value_or(100);
  s.gravity = r.opt_vec3("gravity", "m/s^2");
  if (const toml::node* n = r.node("walls")) {
    const auto* t = n->as_table();
    if (!t) r.fail("walls", "expected a table of wall names, e.g. [stage.walls.lid] velocity = [0, 0, -0.01]");
    for (auto&& [name, v] : *t) {
      const std::string wname(name.str());
      const WallSpec* spec = nullptr;
      for (const auto& w : c.walls) {
        const auto names = wall_names(w);
        if (w.name == wname || std::find(names.begin(), names.end(), wname) != names.end()) spec = &w;
      }
      std::vector<std::string> all;
      for (const auto& w : c.walls) all.push_back(w.name);
      if (!spec) {
        const std::string near = nearest(wname, all);
        throw InputError(fmt::format("{}: stage '{}': walls.{}: no [[wall]] is named '{}'{}; walls: {}", where(v.source()), s.name, wname,
                                     wname, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), all.empty() ? "(none)" : join(all)));
      }
      const auto* wt = v.as_table();
      if (!wt) throw InputError(fmt::format("{}: {}.walls.{} = {}: expected a table, e.g. {{ velocity = [0, 0, -0.01] }}", where(v.source()),
                                            r.path(), wname, show(v)));
      TableReader wr(*wt, r.path() + ".walls." + wname, {"velocity", "velocity_table", "servo", "fixed"});
      StageWallMotion m;
      m.wall = wname;
      m.motion = read_motion(wr, spec->type == "plane" || spec->type == "disk");
      s.walls.push_back(m);
    }
  }
  return s;
}

OutputSpec read_output(const TableReader& r) {
  OutputSpec o;
  o.dir = r.opt_string("dir").value_or("");
  r.at_most_one({"series_every", "series_steps"});
  r.at_most_one({"vtk_every", "vtk_steps"});
  o.series_every = r.opt_number("series_every", Range::positive(), "s");
  o.series_steps = r.opt_integer("series_steps", 1, INT64_MAX / 2);
  o.vtk = r.boolean_or("vtk", true);
  o.vtk_every = r.opt_number("vtk_every", Range::positive(), "s");
  o.vtk_steps = r.opt_integer("vtk_steps", 1, INT64_MAX / 2);
  o.vtk_contacts = r.boolean_or("vtk_contacts", false);
  o.vtk_binary = r.boolean_or("vtk_binary", false);
  o.checkpoint_every = r.opt_number("checkpoint_every", Range::positive(), "s");
  o.checkpoint_steps = r.opt_integer("checkpoint_steps", 1, INT64_MAX / 2);
  o.checkpoint_keep = static_cast<int>(r.opt_integer("checkpoint_keep", 1, 1000).value_or(3));
  o.progress_every = r.number_or("progress_every", 5, Range::positive(), "s");
  return o;
}

// A named thing referred to from `r`'s `key` must exist among `names`.
void check_ref(const TableReader& r, std::string_view key, const std::string& value, const std::vector<std::string>& names,
               std::string_view what) {
  if (std::find(names.begin(), names.end(), value) != names.end()) return;
  const std::string near = nearest(value, names);
  r.fail(key, fmt::format("no {} is named '{}'{}; defined: {}", what, value, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                          names.empty() ? "(none)" : join(names)));
}

CaseConfig parse_tree(toml::table& root, const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  CaseConfig c;
  c.path = path;
  c.text = text;
  c.overrides = overrides;
  c.name = std::filesystem::path(path).stem().string();
  if (c.name.empty()) c.name = "case";
  for (const auto& ov : overrides) apply_override(root, ov);

  const TableReader top(root, "", {"title", "simulation", "domain", "contact", "material", "material_pair", "wall", "particles", "stage", "output"});
  c.title = top.opt_string("title").value_or("");
  auto section = [&](const char* name, std::vector<std::string> keys, bool required) -> std::optional<TableReader> {
    const toml::node* n = root.get(name);
    if (!n) {
      if (required) throw InputError(fmt::format("{}: missing required section [{}]", path, name));
      return std::nullopt;
    }
    if (!n->as_table()) throw InputError(fmt::format("{}: '{}' must be a table, written [{}]", where(n->source()), name, name));
    return TableReader(*n->as_table(), name, std::move(keys));
  };

  read_simulation(*section("simulation", {"dt", "dt_rayleigh_fraction", "gravity", "skin", "local_damping", "max_overlap", "seed", "threads"}, true),
                  c.simulation);
  if (auto d = section("domain", {"lo", "hi", "periodic"}, false)) read_domain(*d, c);
  read_contact(*section("contact", {"preset", "normal", "damping", "tangential", "rolling"}, true), c);

  const std::vector<std::string> material_keys{"name", "density", "youngs_modulus", "poisson_ratio", "shear_modulus", "restitution", "friction",
                                               "rolling_friction", "rigid", "k_n", "k_t", "kappa", "eta_roll"};
  const auto mats = table_array(root, "material");
  if (mats.empty()) throw InputError(fmt::format("{}: no [[material]]; a case needs at least one material (name, density, youngs_modulus, "
                                                 "poisson_ratio, restitution, friction)", path));
  std::vector<std::string> mat_names;
  for (std::size_t k = 0; k < mats.size(); ++k) {
    TableReader r(*mats[k], indexed("material", k), material_keys);
    c.materials.push_back(read_material(r));
    const std::string& nm = c.materials.back().m.name;
    if (std::find(mat_names.begin(), mat_names.end(), nm) != mat_names.end()) r.fail("name", "is defined twice; material names must be unique");
    mat_names.push_back(nm);
  }
  const auto pairs = table_array(root, "material_pair");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    TableReader r(*pairs[k], indexed("material_pair", k), {"a", "b", "restitution", "friction", "rolling_friction", "k_n", "k_t"});
    c.pairs.push_back(read_pair(r));
    check_ref(r, "a", c.pairs.back().o.a, mat_names, "[[material]]");
    check_ref(r, "b", c.pairs.back().o.b, mat_names, "[[material]]");
  }

  std::vector<std::string> wall_all;  // every name a wall reference may use
  const auto walls = table_array(root, "wall");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    TableReader r(*walls[k], indexed("wall", k), wall_keys);
    c.walls.push_back(read_wall(r));
    check_ref(r, "material", c.walls.back().material, mat_names, "[[material]]");
    for (const auto& n : wall_names(c.walls.back())) {
      if (std::find(wall_all.begin(), wall_all.end(), n) != wall_all.end()) r.fail("name", fmt::format("wall name '{}' is used twice", n));
      wall_all.push_back(n);
    }
  }

  const auto stages = table_array(root, "stage");
  if (stages.empty())
    throw InputError(fmt::format("{}: no [[stage]]; a case needs at least one stage, e.g.\n  [[stage]]\n  name = \"settle\"\n  time = 0.5", path));
  std::vector<std::string> stage_names;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    TableReader r(*stages[k], indexed("stage", k),
                  {"name", "kind", "time", "steps", "kinetic_energy_below", "wall_force_above", "wall_pressure_above", "wall_displacement",
                   "min_time", "max_time", "check_every", "gravity", "walls"});
    c.stages.push_back(read_stage(r, c));
    StageSpec& s = c.stages.back();
    if (std::find(stage_names.begin(), stage_names.end(), s.name) != stage_names.end())
      r.fail("name", "is used by two stages; stage names must be unique");
    stage_names.push_back(s.name);
    if (!s.wall.empty()) {
      const char* key = s.end == EndKind::wall_force_above ? "wall_force_above" : s.end == EndKind::wall_pressure_above ? "wall_pressure_above"
                                                                                                                        : "wall_displacement";
      auto t = *r.opt_table(key, {"wall", "value", "component", "area"});
      check_ref(t, "wall", s.wall, wall_all, "wall");
      if (s.end == EndKind::wall_pressure_above) {
        const WallSpec* w = nullptr;
        for (const auto& ws : c.walls) {
          const auto names = wall_names(ws);
          if (std::find(names.begin(), names.end(), s.wall) != names.end()) w = &ws;
        }
        if (w->type == "cylinder") t.fail("wall", "pressure on a cylinder is not measured (its net force is not its pressure); use a plane or disk");
        if (s.area == 0 && w->type != "disk") t.fail_missing("area", "the loaded area [m^2] (only a disk has an area of its own)");
        if (s.area == 0) s.area = pi * w->radius * w->radius;
      }
    }
  }

  const auto sources = table_array(root, "particles");
  if (sources.empty()) throw InputError(fmt::format("{}: no [[particles]]; give at least one source (file, dump, lattice or random)", path));
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  for (std::size_t k = 0; k < sources.size(); ++k) {
    c.sources.push_back(read_source(*sources[k], indexed("particles", k)));
    ParticleSourceSpec& s = c.sources.back();
    TableReader r(*sources[k], indexed("particles", k),
                  {"file", "dump", "lattice", "random", "stage", "types", "material", "radius", "diameter", "radius_range", "diameter_range",
                   "velocity", "count", "volume", "max_attempts", "overlap_tolerance"});
    if (!s.material.empty()) check_ref(r, "material", s.material, mat_names, "[[material]]");
    for (const auto& m : s.types) check_ref(r, "types", m, mat_names, "[[material]]");
    if (!s.stage.empty()) check_ref(r, "stage", s.stage, stage_names, "[[stage]]");
    if (!s.path.empty() && std::filesystem::path(s.path).is_relative()) s.path = (base / s.path).string();
  }
  for (const auto& s : c.sources) {
    if (s.material.empty()) continue;
    for (const auto& m : c.materials)
      if (m.m.name == s.material && m.m.rigid)
        throw InputError(fmt::format("{}: grains of material '{}', which is rigid; a rigid material is for walls only", s.where, s.material));
  }

  if (auto o = section("output", {"dir", "series_every", "series_steps", "vtk", "vtk_every", "vtk_steps", "vtk_contacts", "vtk_binary",
                                  "checkpoint_every", "checkpoint_steps", "checkpoint_keep", "progress_every"},
                       false))
    c.output = read_output(*o);
  if (c.domain.any_periodic() && !c.has_domain) throw InputError(fmt::format("{}: periodic axes need [domain] lo and hi", path));
  return c;
}

}  // namespace

std::vector<std::string> wall_names(const WallSpec& w) {
  if (w.type != "box") return {w.name};
  std::vector<std::string> out;
  for (const auto& f : box_faces)
    if (std::find(w.open.begin(), w.open.end(), f) == w.open.end()) out.push_back(w.name + "_" + f);
  return out;
}

CaseConfig parse_case(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    std::string msg(e.description());
    if (msg.find("utf-8") != std::string::npos || msg.find("UTF-8") != std::string::npos)
      msg += " (the case file must be UTF-8 text; re-save it as UTF-8)";
    // toml++ names the byte it stopped at; a truncated file usually stops at the end
    throw InputError(fmt::format("{}:{}:{}: the case file is not valid TOML: {}", path, s.begin.line, s.begin.column, msg));
  }
  try {
    return parse_tree(root, text, path, overrides);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(fmt::format("{}: is a folder; expected a case file (.toml)", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the case file (does it exist? is it readable?)", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: cannot read the case file", path));
  return parse_case(ss.str(), path, overrides);
}

}  // namespace granum::app
