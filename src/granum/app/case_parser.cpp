#include "granum/app/case_parser.hpp"
#include "granum/app/model_keys.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "granum/app/bond_section.hpp"
#include "granum/app/case_keys.hpp"
#include "granum/app/section_readers.hpp"
#include "granum/app/toml_reader.hpp"
#include "granum/core/error.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

using namespace readers;

std::string to_string(EndKind k) {
  switch (k) {
    case EndKind::time:
      return "time";
    case EndKind::steps:
      return "steps";
    case EndKind::kinetic_energy_below:
      return "kinetic_energy_below";
    case EndKind::wall_force_above:
      return "wall_force_above";
    case EndKind::wall_pressure_above:
      return "wall_pressure_above";
    case EndKind::wall_displacement:
      return "wall_displacement";
    case EndKind::kinetic_energy_per_grain_below:
      return "kinetic_energy_per_grain_below";
    case EndKind::poured:
      return "poured";
    case EndKind::lab_test:
      return "lab_test";
  }
  return "?";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

namespace {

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
        throw InputError(
            fmt::format("--set {}: malformed index in '{}'; expected a number from 1, e.g. stage[2]", ov, part));
      }
      if (s.index < 1) throw InputError(fmt::format("--set {}: index in '{}' counts from 1", ov, part));
      part = part.substr(0, lb);
    }
    if (part.empty())
      throw InputError(fmt::format("--set {}: empty key segment; expected dotted keys, e.g. simulation.dt=1e-7", ov));
    s.name = part;
    out.push_back(s);
  }
  if (out.empty())
    throw InputError(fmt::format("--set {}: empty key; expected KEY=VALUE, e.g. simulation.dt=1e-7", ov));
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
          throw InputError(fmt::format("--set {}: {}[{}] does not exist; the case file has {} [[{}]]", ov, s.name,
                                       s.index, a->size(), s.name));
        found = a->get(static_cast<std::size_t>(s.index - 1))->as_table();
      } else if (k + 1 < segs.size()) {
        // select an element of an array of tables by its name: material.glass.density
        const std::string& want = segs[k + 1].name;
        for (auto& e : *a)
          if (auto* et = e.as_table();
              et && et->get_as<std::string>("name") && et->get_as<std::string>("name")->get() == want)
            found = et;
        if (!found)
          throw InputError(
              fmt::format("--set {}: no [[{}]] has name = \"{}\"; select one by name or by index, e.g. {}[1].KEY", ov,
                          s.name, want, s.name));
        ++k;  // the name segment is used up
        if (k + 1 >= segs.size())
          throw InputError(fmt::format("--set {}: missing the key after {}.{}", ov, s.name, want));
      }
      if (!found)
        throw InputError(
            fmt::format("--set {}: {} is an array; select an element, e.g. {}[1].KEY", ov, s.name, s.name));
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
    throw InputError(fmt::format("{}: '{}' must be an array of tables, written [[{}]] (one block per entry)",
                                 where(n->source()), name, name));
  for (const auto& e : *a) out.push_back(e.as_table());
  return out;
}

std::string indexed(const std::string& name, std::size_t k) { return fmt::format("{}[{}]", name, k + 1); }

}  // namespace

void check_ref(const TableReader& r, std::string_view key, const std::string& value,
               const std::vector<std::string>& names, std::string_view what) {
  if (std::find(names.begin(), names.end(), value) != names.end()) return;
  const std::string near = nearest(value, names);
  r.fail(key, fmt::format("no {} is named '{}'{}; defined: {}", what, value,
                          near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                          names.empty() ? "(none)" : join(names)));
}

namespace {

CaseConfig parse_tree(toml::table& root, const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides) {
  CaseConfig c;
  c.path = path;
  c.text = text;
  c.overrides = overrides;
  c.name = std::filesystem::path(path).stem().string();
  if (c.name.empty()) c.name = "case";
  for (const auto& ov : overrides) apply_override(root, ov);

  std::vector<std::string> top_keys{"title", "simulation", "domain", "contact", "material", "material_pair",
                                    "wall",  "particles",  "stage",  "output",  "track",    "bonds"};
  for (const auto& m : protocol::lab_tests()) top_keys.push_back(m.section);
  const TableReader top(root, "", top_keys);
  c.title = top.opt_string("title").value_or("");
  auto section = [&](const char* name, std::vector<std::string> keys, bool required) -> std::optional<TableReader> {
    const toml::node* n = root.get(name);
    if (!n) {
      if (required) throw InputError(fmt::format("{}: missing required section [{}]", path, name));
      return std::nullopt;
    }
    if (!n->as_table())
      throw InputError(fmt::format("{}: '{}' must be a table, written [{}]", where(n->source()), name, name));
    return TableReader(*n->as_table(), name, std::move(keys));
  };

  // a section read through its key table (case_keys.hpp)
  auto keyed = [&](const KeyTable& k, bool required) -> std::optional<TableReader> {
    if (!section(k.section.c_str(), k.names(), required)) return std::nullopt;
    return TableReader(*root.get(k.section)->as_table(), k.section, k);
  };
  read_simulation(*keyed(simulation_keys(), true), c.simulation);
  if (auto d = keyed(domain_keys(), false)) read_domain(*d, c);
  read_contact(*keyed(contact_keys(), true), c);

  const auto mats = table_array(root, "material");
  if (mats.empty())
    throw InputError(
        fmt::format("{}: no [[material]]; a case needs at least one material (name, density, youngs_modulus, "
                    "poisson_ratio, restitution, friction)",
                    path));
  std::vector<std::string> mat_names;
  for (std::size_t k = 0; k < mats.size(); ++k) {
    TableReader r(*mats[k], indexed("material", k), material_keys());
    c.materials.push_back(read_material(r));
    check_material_model_keys(r, c);
    const std::string& nm = c.materials.back().m.name;
    if (std::find(mat_names.begin(), mat_names.end(), nm) != mat_names.end())
      r.fail("name", "is defined twice; material names must be unique");
    mat_names.push_back(nm);
  }
  const auto pairs = table_array(root, "material_pair");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    TableReader r(*pairs[k], indexed("material_pair", k), material_pair_keys());
    c.pairs.push_back(read_pair(r));
    check_pair_model_keys(r, c);
    check_ref(r, "a", c.pairs.back().o.a, mat_names, "[[material]]");
    check_ref(r, "b", c.pairs.back().o.b, mat_names, "[[material]]");
  }

  std::vector<std::string> wall_all;  // every name a wall reference may use
  const auto walls = table_array(root, "wall");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    TableReader r(*walls[k], indexed("wall", k), wall_tables());
    c.walls.push_back(read_wall(r));
    check_ref(r, "material", c.walls.back().material, mat_names, "[[material]]");
    for (const auto& n : wall_names(c.walls.back())) {
      if (std::find(wall_all.begin(), wall_all.end(), n) != wall_all.end())
        r.fail("name", fmt::format("wall name '{}' is used twice", n));
      wall_all.push_back(n);
    }
  }

  // the lab tests' sections, each read by its module (protocol/registry.cpp)
  for (const auto& m : protocol::lab_tests())
    if (auto o = keyed(m.keys(), false)) c.lab_tests.push_back(m.parse(*o, c));
  // the loaded area of a lab test's plate [m^2], 0 for another wall
  auto lab_area = [&](const std::string& wall) -> real_t {
    real_t a = 0;
    for (const auto& l : c.lab_tests) a = std::max(a, l->area_of(wall));
    return a;
  };

  const auto stages = table_array(root, "stage");
  if (stages.empty() && c.lab_tests.empty())  // a lab test may generate all the stages ([crush])
    throw InputError(fmt::format(
        "{}: no [[stage]]; a case needs at least one stage, e.g.\n  [[stage]]\n  name = \"settle\"\n  time = 0.5",
        path));
  std::vector<std::string> stage_names;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    TableReader r(*stages[k], indexed("stage", k), stage_tables());
    c.stages.push_back(read_stage(r, c));
    StageSpec& s = c.stages.back();
    if (std::find(stage_names.begin(), stage_names.end(), s.name) != stage_names.end())
      r.fail("name", "is used by two stages; stage names must be unique");
    stage_names.push_back(s.name);
    if (!s.wall.empty()) {
      const char* key = s.end == EndKind::wall_force_above      ? "wall_force_above"
                        : s.end == EndKind::wall_pressure_above ? "wall_pressure_above"
                                                                : "wall_displacement";
      auto t = *r.opt_table(key, {&stage_end_table_keys(s.end)});
      check_ref(t, "wall", s.wall, wall_all, "wall");
      if (s.end == EndKind::wall_pressure_above) {
        const WallSpec* w = nullptr;
        for (const auto& ws : c.walls) {
          const auto names = wall_names(ws);
          if (std::find(names.begin(), names.end(), s.wall) != names.end()) w = &ws;
        }
        if (w->type == "cylinder")
          t.fail("wall",
                 "pressure on a cylinder is not measured (its net force is not its pressure); use a plane or disk");
        if (s.area == 0) s.area = lab_area(s.wall);
        if (s.area == 0 && w->type != "disk")
          t.fail_missing(
              "area",
              "the loaded area [m^2] (only a disk, or a plate of a lab test such as the top or bottom of the "
              "[oedometer], has an area of its own)");
        if (s.area == 0) s.area = pi * w->radius * w->radius;
      }
    }
  }

  // a lab test may generate stages (a load programme); it decides when they end
  for (std::size_t k = 0; k < c.lab_tests.size(); ++k) {
    const std::string& name = c.lab_tests[k]->section();
    const protocol::LabTestModule* mod = nullptr;
    for (const auto& m : protocol::lab_tests())
      if (m.section == name) mod = &m;
    const std::size_t before = c.stages.size();
    c.lab_tests[k]->complete(c, TableReader(*root.get(name)->as_table(), name, mod->keys()));
    for (std::size_t j = before; j < c.stages.size(); ++j) {
      c.stages[j].owner = static_cast<int>(k);
      stage_names.push_back(c.stages[j].name);
    }
  }

  c.bonds = read_bond_section(root, c.simulation.seed, stage_names, c.stages.front().name);

  const auto sources = table_array(root, "particles");
  if (sources.empty())
    throw InputError(
        fmt::format("{}: no [[particles]]; give at least one source (file, dump, lattice or random)", path));
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  for (std::size_t k = 0; k < sources.size(); ++k) {
    c.sources.push_back(read_source(*sources[k], indexed("particles", k), c.simulation.seed));
    ParticleSourceSpec& s = c.sources.back();
    TableReader r(*sources[k], indexed("particles", k), particles_tables());
    // lattice and random grains name their material; "" is no material, not the first one
    if (s.kind == SourceKind::lattice || s.kind == SourceKind::random || s.kind == SourceKind::granule)
      check_ref(r, "material", s.material, mat_names, "[[material]]");
    for (const auto& m : s.types) check_ref(r, "types", m, mat_names, "[[material]]");
    if (!s.stage.empty()) check_ref(r, "stage", s.stage, stage_names, "[[stage]]");
    if (!s.path.empty() && std::filesystem::path(s.path).is_relative()) s.path = (base / s.path).string();
    if (!s.save.empty() && std::filesystem::path(s.save).is_relative()) s.save = (base / s.save).string();
  }
  for (const auto& s : c.sources) {
    if (s.material.empty()) continue;
    for (const auto& m : c.materials)
      if (m.m.name == s.material && m.m.rigid)
        throw InputError(fmt::format("{}: grains of material '{}', which is rigid; a rigid material is for walls only",
                                     s.where, s.material));
  }

  for (auto& s : c.sources)
    if (s.mass > 0) {
      for (const auto& m : c.materials)
        if (m.m.name == s.material) s.volume = s.mass / m.m.density;
    }

  // servo areas: given, else the [oedometer] plate area, else a disk's own
  auto resolve_servo = [&](MotionSpec& m, const std::string& wall) {
    if (!m.servo || m.servo->area > 0) return;
    m.servo->area = lab_area(wall);
    if (m.servo->area == 0)
      for (const auto& w : c.walls)
        if (w.name == wall && w.type == "disk") m.servo->area = pi * w.radius * w.radius;
    if (m.servo->area == 0)
      throw InputError(fmt::format(
          "{}: servo on wall '{}' needs area = A [m^2]: the loaded area (only a disk, or the top or bottom of the "
          "[oedometer], has an area of its own)",
          m.servo->where, wall));
  };
  for (auto& w : c.walls) resolve_servo(w.motion, w.name);
  for (auto& st : c.stages)
    for (auto& m : st.walls) resolve_servo(m.motion, m.wall);

  const auto tracks = table_array(root, "track");
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    TableReader r(*tracks[k], indexed("track", k), track_keys());
    TrackSpec t;
    t.where = r.here();
    t.name = r.opt_string("name").value_or(k == 0 ? "tracked" : fmt::format("tracked_{}", k + 1));
    if (t.name.empty() || t.name.find_first_of("/\\. ") != std::string::npos)
      r.fail("name", "expected a plain file stem (no '/', '.', spaces); the output is NAME.csv");
    for (const auto& u : c.tracks)
      if (u.name == t.name) r.fail("name", "is used by two [[track]] blocks; names must be unique");
    const int which = r.exactly_one({"ids", "nearest"});
    if (which == 0) {
      const auto v = r.number_list("ids", 1);
      for (real_t x : v) {
        if (x != std::floor(x)) r.fail("ids", "expected grain ids (integers >= 0, as in particles_final.csv)");
        t.ids.push_back(static_cast<std::int64_t>(x));
      }
      if (r.has("neighbours")) r.fail("neighbours", "applies only to nearest = [x, y, z]");
    } else {
      t.nearest = r.vec3("nearest");
      t.neighbours = static_cast<int>(r.integer_or_default("neighbours"));
    }
    t.stage = r.opt_string("stage").value_or("");
    if (!t.stage.empty()) check_ref(r, "stage", t.stage, stage_names, "[[stage]]");
    c.tracks.push_back(t);
  }

  if (auto o = keyed(output_keys(), false)) c.output = read_output(*o);
  if (c.domain.any_periodic() && !c.has_domain)
    throw InputError(fmt::format("{}: periodic axes need [domain] lo and hi", path));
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
    throw InputError(
        fmt::format("{}:{}:{}: the case file is not valid TOML: {}", path, s.begin.line, s.begin.column, msg));
  }
  try {
    return parse_tree(root, text, path, overrides);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
}

toml::table case_tree(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: the case file is not valid TOML: {}", path, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  for (const auto& ov : overrides) apply_override(root, ov);
  return root;
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a folder; expected a case file (.toml)", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the case file (does it exist? is it readable?)", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: cannot read the case file", path));
  return parse_case(ss.str(), path, overrides);
}

}  // namespace granum::app
