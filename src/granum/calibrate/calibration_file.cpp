#include "granum/calibrate/calibration_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "granum/core/error.hpp"

namespace granum::calibrate {

namespace fs = std::filesystem;
using app::KeySpec;
using app::KeyTable;
using app::KeyType;
using app::Range;
using app::TableReader;

double Parameter::value(double u) const {
  if (log) return lo * std::pow(hi / lo, u);
  return lo + u * (hi - lo);
}

double Parameter::unit_of(double v) const {
  if (log) return std::log(v / lo) / std::log(hi / lo);
  return (v - lo) / (hi - lo);
}

std::string to_string(FeatureKind k) {
  switch (k) {
    case FeatureKind::peak:
      return "peak";
    case FeatureKind::x_at_peak:
      return "x_at_peak";
    case FeatureKind::slope:
      return "slope";
    case FeatureKind::y_at_x:
      return "y_at_x";
    case FeatureKind::x_at_y:
      return "x_at_y";
    case FeatureKind::json:
      return "json";
  }
  return "?";
}

namespace {

const KeyTable& top_keys() {
  static const KeyTable t{
      "calibration",
      "top level of a calibration file",
      {
          {"case",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "the case file every evaluation runs (relative to the calibration file's folder)"},
          {"set",
           KeyType::string_list,
           "",
           {},
           {},
           "none",
           "KEY=VALUE overrides of every evaluation (as `granum run --set`), e.g. \"output.vtk=false\""},
          {"prepare",
           KeyType::string,
           "",
           {},
           {},
           "none",
           "a case file run once before the evaluations (into DIR/prepare), e.g. one that builds and saves the "
           "granule the case loads"},
          {"accept_exit",
           KeyType::number_list,
           "-",
           Range::closed(0, 255),
           {},
           "[0, 5]",
           "exit statuses of `granum run` that count as a finished evaluation (5: a lab test incomplete, e.g. a "
           "sphere that does not break)"},
          {"timeout", KeyType::number, "s", Range::positive(), 600, "",
           "wall-clock limit of one evaluation; a run past it is killed and recorded as failed"},
          {"workers", KeyType::integer, "-", Range::closed(1, 1024), 1, "",
           "evaluations at once (--workers replaces it)"},
      },
      "calibration"};
  return t;
}

const KeyTable& simulated_keys() {
  static const KeyTable t{
      "calibration_simulated",
      "[simulated]",
      {
          {"file",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "the curve's CSV in the run folder: crush.csv, oedometer.csv"},
          {"x", KeyType::string, "", {}, {}, "required", "the abscissa column by its header name, e.g. \"s [m]\""},
          {"y", KeyType::string, "", {}, {}, "required", "the ordinate column, e.g. \"F [N]\""},
      },
      "calibration"};
  return t;
}

const KeyTable& measured_keys() {
  static const KeyTable t{
      "calibration_measured",
      "[measured]",
      {
          {"files",
           KeyType::string_list,
           "",
           {},
           {},
           "required",
           "one CSV per repeat (header row with the column names; `#` lines are comments), relative to the "
           "calibration file's folder; several repeats give a mean and a band"},
          {"x", KeyType::string, "", {}, {}, "the simulated x", "the abscissa column's header name"},
          {"y", KeyType::string, "", {}, {}, "the simulated y", "the ordinate column's header name"},
          {"x_factor", KeyType::number, "-", Range::positive(), 1, "",
           "multiplies the measured x into the simulated x's unit (1e-3 for mm -> m)"},
          {"y_factor", KeyType::number, "-", Range::positive(), 1, "",
           "multiplies the measured y into the simulated y's unit"},
          {"weight", KeyType::number, "-", Range::non_negative(), 1, "",
           "weight of the curve's squared normalised RMS error in the objective"},
          {"range",
           KeyType::number_list,
           "x unit",
           {},
           {},
           "the measured range",
           "[x_lo, x_hi]: the abscissa range compared (simulated units)"},
          {"min_coverage", KeyType::number, "-", Range::closed(0, 1), 0.5, "",
           "an evaluation whose curve covers less than this fraction of the compared range is failed"},
      },
      "calibration"};
  return t;
}

const KeyTable& parameter_keys() {
  static const KeyTable t{
      "calibration_parameter",
      "[[parameter]]",
      {
          {"key",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "a numeric case-file key as --set names it: material.grain.youngs_modulus, bonds.normal_strength"},
          {"min", KeyType::number, "key's unit", Range::any(), {}, "required", "lower bound"},
          {"max", KeyType::number, "key's unit", Range::any(), {}, "required", "upper bound, above min"},
          {"scale", KeyType::string, "", {}, {}, "linear", "linear or log (log: 0 < min < max)"},
          {"unit", KeyType::string, "", {}, {}, "none", "the key's unit, for the report"},
      },
      "calibration"};
  return t;
}

const KeyTable& feature_keys() {
  static const KeyTable t{
      "calibration_feature",
      "[[feature]]",
      {
          {"name", KeyType::string, "", {}, {}, "the kind", "the name in the report"},
          {"kind",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "peak (largest y), x_at_peak, slope (least-squares dy/dx over range), y_at_x, x_at_y (first crossing), "
           "json (a run.json number)"},
          {"at", KeyType::number, "x or y unit", Range::any(), {}, "y_at_x, x_at_y", "where y_at_x and x_at_y read"},
          {"range", KeyType::number_list, "x unit", {}, {}, "slope", "[x_lo, x_hi] of the slope"},
          {"path", KeyType::string, "", {}, {}, "json", "dotted path in run.json: crush.hertz_fit.e_eff, a[2].b"},
          {"target",
           KeyType::number,
           "feature's unit",
           Range::any(),
           {},
           "the measured curve's",
           "the target value; required for json"},
          {"weight", KeyType::number, "-", Range::non_negative(), 1, "",
           "weight of the feature's squared relative error (sim - target) / target"},
      },
      "calibration"};
  return t;
}

const KeyTable& optimiser_keys() {
  static const KeyTable t{
      "calibration_optimiser",
      "[optimiser]",
      {
          {"seed", KeyType::integer, "-", Range::closed(0, 9.2e18), 1, "", "seed of the global stage's Halton shift"},
          {"global_points", KeyType::integer, "-", Range::closed(0, 100000), 16, "",
           "points of the global stage (a randomly shifted Halton sequence in unit space)"},
          {"local",
           KeyType::string,
           "",
           {},
           {},
           "bobyqa",
           "local stage: bobyqa (NLopt LN_BOBYQA; LN_NELDERMEAD for one parameter), neldermead or none"},
          {"local_starts", KeyType::integer, "-", Range::closed(0, 1024), 1, "",
           "local runs, from the best global points (run side by side)"},
          {"local_evaluations", KeyType::integer, "-", Range::closed(1, 100000), 40, "", "evaluations per local run"},
          {"max_evaluations", KeyType::integer, "-", Range::closed(1, 1000000), 200, "",
           "budget: global_points + local_starts x local_evaluations is cut to it"},
          {"max_wall_time", KeyType::number, "s", Range::non_negative(), 0, "0 (none)",
           "budget in wall clock: no evaluation starts after it (the sequence then depends on timing)"},
          {"xtol", KeyType::number, "-", Range::positive(), 1e-4, "", "local stop: step in unit space below it"},
          {"initial_step", KeyType::number, "-", Range::open_closed(0, 0.5), 0.1, "",
           "local stage's first step in unit space"},
          {"failed_objective", KeyType::number, "-", Range::positive(), 1e3, "",
           "objective given to a failed evaluation (crash, blow-up, timeout, no curve)"},
          {"sensitivity_step", KeyType::number, "-", Range::open_closed(0, 0.5), 0.05, "",
           "h: the sensitivity runs at u* +- h e_i in unit space"},
          {"identifiable_threshold", KeyType::number, "-", Range::closed(0, 1), 0.01, "",
           "a parameter whose sensitivity is below this fraction of the largest (or below 1e-9) is not identifiable"},
          {"band_tolerance", KeyType::number, "-", Range::non_negative(), 0.1, "",
           "without a band (one repeat): the uncertainty is the range over evaluations with J <= J_best (1 + tol)"},
      },
      "calibration"};
  return t;
}

std::string resolve(const std::string& base_file, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

std::pair<double, double> read_range(const TableReader& r, std::string_view key) {
  const auto v = r.number_list(key, Range::any(), r.unit_of(key), 2);
  if (v.size() != 2) r.fail(key, "expected [lo, hi], two numbers");
  if (!(v[0] < v[1])) r.fail(key, "the range's lo is not below its hi; expected [lo, hi] with lo < hi");
  return {v[0], v[1]};
}

}  // namespace

std::vector<const KeyTable*> calibration_key_tables() {
  return {&top_keys(), &simulated_keys(), &measured_keys(), &parameter_keys(), &feature_keys(), &optimiser_keys()};
}

CalibrationConfig parse_calibration(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    throw InputError(fmt::format("{}:{}:{}: the calibration file is not valid TOML: {}", path, s.begin.line,
                                 s.begin.column, e.description()));
  }
  CalibrationConfig c;
  c.path = path;
  c.text = text;
  std::vector<std::string> allowed = top_keys().names();
  for (const char* s : {"simulated", "measured", "parameter", "feature", "optimiser"}) allowed.emplace_back(s);
  const TableReader top(root, "", std::vector<const KeyTable*>{&top_keys()}, allowed);
  c.case_path = resolve(path, top.string("case"));
  c.case_where = app::where(top.node("case")->source());
  if (!fs::is_regular_file(c.case_path))
    top.fail("case", fmt::format("no such case file ({}); expected a case file relative to the calibration file's "
                                 "folder",
                                 c.case_path));
  c.sets = top.string_list("set");
  for (const auto& s : c.sets)
    if (s.find('=') == std::string::npos) top.fail("set", fmt::format("'{}' is not KEY=VALUE", s));
  if (auto p = top.opt_string("prepare")) {
    c.prepare = resolve(path, *p);
    if (!fs::is_regular_file(c.prepare)) top.fail("prepare", "no such case file; expected a case file");
  }
  if (top.has("accept_exit")) {
    c.accept_exit.clear();
    for (double v : top.number_list("accept_exit", 1)) {
      if (v != std::floor(v)) top.fail("accept_exit", "expected integer exit statuses");
      c.accept_exit.push_back(static_cast<int>(v));
    }
  }
  c.timeout = top.number_or_default("timeout");
  c.workers = static_cast<int>(top.integer_or_default("workers"));

  const auto sim = top.opt_table("simulated", std::vector<const KeyTable*>{&simulated_keys()});
  if (!sim) top.fail_missing("simulated", "a [simulated] table naming the run's curve file and its x and y columns");
  c.simulated.file = sim->string("file");
  c.simulated.x = sim->string("x");
  c.simulated.y = sim->string("y");

  if (const auto m = top.opt_table("measured", std::vector<const KeyTable*>{&measured_keys()})) {
    c.has_measured = true;
    for (const auto& f : m->string_list("files")) c.measured.files.push_back(resolve(path, f));
    if (c.measured.files.empty()) m->fail_missing("files", "a list of one or more CSV files");
    c.measured.x = m->opt_string("x").value_or(c.simulated.x);
    c.measured.y = m->opt_string("y").value_or(c.simulated.y);
    c.measured.x_factor = m->number_or_default("x_factor");
    c.measured.y_factor = m->number_or_default("y_factor");
    c.curve_weight = m->number_or_default("weight");
    c.min_coverage = m->number_or_default("min_coverage");
    if (m->has("range")) {
      const auto [a, b] = read_range(*m, "range");
      c.range_lo = a;
      c.range_hi = b;
    }
  }

  const auto list = [&](const char* key) -> const toml::array* {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      throw InputError(fmt::format("{}: {}: expected [[{}]] tables", app::where(n->source()), key, key));
    return a;
  };
  if (const toml::array* ps = list("parameter")) {
    for (std::size_t k = 0; k < ps->size(); ++k) {
      const TableReader r(*ps->get(k)->as_table(), fmt::format("parameter[{}]", k + 1),
                          std::vector<const KeyTable*>{&parameter_keys()});
      Parameter p;
      p.where = r.here();
      p.key = r.string("key");
      p.lo = r.number("min", Range::any(), "");
      p.hi = r.number("max", Range::any(), "");
      p.log = r.opt_choice("scale", {"linear", "log"}).value_or("linear") == "log";
      p.unit = r.opt_string("unit").value_or("");
      if (!(p.lo < p.hi))
        r.fail("max", fmt::format("the bounds are inverted or empty (min = {:g}, max = {:g}); expected min < max", p.lo,
                                  p.hi));
      if (p.log && !(p.lo > 0))
        r.fail("min", fmt::format("a log scale needs positive bounds (min = {:g}); expected 0 < min < max", p.lo));
      for (const auto& q : c.parameters)
        if (q.key == p.key) r.fail("key", fmt::format("'{}' is already a parameter ({})", p.key, q.where));
      c.parameters.push_back(p);
    }
  }
  if (c.parameters.empty())
    throw InputError(fmt::format("{}: no [[parameter]]; expected at least one parameter to vary", path));

  if (const toml::array* fs_ = list("feature")) {
    for (std::size_t k = 0; k < fs_->size(); ++k) {
      const TableReader r(*fs_->get(k)->as_table(), fmt::format("feature[{}]", k + 1),
                          std::vector<const KeyTable*>{&feature_keys()});
      Feature f;
      f.where = r.here();
      const std::string kind = r.choice("kind", {"peak", "x_at_peak", "slope", "y_at_x", "x_at_y", "json"});
      for (FeatureKind fk : {FeatureKind::peak, FeatureKind::x_at_peak, FeatureKind::slope, FeatureKind::y_at_x,
                             FeatureKind::x_at_y, FeatureKind::json})
        if (to_string(fk) == kind) f.kind = fk;
      f.name = r.opt_string("name").value_or(kind);
      f.weight = r.number_or_default("weight");
      f.target = r.opt_number("target", Range::any(), "");
      if (f.kind == FeatureKind::y_at_x || f.kind == FeatureKind::x_at_y) {
        if (!r.has("at")) r.fail_missing("at", "the x (y_at_x) or y (x_at_y) where the feature is read");
        f.at = r.number("at", Range::any(), "");
      } else if (r.has("at")) {
        r.fail("at", "only y_at_x and x_at_y read at a point");
      }
      if (f.kind == FeatureKind::slope) {
        if (!r.has("range")) r.fail_missing("range", "[x_lo, x_hi], the x range of the slope");
        std::tie(f.range_lo, f.range_hi) = read_range(r, "range");
      } else if (r.has("range")) {
        r.fail("range", "only a slope has a range");
      }
      if (f.kind == FeatureKind::json) {
        if (!r.has("path")) r.fail_missing("path", "a dotted path in run.json, e.g. crush.hertz_fit.e_eff");
        f.path = r.string("path");
        if (!f.target) r.fail_missing("target", "the target value of a json feature");
      } else if (r.has("path")) {
        r.fail("path", "only a json feature has a path");
      }
      if (!f.target && !c.has_measured)
        r.fail_missing("target", "a target value, or a [measured] curve to take it from");
      if (f.target && *f.target == 0)
        r.fail("target", "the error is relative to the target; expected a nonzero target");
      c.features.push_back(f);
    }
  }
  if (!c.has_measured && c.features.empty())
    throw InputError(fmt::format("{}: neither [measured] nor [[feature]]; expected something to fit", path));

  if (const auto o = top.opt_table("optimiser", std::vector<const KeyTable*>{&optimiser_keys()})) {
    auto& p = c.optimiser;
    p.seed = static_cast<std::uint64_t>(o->integer_or_default("seed"));
    p.global_points = static_cast<int>(o->integer_or_default("global_points"));
    p.local = o->opt_choice("local", {"bobyqa", "neldermead", "none"}).value_or("bobyqa");
    p.local_starts = static_cast<int>(o->integer_or_default("local_starts"));
    p.local_evaluations = static_cast<int>(o->integer_or_default("local_evaluations"));
    p.max_evaluations = static_cast<int>(o->integer_or_default("max_evaluations"));
    p.max_wall_time = o->number_or_default("max_wall_time");
    p.xtol = o->number_or_default("xtol");
    p.initial_step = o->number_or_default("initial_step");
    p.failed_objective = o->number_or_default("failed_objective");
    p.sensitivity_step = o->number_or_default("sensitivity_step");
    p.identifiable_threshold = o->number_or_default("identifiable_threshold");
    p.band_tolerance = o->number_or_default("band_tolerance");
    if (p.global_points == 0 && p.local_starts > 0)
      o->fail("global_points", "the local stage starts from the best global points; expected global_points >= 1");
  }
  return c;
}

CalibrationConfig load_calibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the calibration file (does it exist?)", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_calibration(ss.str(), path);
}

}  // namespace granum::calibrate
