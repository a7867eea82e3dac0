// The crushing test's results: crush.csv, its run.json object, the lines `granum run` ends with,
// the quasi-static check, the fragments, and its checkpointed state (docs/crush.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granum/app/byte_codec.hpp"
#include "granum/app/json_writer.hpp"
#include "granum/io/atomic_file.hpp"
#include "granum/measure/crush_analysis.hpp"
#include "granum/protocol/crush/bond_view.hpp"
#include "granum/protocol/crush/crush_module.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::protocol {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

// What the curve says, computed once for the file, run.json and the terminal.
struct Results {
  measure::Breakage breakage;
  measure::HertzFit hertz;
  double f_max = 0, s_at_f_max = 0;
  double w_b = nan;  // plate work up to the breakage row [J]
  double sigma_b = nan, sigma_t = nan;
  // quasi-static check over the rows with F >= check_from x F_max
  double max_inertial = 0, max_balance = 0;
  std::int64_t rows_checked = 0, rows_inertial = 0, rows_balance = 0;
};

Results analyse(const CrushSpec& e, const CrushRecord& r) {
  Results out;
  // the rows from the geometric first touch on (s >= 0): before it the bottom plate carries at
  // most the granule's weight, which is no part of the compression curve
  std::vector<double> s, f;
  std::vector<std::size_t> at;  // their index in r.curve
  for (std::size_t k = 0; k < r.curve.size(); ++k) {
    const CrushRow& row = r.curve[k];
    if (!(row.s >= 0)) continue;
    s.push_back(row.s);
    f.push_back(row.f);
    at.push_back(k);
    if (row.f > out.f_max) {
      out.f_max = row.f;
      out.s_at_f_max = row.s;
    }
  }
  out.breakage = measure::find_breakage(s, f, e.breakage_drop, e.breakage_min * out.f_max);
  if (out.breakage.found) {
    out.w_b = r.curve[at[out.breakage.peak]].work;
    out.sigma_b = measure::nominal_strength(out.breakage.f_b, r.d);
    out.sigma_t = measure::hiramatsu_oka_strength(out.breakage.f_b, r.d);
  }
  // the elastic part: before the breakage peak (before the largest force without a breakage)
  const double f_ref = out.breakage.found ? out.breakage.f_b : out.f_max;
  std::size_t end = s.size();
  if (out.breakage.found) end = out.breakage.peak + 1;
  out.hertz = measure::fit_hertz(s, f, r.d, e.hertz_fit_to * f_ref, end, e.hertz_fit_from * f_ref);
  for (const auto& row : r.curve) {
    if (!(row.s >= 0) || !(out.f_max > 0) || row.f < e.check_from * out.f_max) continue;
    ++out.rows_checked;
    if (std::isfinite(row.inertial)) {
      out.max_inertial = std::max(out.max_inertial, row.inertial);
      if (row.inertial > e.inertial_limit) ++out.rows_inertial;
    }
    if (std::isfinite(row.balance)) {
      out.max_balance = std::max(out.max_balance, row.balance);
      if (row.balance > e.balance_limit) ++out.rows_balance;
    }
  }
  return out;
}

measure::Fragments fragments_now(const sim::Simulation& sim) {
  const auto& p = sim.particles();
  std::vector<std::int64_t> ids;
  std::vector<double> mass;
  for (index_t k : p.by_id()) {
    ids.push_back(static_cast<std::int64_t>(p.id[static_cast<std::size_t>(k)]));
    mass.push_back(p.mass[static_cast<std::size_t>(k)]);
  }
  return measure::fragments(ids, mass, crush::intact_bonds(sim));
}

}  // namespace

void CrushLab::finish(LabContext& x) {
  std::string s =
      "time [s],s [m],F_top [N],F_bottom [N],F [N],broken_tension [-],broken_shear [-],W_plates [J],E_contact "
      "[J],E_bond [J],E_kin [J],E_dissipated [J],inertial_number [-],balance [-]\n";
  for (const auto& c : r_.curve)
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g(c.time), g(c.s), g(c.f_top), g(c.f_bottom),
                     g(c.f), c.broken_tension, c.broken_shear, g(c.work), g(c.e_contact), g(c.e_bond), g(c.e_kin),
                     g(c.work - (c.e_contact + c.e_bond + c.e_kin - r_.e_ref)), g(c.inertial), g(c.balance));
  io::write_atomically(x.out / "crush.csv", s);
  if (!r_.started) return;
  const Results res = analyse(e_, r_);
  if (res.rows_inertial > 0)
    x.warn(
        fmt::format("crush: inertial number up to {:.3g} > inertial_limit = {:g} in {} of {} rows above {:g} of the "
                    "peak force: the compression is not quasi-static; lower speed",
                    res.max_inertial, e_.inertial_limit, res.rows_inertial, res.rows_checked, e_.check_from));
  if (res.rows_balance > 0)
    x.warn(
        fmt::format("crush: |F_top - F_bottom| / F up to {:.3g} > balance_limit = {:g} in {} of {} rows above {:g} "
                    "of the peak force: the granule is not in quasi-static equilibrium",
                    res.max_balance, e_.balance_limit, res.rows_balance, res.rows_checked, e_.check_from));
}

void CrushLab::summary_json(app::JsonWriter& j, LabContext& x) const {
  j.begin_object("crush").value("started", r_.started);
  if (!r_.started) {
    j.end_object();
    return;
  }
  const Results res = analyse(e_, r_);
  j.value("grains", r_.grains).value("grain_mass", r_.mass).value("diameter", r_.d).value("extent", r_.h_ref);
  j.value("mean_grain_diameter", r_.d_mean)
      .value("max_displacement", r_.max_s)
      .value("stop_margin", r_.margin)
      .value("speed", e_.speed);
  j.value("mode", e_.symmetric ? "symmetric" : "top").value("bonds_start", r_.bonds0);
  j.value("broken", res.breakage.found).value("breakage_drop", e_.breakage_drop);
  j.value("f_b", res.breakage.found ? res.breakage.f_b : nan).value("s_b", res.breakage.found ? res.breakage.s_b : nan);
  j.value("w_b", res.w_b).value("sigma_b", res.sigma_b).value("sigma_t_hiramatsu_oka", res.sigma_t);
  j.value("f_max", res.f_max).value("s_at_f_max", res.s_at_f_max);
  j.begin_object("hertz_fit").value("ok", res.hertz.ok).value("points", static_cast<std::int64_t>(res.hertz.points));
  j.value("fit_to", e_.hertz_fit_to)
      .value("fit_from", e_.hertz_fit_from)
      .value("c", res.hertz.c)
      .value("e_eff", res.hertz.ok ? res.hertz.e_eff : nan);
  j.value("log_log_slope", res.hertz.slope).value("s_max", res.hertz.s_max).value("rms_rel", res.hertz.rms_rel);
  j.end_object();
  j.value("stopped_by", r_.stopped_by_drop ? "drop" : r_.reached_max ? "max_displacement" : "none");
  if (!r_.curve.empty()) {
    const CrushRow& c = r_.curve.back();
    j.begin_object("energy_final")
        .value("w_plates", c.work)
        .value("e_contact", c.e_contact)
        .value("e_bond", c.e_bond)
        .value("e_kin", c.e_kin)
        .value("e_start", r_.e_ref)
        .value("e_dissipated", c.work - (c.e_contact + c.e_bond + c.e_kin - r_.e_ref))
        .end_object();
    j.value("final_s", c.s).value("broken_tension", c.broken_tension).value("broken_shear", c.broken_shear);
  }
  const measure::Fragments fr = fragments_now(x.view());
  j.begin_object("fragments")
      .value("count", static_cast<std::int64_t>(fr.count))
      .value("single_grains", static_cast<std::int64_t>(fr.singles))
      .value("largest_fraction", fr.largest_fraction)
      .value("total_mass", fr.total_mass);
  j.begin_array("masses");
  for (std::size_t k = 0; k < fr.masses.size() && k < 1000; ++k) j.value({}, fr.masses[k]);  // the 1000 largest
  j.end_array().end_object();
  j.value("max_inertial_number", res.max_inertial).value("rows_above_inertial_limit", res.rows_inertial);
  j.value("max_balance", res.max_balance).value("rows_above_balance_limit", res.rows_balance);
  j.value("rows_checked", res.rows_checked).value("quasi_static", res.rows_inertial == 0 && res.rows_balance == 0);
  j.end_object();
}

std::string CrushLab::summary_text(LabContext& x) const {
  if (!r_.started) return "crush: the test did not start\n";
  const Results res = analyse(e_, r_);
  std::string s = fmt::format("crush: {} grains, d = {:.6g} mm, {:g} mm/s ({})\n", r_.grains, 1e3 * r_.d,
                              1e3 * e_.speed, e_.symmetric ? "both plates" : "top plate");
  if (res.breakage.found)
    s += fmt::format(
        "  F_B = {:.5g} N at s_B = {:.5g} mm; W_B = {:.4g} J; sigma_B = 4 F_B / (pi d^2) = {:.4g} MPa, "
        "sigma_t (Hiramatsu-Oka) = 2.8 F_B / (pi d^2) = {:.4g} MPa\n",
        res.breakage.f_b, 1e3 * res.breakage.s_b, res.w_b, res.sigma_b / 1e6, res.sigma_t / 1e6);
  else
    s += fmt::format("  NO breakage (no drop of {:g} % after a peak) up to s = {:.5g} mm; largest F = {:.5g} N\n",
                     100 * e_.breakage_drop, r_.curve.empty() ? 0.0 : 1e3 * r_.curve.back().s, res.f_max);
  if (res.hertz.ok)
    s += fmt::format(
        "  Hertz fit F = (1/3) E* sqrt(d) s^1.5 from {:g} to {:g} F_B ({} rows): E_eff = {:.4g} MPa, log-log "
        "slope {:.3f}\n",
        e_.hertz_fit_from, e_.hertz_fit_to, res.hertz.points, res.hertz.e_eff / 1e6, res.hertz.slope);
  const measure::Fragments fr = fragments_now(x.view());
  s += fmt::format("  fragments: {} ({} single grains), largest {:.4g} % of the mass\n", fr.count, fr.singles,
                   100 * fr.largest_fraction);
  if (res.rows_inertial || res.rows_balance)
    s += fmt::format("  NOT quasi-static: max inertial number {:.3g}, max imbalance {:.3g}\n", res.max_inertial,
                     res.max_balance);
  return s;
}

std::string CrushLab::missed() const {
  if (!r_.started) return {};
  if (!analyse(e_, r_).breakage.found && (r_.reached_max || r_.compressing))
    return fmt::format("the granule did not break (no drop of {:g} % after a peak) before s = {:g} m",
                       100 * e_.breakage_drop, r_.max_s);
  return {};
}

namespace {

void put(app::ByteWriter& o, const CrushRow& c) {
  for (double v :
       {c.time, c.s, c.f_top, c.f_bottom, c.f, c.work, c.e_contact, c.e_bond, c.e_kin, c.inertial, c.balance})
    o.f64(v);
  o.i64(c.broken_tension);
  o.i64(c.broken_shear);
  o.u64(c.stage);
}

void get(app::ByteReader& in, CrushRow& c) {
  for (double* v : {&c.time, &c.s, &c.f_top, &c.f_bottom, &c.f, &c.work, &c.e_contact, &c.e_bond, &c.e_kin, &c.inertial,
                    &c.balance})
    *v = in.f64();
  c.broken_tension = in.i64();
  c.broken_shear = in.i64();
  c.stage = static_cast<std::uint32_t>(in.u64());
}

}  // namespace

std::vector<std::uint8_t> CrushLab::encode() const {
  app::ByteWriter o;
  for (bool b : {r_.started, r_.compressing, r_.stopped_by_drop, r_.reached_max}) o.u64(b);
  for (double v : {r_.t0, r_.h_ref, r_.d, r_.d_mean, r_.max_s, r_.margin, r_.mass, r_.volume, r_.e_ref, r_.work,
                   r_.peak_f, r_.peak_s})
    o.f64(v);
  o.i64(r_.grains);
  o.i64(r_.bonds0);
  o.i64(r_.last_step);
  for (const Vec3& v : {r_.f_top_prev, r_.f_bot_prev, r_.x_top_prev, r_.x_bot_prev}) o.vec(v);
  o.u64(r_.curve.size());
  for (const auto& c : r_.curve) put(o, c);
  return o.b;
}

void CrushLab::decode(const std::vector<std::uint8_t>& b) {
  app::ByteReader in{b};
  in.what = "the checkpoint's crush state";
  CrushRecord r;
  for (bool* f : {&r.started, &r.compressing, &r.stopped_by_drop, &r.reached_max}) *f = in.u64() != 0;
  for (double* v : {&r.t0, &r.h_ref, &r.d, &r.d_mean, &r.max_s, &r.margin, &r.mass, &r.volume, &r.e_ref, &r.work,
                    &r.peak_f, &r.peak_s})
    *v = in.f64();
  r.grains = in.i64();
  r.bonds0 = in.i64();
  r.last_step = in.i64();
  for (Vec3* v : {&r.f_top_prev, &r.f_bot_prev, &r.x_top_prev, &r.x_bot_prev}) *v = in.vec();
  r.curve.resize(in.count(11 * 8 + 3 * 8));
  for (auto& c : r.curve) get(in, c);
  in.done();
  r_ = std::move(r);
}

}  // namespace granum::protocol
