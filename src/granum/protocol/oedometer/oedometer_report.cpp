// The oedometer's results: oedometer.csv, oedometer_steps.csv, its run.json object, the lines
// `granum run` ends with, and its checkpointed state (docs/oedometer.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granum/app/byte_codec.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/csv_log.hpp"
#include "granum/app/json_writer.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/io/atomic_file.hpp"
#include "granum/measure/oedometer_analysis.hpp"
#include "granum/protocol/oedometer/oedometer_module.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::protocol {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

double sigma_v(const CurveRow& r) { return 0.5 * (r.p_top + r.p_bottom); }

bool loads(std::uint8_t b) {
  return b == static_cast<std::uint8_t>(Branch::load) || b == static_cast<std::uint8_t>(Branch::reload);
}

// What the curve says, computed once for the files, run.json and the terminal.
struct Results {
  struct Step {
    const StepEnd* end = nullptr;
    double e_oed = nan;  // [Pa] from the previous step's end
  };
  std::vector<Step> steps;
  double c_c = nan, c_s = nan, e_ur = nan, k0_target = nan;
  const CurveRow *cc1 = nullptr, *cc2 = nullptr, *cs1 = nullptr, *cs2 = nullptr;
  std::vector<measure::LoadStep> load_steps;  // explicit stages: between the load_steps pressures
};

Results analyse(const OedometerSpec& e, const OedometerRecord& r) {
  Results out;
  const double e0 = r.e0_cylinder;
  std::vector<const StepEnd*> valid;
  for (const auto& s : r.steps)
    if (s.step < e.programme.size()) valid.push_back(&s);
  for (std::size_t k = 0; k < valid.size(); ++k) {
    Results::Step s;
    s.end = valid[k];
    if (k > 0) {
      const CurveRow& a = valid[k - 1]->row;
      const CurveRow& b = s.end->row;
      s.e_oed = measure::secant_modulus(sigma_v(a), a.void_ratio_eq2, sigma_v(b), b.void_ratio_eq2, e0);
    }
    out.steps.push_back(s);
  }
  // C_c: the last two load steps of the first loading; C_s and E_ur: the largest load to the
  // lowest unload step
  std::vector<const CurveRow*> first_loading, unloading;
  bool unloaded = false;
  for (const StepEnd* s : valid) {
    const Branch b = e.programme[s->step].branch;
    if (b == Branch::unload) unloaded = true;
    if (b == Branch::load && !unloaded) first_loading.push_back(&s->row);
    if (b == Branch::unload) unloading.push_back(&s->row);
  }
  if (first_loading.size() >= 2) {
    out.cc1 = first_loading[first_loading.size() - 2];
    out.cc2 = first_loading.back();
    out.c_c = measure::log_stress_index(sigma_v(*out.cc1), out.cc1->void_ratio_eq2, sigma_v(*out.cc2),
                                        out.cc2->void_ratio_eq2);
    out.k0_target = out.cc2->k0;
  }
  if (!first_loading.empty() && !unloading.empty()) {
    out.cs1 = first_loading.back();
    out.cs2 = unloading.back();
    out.c_s = measure::log_stress_index(sigma_v(*out.cs1), out.cs1->void_ratio_eq2, sigma_v(*out.cs2),
                                        out.cs2->void_ratio_eq2);
    out.e_ur = measure::secant_modulus(sigma_v(*out.cs1), out.cs1->void_ratio_eq2, sigma_v(*out.cs2),
                                       out.cs2->void_ratio_eq2, e0);
  }
  if (!e.is_programme()) {
    std::vector<measure::CurvePoint> pts;
    for (const auto& cv : r.curve) pts.push_back({cv.time, cv.strain, cv.p_top, cv.void_ratio_eq2});
    out.load_steps = measure::load_steps(pts, e.load_steps, e0);
    if (r.target_reached) out.k0_target = r.target.k0;
  }
  return out;
}

void row_json(app::JsonWriter& j, const CurveRow& r, double t0) {
  j.value("time", r.time).value("time_after_start", r.time - t0).value("p_top", r.p_top).value("p_bottom", r.p_bottom);
  j.value("sigma_v", sigma_v(r)).value("displacement", r.displacement).value("strain", r.strain);
  j.value("void_ratio_eq2", r.void_ratio_eq2).value("void_ratio", r.void_ratio).value("k0", r.k0);
}

void point(app::JsonWriter& j, const char* key, const CurveRow* a, const CurveRow* b) {
  j.begin_array(key);
  if (a && b)
    for (const CurveRow* r : {a, b}) j.begin_array().value({}, sigma_v(*r)).value({}, r->void_ratio_eq2).end_array();
  j.end_array();
}

}  // namespace

void OedometerLab::finish(LabContext& x) {
  const auto& cv = r_.curve;
  std::vector<measure::CurvePoint> pts;
  for (const auto& c : cv) pts.push_back({c.time, c.strain, c.p_top, c.void_ratio_eq2});
  const auto tangent = measure::tangent_modulus(pts, e_.tangent_window);
  std::string s =
      "time [s],stage,branch,displacement [m],strain [-],p_top [Pa],p_bottom [Pa],sigma_v [Pa],k0 [-],void_ratio "
      "[-],void_ratio_eq2 [-],e_oed_tangent [Pa]\n";
  for (std::size_t k = 0; k < cv.size(); ++k) {
    // a modulus only where the sample is being loaded: hold and unload rows are no moduli
    // and in a programme only while p_top rises towards its step, not in the hold at the step
    double t = loads(cv[k].branch) && tangent[k] > 0 ? tangent[k] : nan;
    for (const auto& p : e_.programme)
      if (p.stage == stage_name(x, cv[k].stage) && cv[k].p_top >= (1 - e_.pressure_tolerance) * p.pressure) t = nan;
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", g(cv[k].time), app::csv_quote(stage_name(x, cv[k].stage)),
                     to_string(static_cast<Branch>(cv[k].branch)), g(cv[k].displacement), g(cv[k].strain),
                     g(cv[k].p_top), g(cv[k].p_bottom), g(sigma_v(cv[k])), g(cv[k].k0), g(cv[k].void_ratio),
                     g(cv[k].void_ratio_eq2), g(t));
  }
  io::write_atomically(x.out / "oedometer.csv", s);
  if (!e_.is_programme()) return;
  const Results res = analyse(e_, r_);
  std::string t =
      "step [-],stage,branch,target [Pa],sigma_v [Pa],p_top [Pa],displacement [m],strain [-],void_ratio [-],k0 "
      "[-],e_oed [Pa],time [s],settled [-]\n";
  for (std::size_t k = 0; k < res.steps.size(); ++k) {
    const StepEnd& st = *res.steps[k].end;
    const ProgrammeStep& p = e_.programme[st.step];
    t += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", st.step, app::csv_quote(p.stage), to_string(p.branch),
                     g(p.pressure), g(sigma_v(st.row)), g(st.row.p_top), g(st.row.displacement), g(st.row.strain),
                     g(st.row.void_ratio_eq2), g(st.row.k0), g(res.steps[k].e_oed), g(st.row.time), st.settled ? 1 : 0);
  }
  io::write_atomically(x.out / "oedometer_steps.csv", t);
}

void OedometerLab::summary_json(app::JsonWriter& j, LabContext& x) const {
  j.begin_object("oedometer").value("started", r_.started);
  if (!r_.started) {
    j.end_object();
    return;
  }
  const Results res = analyse(e_, r_);
  j.value("area", e_.area())
      .value("start_stage", e_.start)
      .value("t_start", r_.t0)
      .value("grains", r_.grains)
      .value("grain_volume", r_.grain_volume);
  j.value("grain_mass", r_.grain_mass)
      .value("plate_gap_start", r_.h0)
      .value("height_reference", r_.h_ref)
      .value("height_occupied", r_.h_occupied);
  j.value("e0", r_.e0_cylinder).value("e0_occupied", r_.e0_occupied).value("e0_cylinder", r_.e0_cylinder);
  if (!r_.curve.empty()) {
    const CurveRow& last = r_.curve.back();
    j.value("final_time", last.time)
        .value("final_p_top", last.p_top)
        .value("final_displacement", last.displacement)
        .value("final_strain", last.strain);
    j.value("final_void_ratio", last.void_ratio).value("final_void_ratio_eq2", last.void_ratio_eq2);
    double p_max = 0, u_max = 0;
    for (const auto& c : r_.curve) {
      p_max = std::max(p_max, c.p_top);
      u_max = std::max(u_max, c.displacement);
    }
    j.value("max_p_top", p_max).value("max_displacement", u_max);
  }
  if (e_.target_pressure > 0) {
    j.begin_object("target").value("pressure", e_.target_pressure).value("reached", r_.target_reached);
    if (r_.target_reached) row_json(j, r_.target, r_.t0);
    j.end_object();
  }
  j.value("c_c", res.c_c);
  j.value("c_s", res.c_s);
  j.value("e_ur", res.e_ur);
  j.value("k0_target", res.k0_target);
  point(j, "cc_points", res.cc1, res.cc2);
  point(j, "cs_points", res.cs1, res.cs2);
  j.begin_array("load_steps");
  if (e_.is_programme()) {
    for (std::size_t k = 1; k < res.steps.size(); ++k) {
      const CurveRow& a = res.steps[k - 1].end->row;
      const CurveRow& b = res.steps[k].end->row;
      const Branch br = e_.programme[res.steps[k].end->step].branch;
      j.begin_object().value("stage", e_.programme[res.steps[k].end->step].stage).value("branch", to_string(br));
      j.value("p_from", sigma_v(a)).value("p_to", sigma_v(b)).value("e_from", a.void_ratio_eq2);
      j.value("e_to", b.void_ratio_eq2);
      j.value("e_oed", res.steps[k].e_oed);
      j.end_object();
    }
  } else {
    for (const auto& s : res.load_steps)
      j.begin_object()
          .value("p_from", s.p_from)
          .value("p_to", s.p_to)
          .value("e_from", s.e_from)
          .value("e_to", s.e_to)
          .value("e_oed", s.e_oed)
          .end_object();
  }
  j.end_array();
  if (e_.is_programme()) {
    j.value("seating_pressure", e_.seating_pressure);
    j.begin_object("seating")
        .value("plate_lowered", r_.seat_moved)
        .value("coordination_start", r_.seat_z0)
        .value("coordination_min", r_.seat_zmin)
        .value("coordination_min_sampled", r_.seat_zmin_sampled)
        .value("coordination_window", e_.settle_window)
        .value("coordination_drop", r_.seat_z0 > 0 ? 1 - r_.seat_zmin / r_.seat_z0 : 0.0)
        .end_object();
    j.begin_array("steps");
    for (const auto& s : res.steps) {
      j.begin_object()
          .value("stage", e_.programme[s.end->step].stage)
          .value("branch", to_string(e_.programme[s.end->step].branch))
          .value("target", e_.programme[s.end->step].pressure)
          .value("settled", s.end->settled);
      row_json(j, s.end->row, r_.t0);
      j.value("e_oed", s.e_oed);
      j.end_object();
    }
    j.end_array().value("unsettled_steps", r_.unsettled);
  } else {
    j.value("seating_pressure", nan);
  }
  // pressure drops of the loading stages
  j.begin_array("pressure_drops");
  std::int64_t drops = 0;
  for (std::uint32_t stage = 0; stage < x.c.stages.size() + r_.gone.size(); ++stage) {
    std::vector<measure::CurvePoint> sp;
    bool loading = false;
    for (const auto& c : r_.curve)
      if (c.stage == stage) {
        sp.push_back({c.time, c.strain, c.p_top, c.void_ratio_eq2});
        loading = loading || (e_.is_programme() ? loads(c.branch) : false);
      }
    if (!e_.is_programme()) loading = sp.size() >= 3 && sp.back().strain > sp.front().strain;
    if (sp.size() < 3 || !loading) continue;
    for (const auto& d : measure::pressure_drops(sp, e_.drop_threshold)) {
      if (d.p_before < e_.min_pressure) continue;
      j.begin_object()
          .value("stage", stage_name(x, stage))
          .value("time", d.time)
          .value("p_before", d.p_before)
          .value("size", d.size)
          .end_object();
      ++drops;
    }
  }
  j.end_array().value("pressure_drop_count", drops);
  j.value("max_inertial_number", r_.max_inertial).value("rows_above_inertial_limit", r_.rows_inertial);
  j.value("max_balance", r_.max_balance).value("rows_above_balance_limit", r_.rows_balance);
  j.value("quasi_static", r_.rows_inertial == 0 && r_.rows_balance == 0);
  j.value("grains_now", static_cast<std::int64_t>(x.view().particles().n_owned()));
  j.end_object();
}

std::string OedometerLab::summary_text(LabContext&) const {
  if (!r_.started) return "oedometer: the test did not start\n";
  const Results res = analyse(e_, r_);
  std::string s = fmt::format("oedometer: e0 = {:.4f} (H = {:.6g} m", r_.e0_cylinder, r_.h_ref);
  s += e_.height > 0 ? ", the nominal height" : e_.is_programme() ? ", the seated plate gap" : ", the plate gap";
  s += fmt::format("), {:.4f} from the occupied height; {} grains\n", r_.e0_occupied, r_.grains);
  if (e_.target_pressure > 0) {
    if (r_.target_reached)
      s += fmt::format("  {:g} kPa reached at u = {:.4f} mm, strain {:.3f} %, e = {:.4f}\n", e_.target_pressure / 1e3,
                       1e3 * r_.target.displacement, 100 * r_.target.strain, r_.target.void_ratio_eq2);
    else
      s += fmt::format("  target {:g} kPa NOT reached\n", e_.target_pressure / 1e3);
  }
  std::string steps;
  if (e_.is_programme()) {
    for (std::size_t k = 1; k < res.steps.size(); ++k) {
      const Branch b = e_.programme[res.steps[k].end->step].branch;
      if (b != Branch::load || !std::isfinite(res.steps[k].e_oed)) continue;
      steps += fmt::format("{}{:g}", steps.empty() ? "" : ", ", res.steps[k].e_oed / 1e6);
    }
  } else {
    for (const auto& l : res.load_steps) steps += fmt::format("{}{:g}", steps.empty() ? "" : ", ", l.e_oed / 1e6);
  }
  if (!steps.empty()) s += fmt::format("  E_oed per load step [MPa]: {}\n", steps);
  auto num = [](double v, const char* f) {
    return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("-");
  };
  s += fmt::format("  C_c = {}, C_s = {}, E_ur = {} MPa, K0 at the target = {}\n", num(res.c_c, "{:.4f}"),
                   num(res.c_s, "{:.4f}"), num(res.e_ur / 1e6, "{:.4g}"), num(res.k0_target, "{:.3f}"));
  if (e_.is_programme())
    s += fmt::format(
        "  seating at {:g} kPa: coordination {:.3f}, least {:.3f} over {:g} ms ({:.2g} % lower; "
        "least sample {:.3f})\n",
        e_.seating_pressure / 1e3, r_.seat_z0, r_.seat_zmin, 1e3 * e_.settle_window,
        r_.seat_z0 > 0 ? 100 * (1 - r_.seat_zmin / r_.seat_z0) : 0.0, r_.seat_zmin_sampled);
  if (r_.rows_inertial || r_.rows_balance)
    s += fmt::format("  NOT quasi-static: max inertial number {:.3g}, max imbalance {:.3g}\n", r_.max_inertial,
                     r_.max_balance);
  return s;
}

namespace {

void put(app::ByteWriter& o, const CurveRow& c) {
  for (double v : {c.time, c.displacement, c.strain, c.p_top, c.p_bottom, c.k0, c.void_ratio, c.void_ratio_eq2})
    o.f64(v);
  o.u64(c.stage);
  o.u64(c.branch);
}

void get(app::ByteReader& in, CurveRow& c) {
  for (double* v :
       {&c.time, &c.displacement, &c.strain, &c.p_top, &c.p_bottom, &c.k0, &c.void_ratio, &c.void_ratio_eq2})
    *v = in.f64();
  c.stage = static_cast<std::uint32_t>(in.u64());
  c.branch = static_cast<std::uint8_t>(in.u64());
}

}  // namespace

std::vector<std::uint8_t> OedometerLab::encode() const {
  app::ByteWriter o;
  o.u64(r_.started);
  for (double v :
       {r_.t0, r_.u0, r_.h0, r_.h_ref, r_.h_occupied, r_.grain_volume, r_.grain_mass, r_.e0_occupied, r_.e0_cylinder,
        r_.max_inertial, r_.max_balance, r_.step_speed, r_.seat_moved, r_.seat_z0, r_.seat_zmin})
    o.f64(v);
  o.i64(r_.grains);
  o.i64(r_.rows_inertial);
  o.i64(r_.rows_balance);
  o.i64(r_.unsettled);
  for (bool b : {r_.warned_inertial, r_.warned_balance, r_.target_reached, r_.seating}) o.u64(b);
  put(o, r_.target);
  o.u64(r_.curve.size());
  for (const auto& c : r_.curve) put(o, c);
  o.u64(r_.steps.size());
  for (const auto& s : r_.steps) {
    o.u64(s.step);
    put(o, s.row);
    o.u64(s.settled);
  }
  o.u64(r_.samples.size());
  for (double v : r_.samples) o.f64(v);
  o.u64(r_.gone.size());
  for (const auto& g : r_.gone) o.str(g);
  for (double v : {r_.seat_zmin_sampled, r_.seat_zsum, r_.seat_zn, r_.seat_zt0}) o.f64(v);
  return o.b;
}

void OedometerLab::decode(const std::vector<std::uint8_t>& b) {
  app::ByteReader in{b};
  in.what = "the checkpoint's oedometer state";
  OedometerRecord r;
  r.started = in.u64() != 0;
  for (double* v :
       {&r.t0, &r.u0, &r.h0, &r.h_ref, &r.h_occupied, &r.grain_volume, &r.grain_mass, &r.e0_occupied, &r.e0_cylinder,
        &r.max_inertial, &r.max_balance, &r.step_speed, &r.seat_moved, &r.seat_z0, &r.seat_zmin})
    *v = in.f64();
  r.grains = in.i64();
  r.rows_inertial = in.i64();
  r.rows_balance = in.i64();
  r.unsettled = in.i64();
  for (bool* f : {&r.warned_inertial, &r.warned_balance, &r.target_reached, &r.seating}) *f = in.u64() != 0;
  get(in, r.target);
  r.curve.resize(in.count(80));
  for (auto& c : r.curve) get(in, c);
  r.steps.resize(in.count(96));
  for (auto& s : r.steps) {
    s.step = static_cast<std::uint32_t>(in.u64());
    // an index past this case's programme (a run continued with a shorter one) is dropped from the
    // results until remap_stages finds its stage again
    get(in, s.row);
    s.settled = in.u64() != 0;
  }
  r.samples.resize(in.count(8));
  for (auto& v : r.samples) v = in.f64();
  r.gone.resize(in.count(8));
  for (auto& g : r.gone) g = in.str();
  if (in.p < b.size()) {  // written since the seat's block means
    for (double* v : {&r.seat_zmin_sampled, &r.seat_zsum, &r.seat_zn, &r.seat_zt0}) *v = in.f64();
  } else {
    r.seat_zmin_sampled = r.seat_zmin;
  }
  in.done();
  r_ = std::move(r);
}

}  // namespace granum::protocol
