// [crush]: its key table, its reader, the two stages it generates (crush_module.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/json_writer.hpp"
#include "granum/app/toml_reader.hpp"
#include "granum/protocol/crush/crush_module.hpp"

namespace granum::protocol {

using app::KeySpec;
using app::KeyType;
using app::Range;

const app::KeyTable& crush_keys() {
  static const app::KeyTable t{
      "crush",
      "[crush]",
      {
          {"top",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "the upper plate: a plane or disk [[wall]] facing the bottom one"},
          {"bottom",
           KeyType::string,
           "",
           {},
           {},
           "required",
           "the lower plate: a plane or disk [[wall]] facing the top one"},
          {"speed", KeyType::number, "m/s", Range::positive(), 0.01, "",
           "relative speed of the plates (the experiment: 2e-5); watch the inertial number in the summary"},
          {"mode",
           KeyType::string,
           "",
           {},
           {},
           "top",
           "top: the top plate moves at speed, the bottom one is fixed; symmetric: each moves at speed / 2"},
          {"stop_drop", KeyType::number, "-", Range::open(0, 1), 0.5, "",
           "stop once F has fallen by this fraction below its peak (and stop_margin past it)"},
          {"stop_margin",
           KeyType::number,
           "m",
           Range::non_negative(),
           {},
           "0.02 x the diameter",
           "and the plates have moved at least this far past the peak (so that a first contact that slips "
           "does not end the test)"},
          {"max_displacement",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "0.5 x the diameter",
           "stop at this plate approach s regardless; no breakage by then: the test is incomplete (exit 5)"},
          {"diameter",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "the grains' extent along the axis",
           "granule diameter d for sigma_B, sigma_t and the Hertz fit"},
          {"breakage_drop", KeyType::number, "-", Range::open(0, 1), 0.2, "",
           "F_B is the first peak after which F falls to (1 - breakage_drop) F_B before rising above it"},
          {"breakage_min", KeyType::number, "-", Range::closed_open(0, 1), 0.1, "",
           "peaks below this fraction of the test's largest force are not a breakage (the seating of the first "
           "contacts)"},
          {"hertz_fit_to", KeyType::number, "-", Range::open_closed(0, 1), 0.3, "",
           "the Hertz fit uses the rows before the peak with F up to this fraction of F_B"},
          {"hertz_fit_from", KeyType::number, "-", Range::closed_open(0, 1), 0.05, "",
           "and with F above this fraction of F_B (below it the first grains under the plates seat by jumps)"},
          {"approach_gap",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "0.05 x the mean grain diameter",
           "the moving plates are put this far from the granule at the start of the approach"},
          {"start_tolerance",
           KeyType::number,
           "m",
           Range::positive(),
           {},
           "0.01 x the mean grain diameter",
           "a grain overlapping a plate by more than this at the start is an error (the plate is inside the "
           "granule)"},
          {"inertial_limit", KeyType::number, "-", Range::positive(), 1e-3, "",
           "inertial number I = (v / d) d_mean sqrt(rho / p) above which a warning is given"},
          {"balance_limit", KeyType::number, "-", Range::positive(), 0.05, "",
           "|F_top - F_bottom| / F above which a warning is given"},
          {"check_from", KeyType::number, "-", Range::open(0, 1), 0.1, "",
           "the quasi-static check reads the rows with F above this fraction of the peak force"},
      }};
  return t;
}

std::shared_ptr<LabTestSpec> parse_crush(const app::TableReader& o, const app::CaseConfig& c) {
  CrushSpec e;
  e.where = o.here();
  auto wall_ref = [&](const char* key) -> int {
    const std::string n = o.string(key);
    std::vector<std::string> names;
    for (const auto& w : c.walls) names.push_back(w.name);
    app::check_ref(o, key, n, names, "[[wall]]");
    const int idx = static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
    const app::WallSpec& w = c.walls[static_cast<std::size_t>(idx)];
    if (w.type != "plane" && w.type != "disk")
      o.fail(key, fmt::format("wall '{}' is a {}; expected a plane or a disk", n, w.type));
    if (w.motion.servo || w.motion.motion.kind != walls::MotionKind::fixed)
      o.fail(key, fmt::format("wall '{}' ({}) has a motion of its own; [crush] drives its plates, leave the "
                              "motion out",
                              n, w.where));
    return idx;
  };
  e.top_wall = wall_ref("top");
  e.bottom_wall = wall_ref("bottom");
  if (e.top_wall == e.bottom_wall) o.fail("bottom", "must be another wall than top");
  const app::WallSpec& top = c.walls[static_cast<std::size_t>(e.top_wall)];
  const app::WallSpec& bot = c.walls[static_cast<std::size_t>(e.bottom_wall)];
  e.top = top.name;
  e.bottom = bot.name;
  e.top_where = app::where(o.node("top")->source());
  e.bottom_where = app::where(o.node("bottom")->source());
  // the plates face each other: antiparallel normals, each pointing at the other plate. A plate
  // whose normal points away would be driven away from the granule.
  const Vec3 nt = top.normal / norm(top.normal), nb = bot.normal / norm(bot.normal);
  if (dot(nt, nb) > -1 + 1e-9)
    o.fail("top", fmt::format("the plates must be parallel and face each other: normal ({:g}, {:g}, {:g}) of '{}' "
                              "and ({:g}, {:g}, {:g}) of '{}' are not opposite",
                              nt.x, nt.y, nt.z, e.top, nb.x, nb.y, nb.z, e.bottom));
  const double gap = dot(top.point - bot.point, nb);
  if (!(gap > 0))
    o.fail("top", fmt::format("plate '{}' would move away from the granule: its normal ({:g}, {:g}, {:g}) points away "
                              "from plate '{}' (the plates' gap along the bottom normal is {:g} m); a plate's "
                              "normal points into the sample",
                              e.top, nt.x, nt.y, nt.z, e.bottom, gap));
  e.axis = nb;
  e.speed = o.number_or_default("speed");
  const std::string mode = o.opt_choice("mode", {"top", "symmetric"}).value_or("top");
  e.symmetric = mode == "symmetric";
  e.stop_drop = o.number_or_default("stop_drop");
  e.stop_margin = o.opt_number("stop_margin").value_or(-1);  // -1: 0.02 d, set at the start
  e.max_displacement = o.opt_number("max_displacement").value_or(0);
  e.diameter = o.opt_number("diameter").value_or(0);
  e.breakage_drop = o.number_or_default("breakage_drop");
  e.breakage_min = o.number_or_default("breakage_min");
  e.hertz_fit_to = o.number_or_default("hertz_fit_to");
  e.hertz_fit_from = o.number_or_default("hertz_fit_from");
  if (!(e.hertz_fit_from < e.hertz_fit_to))
    o.fail("hertz_fit_from", fmt::format("{:g}: expected below hertz_fit_to = {:g}", e.hertz_fit_from, e.hertz_fit_to));
  e.approach_gap = o.opt_number("approach_gap").value_or(0);
  e.start_tolerance = o.opt_number("start_tolerance").value_or(0);
  e.inertial_limit = o.number_or_default("inertial_limit");
  e.balance_limit = o.number_or_default("balance_limit");
  e.check_from = o.number_or_default("check_from");
  if (e.stop_drop < e.breakage_drop)
    o.fail("stop_drop", fmt::format("must be at least breakage_drop = {:g}: the run would stop before the drop that "
                                    "defines the breakage",
                                    e.breakage_drop));
  if (e.max_displacement > 0 && e.max_displacement > gap)
    o.fail("max_displacement", fmt::format("exceeds the plates' gap at the start ({:g} m)", gap));
  return std::make_shared<CrushModule>(e);
}

void CrushModule::complete(app::CaseConfig& c, const app::TableReader& o) {
  for (const char* n : {"approach", "compress"})
    for (const auto& s : c.stages)
      if (s.name == n)
        o.fail_here(fmt::format("[crush] generates a stage '{}', and a [[stage]] has that name; rename yours", n));
  const double v_top = e_.symmetric ? 0.5 * e_.speed : e_.speed;
  const double v_bot = e_.symmetric ? 0.5 * e_.speed : 0.0;
  const app::WallSpec& top = c.walls[static_cast<std::size_t>(e_.top_wall)];
  const Vec3 nt = top.normal / norm(top.normal);
  for (const char* n : {"approach", "compress"}) {
    app::StageSpec s;
    s.name = n;
    s.kind = n;
    s.end = app::EndKind::lab_test;
    s.where = e_.where;
    // compress with a given max_displacement lasts at most max_displacement / speed (s = 0 at its
    // start): a max_time a little above lets `granum check` estimate the steps; the stop criterion
    // ends the stage first
    if (std::string(n) == "compress" && e_.max_displacement > 0) s.max_time = 1.02 * e_.max_displacement / e_.speed;
    app::StageWallMotion mt;
    mt.wall = e_.top;
    mt.motion.motion.kind = walls::MotionKind::constant;
    mt.motion.motion.velocity = v_top * nt;  // along the top normal: into the granule
    s.walls.push_back(mt);
    app::StageWallMotion mb;
    mb.wall = e_.bottom;
    mb.motion.motion.kind = v_bot > 0 ? walls::MotionKind::constant : walls::MotionKind::fixed;
    mb.motion.motion.velocity = v_bot * e_.axis;
    s.walls.push_back(mb);
    c.stages.push_back(s);
  }
}

void CrushModule::config_json(app::JsonWriter& j) const {
  j.begin_object("crush")
      .value("top", e_.top)
      .value("bottom", e_.bottom)
      .value("speed", e_.speed)
      .value("mode", e_.symmetric ? "symmetric" : "top");
  j.value("stop_drop", e_.stop_drop)
      .value("stop_margin", e_.stop_margin)
      .value("max_displacement", e_.max_displacement);
  j.value("diameter", e_.diameter)
      .value("breakage_drop", e_.breakage_drop)
      .value("breakage_min", e_.breakage_min)
      .value("hertz_fit_to", e_.hertz_fit_to)
      .value("hertz_fit_from", e_.hertz_fit_from);
  j.value("approach_gap", e_.approach_gap).value("start_tolerance", e_.start_tolerance);
  j.value("inertial_limit", e_.inertial_limit).value("balance_limit", e_.balance_limit);
  j.value("check_from", e_.check_from).end_object();
}

std::string CrushModule::check_text() const {
  return fmt::format(
      "crush:           stages approach and compress; plates '{}' and '{}' ({}), {:g} m/s relative; stop {:g} % "
      "below the peak{}\n",
      e_.top, e_.bottom, e_.symmetric ? "both move" : "the top one moves", e_.speed, 100 * e_.stop_drop,
      e_.max_displacement > 0 ? fmt::format(" or at s = {:g} m", e_.max_displacement)
                              : std::string(" or at s = 0.5 d"));
}

// Fraction of the granule diameter by which the compression is expected to be over: bonded
// granules break at s = 0.025-0.075 d (0.05-0.15 mm of plate travel for a 2 mm zeolite granule,
// issue 9; 0.047 d for examples/granule/granule-small.toml), and the run stops stop_margin later.
constexpr double kExpectedBreakage = 0.08;

// The approach lasts approach_gap / speed (the plates are placed at that gap first; a plate
// nearer stays, so at most); the compression at most max_displacement / speed, and it is expected
// to end at s = 0.08 d + stop_margin. d and the mean grain diameter come from the grains the case
// starts with, else from its granule sources (not built by `granum check`: D, and the primaries'
// diameter D ((1 - phi) / N)^(1/3), the smallest for a size distribution).
StepEstimate CrushModule::estimate_steps(const app::CaseConfig& c, const app::BuiltCase& b,
                                         const app::StageSpec& s) const {
  double d = 0, d_mean = 0;
  const auto& p = b.sim->particles();
  if (p.n_owned() > 0) {
    double lo = std::numeric_limits<double>::max(), hi = -lo, sum = 0;
    for (std::size_t k = 0; k < p.n_owned(); ++k) {
      const double a = dot(p.x[k], e_.axis);
      lo = std::min(lo, a - p.radius[k]);
      hi = std::max(hi, a + p.radius[k]);
      sum += 2 * p.radius[k];
    }
    d = hi - lo;
    d_mean = sum / static_cast<double>(p.n_owned());
  } else {
    for (const auto& src : c.sources)
      if (src.kind == app::SourceKind::granule && src.granule.diameter > d) {
        d = src.granule.diameter;
        d_mean = 2 * app::planned_granule_r_min(src);
      }
  }
  if (!(d > 0) || !(b.dt > 0)) return {};
  if (e_.diameter > 0) d = e_.diameter;
  const double per_m = 1 / (e_.speed * b.dt);  // steps per metre of relative plate travel
  StepEstimate out;
  if (s.name == "approach") {
    const double gap = e_.approach_gap > 0 ? e_.approach_gap : 0.05 * d_mean;
    out.expected = out.at_most = std::ceil(gap * per_m);
    out.basis = fmt::format("approach_gap {:.4g} m / speed", gap);
    return out;
  }
  const double max_s = e_.max_displacement > 0 ? e_.max_displacement : 0.5 * d;
  const double margin = e_.stop_margin >= 0 ? e_.stop_margin : 0.02 * d;
  const double s_exp = std::min(max_s, kExpectedBreakage * d + margin);
  out.expected = std::ceil(s_exp * per_m);
  out.at_most = std::ceil(max_s * per_m);
  out.basis = fmt::format(
      "about {:.0f} to s = {:.4g} m = {:g} d + stop_margin (a typical breakage and the stop after it; the "
      "breakage itself is not known before the run), at most {:.0f} to max_displacement = {:.4g} m",
      out.expected, s_exp, kExpectedBreakage, out.at_most, max_s);
  return out;
}

}  // namespace granum::protocol
