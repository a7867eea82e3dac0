// [oedometer]: its key table, its reader, and the stages a load programme generates.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/app/case_config.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/json_writer.hpp"
#include "granum/app/toml_reader.hpp"
#include "granum/protocol/oedometer/oedometer_module.hpp"

namespace granum::protocol {

using app::KeySpec;
using app::KeyType;
using app::Range;

std::string to_string(Branch b) {
  switch (b) {
    case Branch::seat:
      return "seat";
    case Branch::load:
      return "load";
    case Branch::unload:
      return "unload";
    case Branch::reload:
      return "reload";
    case Branch::hold:
      return "hold";
    case Branch::other:
      return "other";
  }
  return "other";
}

const app::KeyTable& oedometer_keys() {
  static const app::KeyTable t{
      "oedometer",
      "[oedometer]",
      {
          {"top", KeyType::string, "", {}, {}, "required", "the loading plate: a plane or disk [[wall]]"},
          {"bottom", KeyType::string, "", {}, {}, "required", "the base: a plane or disk [[wall]]"},
          {"side", KeyType::string, "", {}, {}, "none", "the cell's side wall, a cylinder (gives R, sigma_r, K0)"},
          {"radius",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "the side cylinder's",
           "cell radius R; plate area pi R^2"},
          {"height",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "the plate gap at the start",
           "nominal height H for e0 from the cylinder volume and for the strain u / H"},
          {"start",
           KeyType::string,
           "",
           {},
           {},
           "the first stage that moves the top plate",
           "explicit stages only: the stage whose start is the reference (u = 0, e0)"},
          {"target_pressure",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "the last load step",
           "the test's largest load; a programme loads up to it, the report gives u and strain there"},
          {"load_steps",
           KeyType::number_list,
           "Pa",
           Range::positive(),
           {},
           "programme: doubling from first_load to target_pressure",
           "increasing pressures: the programme's load steps, or (explicit stages) the ends of the E_oed steps"},
          {"first_load", KeyType::number, "Pa", Range::positive(), 12.5e3, "",
           "programme without load_steps: the first load step; each next one doubles it (load increment ratio 1)"},
          {"unload_steps",
           KeyType::number_list,
           "Pa",
           Range::positive(),
           {},
           "none",
           "programme: decreasing pressures below target_pressure to unload to"},
          {"reload",
           KeyType::boolean,
           "",
           {},
           {},
           "false",
           "programme: after unloading, reload through the unload steps back to target_pressure"},
          {"seating_pressure",
           KeyType::number,
           "Pa",
           Range::positive(),
           {},
           "none (explicit stages)",
           "starts the programme: the plate is lowered to seat_gap above the sample and seated at this pressure"},
          {"seat_gap",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "0.05 x the mean grain diameter",
           "programme: gap left between the plate and the highest grain before seating"},
          {"settlement_rate", KeyType::number, "1/s", Range::positive(), 0.05, "",
           "programme: a step has settled when |du/dt| / H stays below this over settle_window"},
          {"settle_window", KeyType::number, "s", Range::positive(), 1e-3, "",
           "programme: the time over which the settlement rate and the pressure are judged"},
          {"pressure_tolerance", KeyType::number, "-", Range::open(0, 1), 0.02, "",
           "programme: p_top stays within this fraction of the step's pressure over settle_window"},
          {"max_step_time", KeyType::number, "s", Range::positive(), 0.1, "",
           "programme: a step that has not settled by then ends with a warning and the test is incomplete"},
          {"max_speed",
           KeyType::number,
           "m/s",
           Range::positive(),
           {},
           "from inertial_limit",
           "programme: the plate's speed limit; by default v = 0.5 I_limit H sqrt(p / rho) / d_mean at the "
           "step's lower pressure"},
          {"servo_alpha", KeyType::number, "-", Range::open(0, 1), 0.5, "", "programme: the servo's gain alpha"},
          {"speed_ramp_time", KeyType::number, "s", Range::positive(), 1e-4, "",
           "programme: the plate's speed grows from 0 to its limit over this time at each step, so that a new "
           "step sends no velocity jump through the sample"},
          {"seat_speed_factor", KeyType::number, "-", Range::open_closed(0, 1), 1, "",
           "programme: the seat's speed limit is this fraction of the quasi-static one at the seating "
           "pressure (the plate first pushes the loose top of the sample, at stresses far below it)"},
          {"seat_ramp_time", KeyType::number, "s", Range::non_negative(), 0, "",
           "programme: > 0: the seat's target pressure grows linearly from the plate's load at the seat's start "
           "to seating_pressure over this time, so that the loose sample is loaded gradually; with settle_window it "
           "must "
           "end before max_step_time (docs/oedometer.md)"},
          {"check_every", KeyType::integer, "steps", Range::closed(1, 1e6), 50, "",
           "programme: steps between the samples of the settlement criterion"},
          {"drop_threshold", KeyType::number, "-", Range::open(0, 1), 0.02, "",
           "relative fall of p_top during loading reported as a pressure drop"},
          {"inertial_limit", KeyType::number, "-", Range::positive(), 1e-3, "",
           "inertial number above which the loading is not quasi-static (warning)"},
          {"balance_limit", KeyType::number, "-", Range::positive(), 0.05, "",
           "relative vertical force imbalance above which a warning is given"},
          {"min_pressure",
           KeyType::number,
           "Pa",
           Range::non_negative(),
           {},
           "0.01 x the largest load",
           "below it the inertial number, the balance and pressure drops are not checked"},
          {"tangent_window", KeyType::integer, "rows", Range::closed(1, 1000), 5, "",
           "smoothing of the tangent modulus in oedometer.csv"},
      }};
  return t;
}

namespace {

std::string kpa(real_t p) { return fmt::format("{:g}kPa", p / 1e3); }

void require_monotonic(const app::TableReader& r, const char* key, const std::vector<real_t>& v, bool increasing) {
  for (std::size_t k = 1; k < v.size(); ++k)
    if (increasing ? !(v[k] > v[k - 1]) : !(v[k] < v[k - 1]))
      r.fail(key, fmt::format("must {} strictly (element {} does not)", increasing ? "increase" : "decrease", k + 1));
}

}  // namespace

std::shared_ptr<LabTestSpec> parse_oedometer(const app::TableReader& o, const app::CaseConfig& c) {
  OedometerSpec e;
  e.where = o.here();
  auto wall_ref = [&](const char* key, bool required, const std::vector<std::string>& types) -> int {
    if (!required && !o.has(key)) return -1;
    const std::string n = o.string(key);
    std::vector<std::string> names;
    for (const auto& w : c.walls) names.push_back(w.name);
    app::check_ref(o, key, n, names, "[[wall]]");
    const int idx = static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
    const app::WallSpec& w = c.walls[static_cast<std::size_t>(idx)];
    if (std::find(types.begin(), types.end(), w.type) == types.end())
      o.fail(key, fmt::format("wall '{}' is a {}; expected a {}", n, w.type, app::join(types)));
    return idx;
  };
  e.top_wall = wall_ref("top", true, {"plane", "disk"});
  e.bottom_wall = wall_ref("bottom", true, {"plane", "disk"});
  e.side_wall = wall_ref("side", false, {"cylinder"});
  if (e.top_wall == e.bottom_wall) o.fail("bottom", "must be another wall than top");
  e.top = c.walls[static_cast<std::size_t>(e.top_wall)].name;
  e.bottom = c.walls[static_cast<std::size_t>(e.bottom_wall)].name;
  if (e.side_wall >= 0) e.side = c.walls[static_cast<std::size_t>(e.side_wall)].name;
  if (e.side_wall >= 0) e.radius = c.walls[static_cast<std::size_t>(e.side_wall)].radius;
  if (auto r = o.opt_number("radius")) e.radius = *r;
  if (e.radius == 0)
    o.fail_missing("radius", "the cell radius R [m] (the plate area is pi R^2), or a side = cylinder wall");
  e.height = o.opt_number("height").value_or(0);
  e.start = o.opt_string("start").value_or("");
  e.target_pressure = o.opt_number("target_pressure").value_or(0);
  e.load_steps = o.number_list("load_steps");
  require_monotonic(o, "load_steps", e.load_steps, true);
  e.drop_threshold = o.number_or_default("drop_threshold");
  e.inertial_limit = o.number_or_default("inertial_limit");
  e.balance_limit = o.number_or_default("balance_limit");
  e.tangent_window = static_cast<int>(o.integer_or_default("tangent_window"));
  e.seating_pressure = o.opt_number("seating_pressure").value_or(0);

  static const char* programme_keys[] = {
      "first_load",      "unload_steps",       "reload",         "seat_gap",   "settlement_rate",
      "settle_window",   "pressure_tolerance", "max_step_time",  "max_speed",  "servo_alpha",
      "speed_ramp_time", "seat_speed_factor",  "seat_ramp_time", "check_every"};
  if (!e.is_programme()) {
    for (const char* k : programme_keys)
      if (o.has(k))
        o.fail(k,
               "belongs to a load programme; give seating_pressure = P [Pa] to have [oedometer] generate the "
               "seat, load and unload stages, or leave it out and move the plate in your own [[stage]] blocks");
  } else {
    if (o.has("start"))
      o.fail("start",
             "a load programme starts at the seated state; start applies only to explicit stages (drop "
             "it, or drop seating_pressure)");
    e.first_load = o.number_or_default("first_load");
    e.unload_steps = o.number_list("unload_steps");
    require_monotonic(o, "unload_steps", e.unload_steps, false);
    e.reload = o.boolean_or("reload", false);
    e.seat_gap = o.opt_number("seat_gap").value_or(0);
    e.settlement_rate = o.number_or_default("settlement_rate");
    e.settle_window = o.number_or_default("settle_window");
    e.pressure_tolerance = o.number_or_default("pressure_tolerance");
    e.max_step_time = o.number_or_default("max_step_time");
    e.max_speed = o.opt_number("max_speed").value_or(0);
    e.servo_alpha = o.number_or_default("servo_alpha");
    e.speed_ramp_time = o.number_or_default("speed_ramp_time");
    e.seat_speed_factor = o.number_or_default("seat_speed_factor");
    e.seat_ramp_time = o.number_or_default("seat_ramp_time");
    e.check_every = o.integer_or_default("check_every");
    if (e.max_step_time <= e.settle_window)
      o.fail("max_step_time",
             fmt::format("must exceed settle_window = {:g} s: a step is judged over that window", e.settle_window));
    // the seat is judged against the full seating pressure, which the ramp reaches only at its end
    if (e.seat_ramp_time + e.settle_window >= e.max_step_time)
      o.fail("seat_ramp_time",
             fmt::format("the seat could never settle: the ramp plus settle_window = {:g} s must end before "
                         "max_step_time = {:g} s; shorten the ramp or raise max_step_time",
                         e.settle_window, e.max_step_time));
    // the load steps: given, or doubling from first_load; the target is always the last
    std::vector<real_t> loads = e.load_steps;
    if (e.target_pressure == 0 && loads.empty())
      o.fail_missing("target_pressure", "the largest load [Pa] of the programme (or load_steps)");
    if (e.target_pressure == 0) e.target_pressure = loads.back();
    if (loads.empty())
      for (real_t p = e.first_load; p < e.target_pressure * (1 - 1e-9); p *= 2) loads.push_back(p);
    while (!loads.empty() && loads.back() > e.target_pressure * (1 + 1e-9)) loads.pop_back();
    if (loads.empty() || loads.back() < e.target_pressure * (1 - 1e-9)) loads.push_back(e.target_pressure);
    if (!(loads.front() > e.seating_pressure))
      o.fail("seating_pressure", fmt::format("must be below the first load step ({:g} Pa)", loads.front()));
    for (real_t p : e.unload_steps)
      if (!(p < e.target_pressure))
        o.fail("unload_steps", fmt::format("must all lie below target_pressure = {:g} Pa", e.target_pressure));
    if (e.reload && e.unload_steps.empty()) o.fail("reload", "needs unload_steps to reload from");
    e.load_steps = loads;
    e.programme.push_back({"seat", Branch::seat, e.seating_pressure});
    for (real_t p : loads) e.programme.push_back({"load_" + kpa(p), Branch::load, p});
    for (real_t p : e.unload_steps) e.programme.push_back({"unload_" + kpa(p), Branch::unload, p});
    if (e.reload) {
      for (std::size_t k = e.unload_steps.size() - 1; k-- > 0;)
        e.programme.push_back({"reload_" + kpa(e.unload_steps[k]), Branch::reload, e.unload_steps[k]});
      e.programme.push_back({"reload_" + kpa(e.target_pressure), Branch::reload, e.target_pressure});
    }
    e.start = e.programme[1].stage;
  }
  real_t largest = e.target_pressure;
  for (real_t p : e.load_steps) largest = std::max(largest, p);
  e.min_pressure = o.opt_number("min_pressure").value_or(0.01 * largest);
  return std::make_shared<OedometerModule>(e);
}

real_t OedometerModule::area_of(const std::string& wall) const {
  return wall == e_.top || wall == e_.bottom ? e_.area() : 0;
}

void OedometerModule::complete(app::CaseConfig& c, const app::TableReader& o) {
  std::vector<std::string> names;
  for (const auto& s : c.stages) names.push_back(s.name);
  if (e_.is_programme()) {
    for (const auto& p : e_.programme) {
      if (std::find(names.begin(), names.end(), p.stage) != names.end())
        o.fail("seating_pressure", fmt::format("the programme generates a stage '{}', and a [[stage]] has that name; "
                                               "rename yours",
                                               p.stage));
      app::StageSpec s;
      s.name = p.stage;
      s.kind = to_string(p.branch);
      s.end = app::EndKind::lab_test;
      s.max_time = e_.max_step_time;
      s.where = e_.where;
      c.stages.push_back(s);
    }
    return;
  }
  if (!e_.start.empty()) {
    app::check_ref(o, "start", e_.start, names, "[[stage]]");
    return;
  }
  for (const auto& st : c.stages)
    for (const auto& m : st.walls)
      if (m.wall == e_.top && m.motion.motion.kind != walls::MotionKind::fixed && e_.start.empty()) e_.start = st.name;
  if (e_.start.empty())
    o.fail_missing("start",
                   "the stage whose start is the reference of the compression (u = 0, e0); no stage moves the top "
                   "wall (or give seating_pressure for a load programme)");
}

void OedometerModule::config_json(app::JsonWriter& j) const {
  j.begin_object("oedometer")
      .value("top", e_.top)
      .value("bottom", e_.bottom)
      .value("side", e_.side)
      .value("radius", e_.radius)
      .value("height", e_.height)
      .value("start", e_.start)
      .value("target_pressure", e_.target_pressure)
      .begin_array("load_steps");
  for (double v : e_.load_steps) j.value({}, v);
  j.end_array();
  if (e_.is_programme()) {
    j.begin_array("unload_steps");
    for (double v : e_.unload_steps) j.value({}, v);
    j.end_array().value("reload", e_.reload).value("seating_pressure", e_.seating_pressure);
    j.value("seat_gap", e_.seat_gap)
        .value("settlement_rate", e_.settlement_rate)
        .value("settle_window", e_.settle_window);
    j.value("pressure_tolerance", e_.pressure_tolerance).value("max_step_time", e_.max_step_time);
    j.value("max_speed", e_.max_speed)
        .value("servo_alpha", e_.servo_alpha)
        .value("speed_ramp_time", e_.speed_ramp_time);
    j.value("seat_speed_factor", e_.seat_speed_factor).value("seat_ramp_time", e_.seat_ramp_time);
    j.value("check_every", e_.check_every);
    j.begin_array("programme");
    for (const auto& p : e_.programme)
      j.begin_object()
          .value("stage", p.stage)
          .value("branch", to_string(p.branch))
          .value("pressure", p.pressure)
          .end_object();
    j.end_array();
  }
  j.value("drop_threshold", e_.drop_threshold)
      .value("inertial_limit", e_.inertial_limit)
      .value("balance_limit", e_.balance_limit);
  j.value("min_pressure", e_.min_pressure).value("tangent_window", e_.tangent_window).end_object();
}

std::vector<std::pair<std::string, real_t>> OedometerModule::test_pressures() const {
  std::vector<std::pair<std::string, real_t>> out;
  if (e_.target_pressure > 0) out.emplace_back("target_pressure", e_.target_pressure);
  for (std::size_t k = 0; k < e_.load_steps.size(); ++k)
    out.emplace_back(fmt::format("load_steps[{}]", k + 1), e_.load_steps[k]);
  return out;
}

std::string OedometerModule::check_text() const {
  if (!e_.is_programme())
    return fmt::format("oedometer:       explicit stages; reference at the start of '{}'\n", e_.start);
  std::string s = fmt::format("oedometer:       load programme: seat at {:g} kPa, then", e_.seating_pressure / 1e3);
  for (std::size_t k = 1; k < e_.programme.size(); ++k)
    s += fmt::format(" {}{:g}", e_.programme[k].branch == Branch::load ? "" : to_string(e_.programme[k].branch) + " ",
                     e_.programme[k].pressure / 1e3);
  s += " kPa; each held until settled\n";
  return s;
}

}  // namespace granum::protocol
