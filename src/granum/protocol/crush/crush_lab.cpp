// The running crushing test: plate placement at the approach, the plate work per step, the
// measurements per series row, the stop criterion (crush_module.hpp, docs/crush.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/core/error.hpp"
#include "granum/measure/contact_energy.hpp"
#include "granum/protocol/crush/bond_view.hpp"
#include "granum/protocol/crush/crush_module.hpp"
#include "granum/sim/simulation.hpp"

namespace granum::protocol {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

bool in_stage(const LabContext& x, const char* name) {
  return x.st.stage < x.c.stages.size() && x.c.stages[x.st.stage].name == name && x.c.stages[x.st.stage].owner >= 0;
}

}  // namespace

std::unique_ptr<LabTest> CrushModule::start(const app::BuiltCase& b) const {
  return std::make_unique<CrushLab>(e_, b.walls.at(e_.top).front(), b.walls.at(e_.bottom).front());
}

std::string CrushLab::series_header() const {
  std::string h;
  for (const char* q :
       {"s [m]", "F_top [N]", "F_bottom [N]", "F [N]", "broken_tension [-]", "broken_shear [-]", "W_plates [J]",
        "E_contact [J]", "E_bond [J]", "E_kin [J]", "E_dissipated [J]", "inertial_number [-]", "balance [-]"})
    h += fmt::format(",crush.{}", q);
  return h;
}

// Plate gap along the axis [m].
double CrushLab::gap_of_plates(const sim::Simulation& sim) const {
  const auto& w = sim.walls();
  return dot(w[static_cast<std::size_t>(top_)].point - w[static_cast<std::size_t>(bottom_)].point, e_.axis);
}

// Work of the plates on the grains over the last step(s), trapezoid per step:
//   dW = -(1/2) (F_prev + F_now) . (x_now - x_prev)   per plate,
// with F the grains' force on the plate (Wall::force) and x its displacement. The force of a step
// is that of the positions after its wall update, so this is the work of the contact forces the
// grains feel along the plate path to second order in dt.
void CrushLab::integrate(const sim::Simulation& sim) {
  if (!r_.started || sim.step_count() == r_.last_step) return;
  const auto& w = sim.walls();
  const walls::Wall& t = w[static_cast<std::size_t>(top_)];
  const walls::Wall& b = w[static_cast<std::size_t>(bottom_)];
  r_.work -= 0.5 * dot(r_.f_top_prev + t.force, t.displacement - r_.x_top_prev);
  r_.work -= 0.5 * dot(r_.f_bot_prev + b.force, b.displacement - r_.x_bot_prev);
  r_.f_top_prev = t.force;
  r_.f_bot_prev = b.force;
  r_.x_top_prev = t.displacement;
  r_.x_bot_prev = b.displacement;
  r_.last_step = sim.step_count();
}

// The start of the approach: the plates are checked (not inside the granule) and put at their
// gaps; s = 0 is where the plate gap equals the granule's extent along the axis.
void CrushLab::start_approach(LabContext& x) {
  const sim::Simulation& sim = x.sim;
  const sim::Simulation& all = x.view();  // every grain; dropped by the first move_wall
  const auto& p = all.particles();
  if (p.n_owned() == 0)
    throw InputError(fmt::format("{}: [crush]: no grains between the plates at the start of the approach", e_.where));
  const auto& walls = sim.walls();
  const walls::Wall& top = walls[static_cast<std::size_t>(top_)];
  const walls::Wall& bot = walls[static_cast<std::size_t>(bottom_)];
  double d_sum = 0, mass = 0, vol = 0, lo = std::numeric_limits<double>::max(), hi = -lo;
  double gap_top = lo, gap_bot = lo;
  std::int64_t worst_top = -1, worst_bot = -1;
  for (index_t s : p.by_id()) {  // id order: the sums do not depend on the store order
    const auto k = static_cast<std::size_t>(s);
    d_sum += 2 * p.radius[k];
    mass += p.mass[k];
    vol += 4.0 / 3.0 * pi * p.radius[k] * p.radius[k] * p.radius[k];
    const double a = dot(p.x[k] - bot.point, e_.axis);
    lo = std::min(lo, a - p.radius[k]);
    hi = std::max(hi, a + p.radius[k]);
    Vec3 n;
    const double gt = top.gap(p.x[k], p.radius[k], n), gb = bot.gap(p.x[k], p.radius[k], n);
    if (gt < gap_top) {
      gap_top = gt;
      worst_top = static_cast<std::int64_t>(p.id[k]);
    }
    if (gb < gap_bot) {
      gap_bot = gb;
      worst_bot = static_cast<std::int64_t>(p.id[k]);
    }
  }
  const double n = static_cast<double>(p.n_owned());
  const auto grains = static_cast<std::int64_t>(p.n_owned());
  r_.d_mean = d_sum / n;
  const double tol = e_.start_tolerance > 0 ? e_.start_tolerance : 0.01 * r_.d_mean;
  if (gap_top < -tol)
    throw InputError(
        fmt::format("{}: [crush] top = '{}': the plate starts inside the granule: grain {} overlaps it by "
                    "{:.6g} m (start_tolerance {:.6g} m); place the plate above the grains",
                    e_.top_where, e_.top, worst_top, -gap_top, tol));
  if (gap_bot < -tol)
    throw InputError(
        fmt::format("{}: [crush] bottom = '{}': the plate starts inside the granule: grain {} overlaps "
                    "it by {:.6g} m (start_tolerance {:.6g} m); place the plate below the grains",
                    e_.bottom_where, e_.bottom, worst_bot, -gap_bot, tol));
  const double want = e_.approach_gap > 0 ? e_.approach_gap : 0.05 * r_.d_mean;
  // mode top: the bottom plate touches the granule, the top one is `want` above it; symmetric:
  // each is want / 2 away. A plate nearer than that stays where it is.
  const double want_top = e_.symmetric ? 0.5 * want : want, want_bot = e_.symmetric ? 0.5 * want : 0.0;
  // the stored energies and the kinetic energy now: moving a plate changes no row before the next step
  const double e_ref =
      measure::contact_energy(all).total() + crush::bond_energy(sim) + sim.kinetic_energy() + sim.rotational_energy();
  auto place = [&](int wall, double gap, double target, const char* which) {
    if (!(gap > target)) return;
    const walls::Wall& w = walls[static_cast<std::size_t>(wall)];
    x.move_wall(wall, (gap - target) * w.normal);  // along its normal, towards the granule
    x.event("crush_place", fmt::format("{} plate '{}' moved by {:.6g} m to {:.4g} m from the granule", which, w.name,
                                       gap - target, target));
  };
  place(top_, gap_top, want_top, "top");
  place(bottom_, gap_bot, want_bot, "bottom");
  r_.started = true;
  r_.t0 = sim.time();
  r_.h_ref = hi - lo;
  r_.d = e_.diameter > 0 ? e_.diameter : r_.h_ref;
  r_.max_s = e_.max_displacement > 0 ? e_.max_displacement : 0.5 * r_.d;
  r_.margin = e_.stop_margin >= 0 ? e_.stop_margin : 0.02 * r_.d;
  r_.mass = mass;
  r_.volume = vol;
  r_.grains = grains;
  r_.bonds0 = crush::bond_counts(sim).intact;
  r_.e_ref = e_ref;
  r_.work = 0;
  r_.f_top_prev = top.force;
  r_.f_bot_prev = bot.force;
  r_.x_top_prev = top.displacement;
  r_.x_bot_prev = bot.displacement;
  r_.last_step = sim.step_count();
  x.event("crush_start",
          fmt::format("{} grains, m = {:.6g} kg, extent along the axis {:.6g} m (d = {:.6g} m), d_mean = {:.6g} m, "
                      "{} bonds; speed {:g} m/s; stop at s = {:.6g} m at the latest",
                      r_.grains, r_.mass, r_.h_ref, r_.d, r_.d_mean, r_.bonds0, e_.speed, r_.max_s));
}

void CrushLab::begin_stage(LabContext& x) {
  if (in_stage(x, "approach")) start_approach(x);
  if (in_stage(x, "compress")) {
    integrate(x.sim);
    r_.compressing = true;
  }
}

CrushRow CrushLab::measure_row(LabContext& x) {
  const sim::Simulation& sim = x.sim;
  integrate(sim);
  const auto& w = sim.walls();
  const walls::Wall& t = w[static_cast<std::size_t>(top_)];
  const walls::Wall& b = w[static_cast<std::size_t>(bottom_)];
  CrushRow row;
  row.time = sim.time();
  row.s = r_.started ? r_.h_ref - gap_of_plates(sim) : nan;
  // compressive forces on the plates, along their inward normals
  row.f_top = 0.0 - dot(t.force, t.normal);  // 0.0 - x: no "-0" in the files
  row.f_bottom = 0.0 - dot(b.force, b.normal);
  row.f = 0.5 * (row.f_top + row.f_bottom);
  const crush::BondCounts bc = crush::bond_counts(sim);
  row.broken_tension = bc.broken_tension;
  row.broken_shear = bc.broken_shear;
  row.work = r_.work;
  row.e_contact = measure::contact_energy(x.view()).total();
  row.e_bond = crush::bond_energy(sim);
  row.e_kin = sim.kinetic_energy() + sim.rotational_energy();
  // I = (v / d) d_mean sqrt(rho / p), p = F / (pi d^2 / 4); v the plates' relative speed
  const double v = std::fabs(dot(t.velocity, t.normal) + dot(b.velocity, b.normal));
  const double rho = r_.volume > 0 ? r_.mass / r_.volume : 0;
  const double p = r_.d > 0 ? row.f / (0.25 * pi * r_.d * r_.d) : 0;
  row.inertial = p > 0 && r_.d > 0 ? v / r_.d * r_.d_mean * std::sqrt(rho / p) : nan;
  row.balance = row.f > 0 ? std::fabs(row.f_top - row.f_bottom) / row.f : nan;
  row.stage = x.st.stage;
  return row;
}

std::string CrushLab::series_columns(LabContext& x) {
  const CrushRow row = measure_row(x);
  if (r_.started) r_.curve.push_back(row);
  const double e_diss = r_.started ? row.work - (row.e_contact + row.e_bond + row.e_kin - r_.e_ref) : nan;
  return fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{}", g(row.s), g(row.f_top), g(row.f_bottom), g(row.f),
                     row.broken_tension, row.broken_shear, g(row.work), g(row.e_contact), g(row.e_bond), g(row.e_kin),
                     g(e_diss), g(row.inertial), g(row.balance));
}

// approach: until s = 0; compress: until F has fallen by stop_drop below its peak with the plates
// stop_margin past it, or s = max_displacement. Checked every step (a few wall reads).
bool CrushLab::stage_done(LabContext& x, const app::StageSpec& s) {
  const sim::Simulation& sim = x.sim;
  integrate(sim);
  if (!r_.started) return false;
  const double sv = r_.h_ref - gap_of_plates(sim);
  if (s.name == "approach") return sv >= 0;
  const auto& w = sim.walls();
  const double f =
      -0.5 * (dot(w[static_cast<std::size_t>(top_)].force, w[static_cast<std::size_t>(top_)].normal) +
              dot(w[static_cast<std::size_t>(bottom_)].force, w[static_cast<std::size_t>(bottom_)].normal));
  if (f > r_.peak_f) {
    r_.peak_f = f;
    r_.peak_s = sv;
  }
  if (r_.peak_f > 0 && f <= (1 - e_.stop_drop) * r_.peak_f && sv - r_.peak_s >= r_.margin) {
    r_.stopped_by_drop = true;
    x.event("crush_stop",
            fmt::format("F = {:.6g} N is {:.3g} % below the peak {:.6g} N (at s = {:.6g} m); s = {:.6g} m", f,
                        100 * (1 - f / r_.peak_f), r_.peak_f, r_.peak_s, sv));
    return true;
  }
  if (sv >= r_.max_s * (1 - 1e-12)) {
    r_.reached_max = true;
    x.event("crush_stop", fmt::format("s = {:.6g} m reached max_displacement; peak F {:.6g} N at s = {:.6g} m", sv,
                                      r_.peak_f, r_.peak_s));
    return true;
  }
  return false;
}

std::string CrushLab::stage_progress(LabContext& x, const app::StageSpec&) {
  if (!r_.started) return {};
  const double sv = r_.h_ref - gap_of_plates(x.sim);
  return fmt::format("s {:.4g} of {:.4g} mm, peak F {:.4g} N", 1e3 * sv, 1e3 * r_.max_s, r_.peak_f);
}

}  // namespace granum::protocol
