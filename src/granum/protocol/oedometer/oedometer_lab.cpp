// The running oedometer: measurements per series row, the load programme (plate placement,
// seating, a servo per step, the settlement criterion), oedometer.csv and oedometer_steps.csv,
// the summary (docs/oedometer.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granum/app/byte_codec.hpp"
#include "granum/app/case_builder.hpp"
#include "granum/app/case_config.hpp"
#include "granum/app/csv_log.hpp"
#include "granum/app/runner_state.hpp"
#include "granum/io/atomic_file.hpp"
#include "granum/measure/oedometer.hpp"
#include "granum/measure/oedometer_analysis.hpp"
#include "granum/measure/wall_load.hpp"
#include "granum/protocol/oedometer/oedometer_module.hpp"

namespace granum::protocol {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) { return fmt::format("{:.10g}", v); }

measure::OedometerCell cell_of(const OedometerSpec& e, int top, int bottom, int side) {
  measure::OedometerCell cell;
  cell.top = top;
  cell.bottom = bottom;
  cell.side = side;
  cell.area = e.area();
  cell.side_radius = e.radius;
  return cell;
}

// Sums over the grains in id order: the same bits on any rank count (LabContext::view).
double mean_diameter(const state::ParticleStore& p) {
  double d = 0;
  for (index_t k : p.by_id()) d += 2 * p.radius[static_cast<std::size_t>(k)];
  return p.n_owned() ? d / static_cast<double>(p.n_owned()) : 0;
}

double total_mass(const state::ParticleStore& p) {
  double m = 0;
  for (index_t k : p.by_id()) m += p.mass[static_cast<std::size_t>(k)];
  return m;
}

bool loads(Branch b) { return b == Branch::load || b == Branch::reload; }

}  // namespace

std::unique_ptr<LabTest> OedometerModule::start(const app::BuiltCase& b) const {
  const int side = e_.side.empty() ? -1 : b.walls.at(e_.side).front();
  return std::make_unique<OedometerLab>(e_, b.walls.at(e_.top).front(), b.walls.at(e_.bottom).front(), side);
}

std::string OedometerLab::series_header() const {
  std::string h;
  for (const char* q : {"p_top [Pa]", "p_bottom [Pa]", "sigma_r [Pa]", "k0 [-]", "f_side_z [N]", "weight [N]",
                        "height [m]", "displacement [m]", "strain [-]", "void_ratio [-]", "void_ratio_eq2 [-]",
                        "porosity [-]", "inertial_number [-]", "balance [-]", "grains [-]", "grain_volume [m^3]"})
    h += fmt::format(",oedo.{}", q);
  return h;
}

double OedometerLab::top_displacement(const sim::Simulation& s) const {
  const walls::Wall& w = s.walls()[static_cast<std::size_t>(top_)];
  return dot(w.displacement, w.normal);
}

int OedometerLab::programme_step(const LabContext& x) const {
  if (x.st.stage >= x.c.stages.size()) return -1;
  const std::string& name = x.c.stages[x.st.stage].name;
  for (std::size_t k = 0; k < e_.programme.size(); ++k)
    if (e_.programme[k].stage == name) return static_cast<int>(k);
  return -1;
}

Branch OedometerLab::branch_of(const LabContext& x, std::uint32_t stage) const {
  if (stage >= x.c.stages.size()) return Branch::other;
  for (const auto& p : e_.programme)
    if (p.stage == stage_name(x, stage)) return p.branch;
  return Branch::other;
}

void OedometerLab::start_reference(LabContext& x) {
  const sim::Simulation& sim = x.view();
  const auto o = measure::measure_oedometer(sim, cell_of(e_, top_, bottom_, side_));
  const walls::Wall& bot = sim.walls()[static_cast<std::size_t>(bottom_)];
  const auto& p = sim.particles();
  double top = 0;
  for (std::size_t k = 0; k < p.n_owned(); ++k) top = std::max(top, dot(p.x[k] - bot.point, bot.normal) + p.radius[k]);
  const double mass = total_mass(p);
  const double area = e_.area();
  r_.started = true;
  r_.t0 = sim.time();
  r_.u0 = top_displacement(sim);
  r_.h0 = o.height;
  r_.h_ref = e_.height > 0 ? e_.height : o.height;
  r_.h_occupied = top;
  r_.grain_volume = o.grain_volume;
  r_.grain_mass = mass;
  r_.grains = static_cast<std::int64_t>(p.n_owned());
  r_.e0_occupied = o.grain_volume > 0 ? (area * top - o.grain_volume) / o.grain_volume : 0;
  r_.e0_cylinder = o.grain_volume > 0 ? (area * r_.h_ref - o.grain_volume) / o.grain_volume : 0;
  if (!r_.steps.empty() && e_.programme[r_.steps.back().step].branch == Branch::seat) {
    CurveRow& seated = r_.steps.back().row;  // the reference itself: u = 0, e = e0
    seated.displacement = seated.strain = 0;
    seated.void_ratio_eq2 = r_.e0_cylinder;
  }
  x.event(
      "oedometer_start",
      fmt::format("{} grains, V_gr = {:.6g} m^3, m = {:.6g} kg; e0 = {:.4f} from the occupied height {:.6g} m, e0 = "
                  "{:.4f} from the cylinder volume (H = {:.6g} m); plate gap {:.6g} m; p_top = {:.4g} Pa",
                  r_.grains, r_.grain_volume, r_.grain_mass, r_.e0_occupied, r_.h_occupied, r_.e0_cylinder, r_.h_ref,
                  r_.h0, o.p_top));
}

// Lowers the plate to seat_gap above the highest grain, as a technician puts the cap on the
// sample: the seating then starts from a small gap at a quasi-static speed instead of a long
// approach through empty space.
void OedometerLab::seat_plate(LabContext& x) {
  const sim::Simulation& sim = x.sim;
  const walls::Wall& w = sim.walls()[static_cast<std::size_t>(top_)];
  double gap = std::numeric_limits<double>::max(), want = 0;
  std::size_t grains = 0;
  {
    const auto& p = x.view().particles();  // not used past move_wall, which drops the replica
    grains = p.n_owned();
    for (std::size_t k = 0; k < p.n_owned(); ++k) {
      Vec3 n;
      gap = std::min(gap, static_cast<double>(w.gap(p.x[k], p.radius[k], n)));
    }
    want = e_.seat_gap > 0 ? e_.seat_gap : 0.05 * mean_diameter(p);
  }
  r_.seating = true;
  r_.seat_moved = 0;
  r_.seat_z0 = sim.coordination_number();
  r_.seat_zmin = r_.seat_zmin_sampled = r_.seat_z0;
  r_.seat_zsum = r_.seat_zn = 0;
  r_.seat_zt0 = sim.time();
  if (grains == 0 || !(gap > want)) return;
  x.move_wall(top_, (gap - want) * w.normal);  // the normal points into the sample
  r_.seat_moved = gap - want;
  x.event("seat", fmt::format("top plate lowered by {:.6g} m to {:.4g} m above the highest grain; coordination {:.4f}",
                              gap - want, want, r_.seat_z0));
}

// Grains that move faster than the seating plate are settling, not at rest: the seat then
// measures their creep as compression, and the coordination it reports falls with it.
void OedometerLab::warn_if_moving(LabContext& x) {
  const sim::Simulation& sim = x.sim;
  const auto& p = x.view().particles();
  if (p.n_owned() == 0) return;
  const double mass = total_mass(p);
  const double n = static_cast<double>(p.n_owned());
  const double v = step_speed(x, 0);
  const double rest = 0.5 * (mass / n) * v * v;
  const double ke = (sim.kinetic_energy() + sim.rotational_energy()) / n;
  if (ke > rest)
    x.warn(
        fmt::format("oedometer: the sample is not at rest when the plate is seated: kinetic energy per grain "
                    "{:.3g} J against {:.3g} J for the mean grain at the seating plate's speed {:.3g} m/s; the "
                    "seat then measures the sample settling. End the stage before the seat at a lower "
                    "kinetic_energy_per_grain_below (and a min_time of a few grain fall times)",
                    ke, rest, v));
}

// The plate's speed limit: the inertial number I = (v / h) d_mean sqrt(rho / p) held at half its
// limit (GDR MiDi 2004, Eur. Phys. J. E; docs/references.md) at the step's lower target pressure
// (the seating pressure for the seat), unless max_speed is given. (Holding I at the stress carried
// while the plate finds the sample, a few tens of pascals, makes the plate creep while the loose
// top of the sample yields under it again and again. Measured on Sample 1 (examples/oedometer):
// the seat then took 0.94 s instead of 0.15 s and the coordination's 10 ms mean still fell 16 %,
// against 19 % at this speed.)
double OedometerLab::step_speed(LabContext& x, int k) const {
  if (e_.max_speed > 0) return e_.max_speed;
  const sim::Simulation& sim = x.view();
  const auto o = measure::measure_oedometer(sim, cell_of(e_, top_, bottom_, side_));
  const double mass = total_mass(sim.particles());
  const double rho = o.grain_volume > 0 ? mass / o.grain_volume : 0;
  const double d = mean_diameter(sim.particles());
  const double p = k == 0 ? e_.programme[0].pressure
                          : std::min(e_.programme[static_cast<std::size_t>(k)].pressure,
                                     e_.programme[static_cast<std::size_t>(k - 1)].pressure);
  // The seat's plate first pushes the loose top of the sample into it at tens of pascals, far
  // below the seating pressure this speed is sized for, and a loose sample then yields in bursts
  // (stick-slip: p_top and p_bottom rise together to ~1.5 kPa and fall back to the grains' weight
  // about once per millisecond). How many contacts open depends on how fast the plate drives that:
  // measured on Sample 1 (examples/oedometer, 1 ms means of the coordination number against its
  // value at the seat's start): 40 % lower at 4 times this speed, 24 % at it, 12 % at half of it,
  // 14 % at 0.35 of it (the slower seat is also longer, while the sample settles on its own).
  // seat_speed_factor slows the seat alone.
  const double f = k == 0 ? e_.seat_speed_factor : 1;
  return rho > 0 && d > 0 && p > 0 ? f * 0.5 * e_.inertial_limit * o.height * std::sqrt(p / rho) / d : 0;
}

void OedometerLab::set_step_servo(LabContext& x, int k, double speed) {
  r_.step_speed = speed;
  app::ServoSpec sv;
  sv.pressure = e_.programme[static_cast<std::size_t>(k)].pressure;
  sv.area = e_.area();
  sv.alpha = e_.servo_alpha;
  sv.accel_time = e_.speed_ramp_time;
  sv.max_speed = speed;
  // A gradual seating load (seat_ramp_time): measured on Sample 1 (examples/oedometer), a 0.3 s
  // ramp ends the seat with the coordination 0.8 % below its value under the grains' weight,
  // against 8.9 % when the target is 2 kPa from the start; the transient fall while the loose top
  // yields is smaller too (20.5 % instead of 24.4 %, 1 ms means), the seat twice as long.
  if (e_.programme[static_cast<std::size_t>(k)].branch == Branch::seat) sv.ramp_time = e_.seat_ramp_time;
  x.set_servo(top_, sv);
}

void OedometerLab::begin_stage(LabContext& x) {
  const int k = programme_step(x);
  if (k >= 0) {
    r_.samples.clear();
    if (e_.programme[static_cast<std::size_t>(k)].branch == Branch::seat) {
      seat_plate(x);
      warn_if_moving(x);
    }
    set_step_servo(x, k, step_speed(x, k));
  }
  if (x.c.stages[x.st.stage].name == e_.start) start_reference(x);
}

void OedometerLab::resume(LabContext& x) {
  const int k = programme_step(x);
  if (k < 0 || !x.st.stage_started) return;
  set_step_servo(x, k, r_.step_speed);
}

CurveRow OedometerLab::measure_row(LabContext& x, double& inertial, double& balance) const {
  const sim::Simulation& sim = x.view();
  const auto o = measure::measure_oedometer(sim, cell_of(e_, top_, bottom_, side_));
  const double area = e_.area();
  const double u = r_.started ? top_displacement(sim) - r_.u0 : 0;
  const double strain = r_.started ? u / r_.h_ref : 0;
  // inertial number I = eps_dot d_mean sqrt(rho / p), eps_dot from the plates' speeds into the sample
  const auto& w = sim.walls();
  const walls::Wall& top = w[static_cast<std::size_t>(top_)];
  const walls::Wall& bot = w[static_cast<std::size_t>(bottom_)];
  const double rate =
      o.height > 0 ? std::fabs(dot(top.velocity, top.normal) + dot(bot.velocity, bot.normal)) / o.height : 0;
  const auto& p = sim.particles();
  const double rho = o.grain_volume > 0 ? total_mass(p) / o.grain_volume : 0;
  inertial = o.p_top > 0 ? rate * mean_diameter(p) * std::sqrt(rho / o.p_top) : nan;
  balance = o.p_bottom > 0 ? (o.p_top + o.weight / area - o.f_side_z / area - o.p_bottom) / o.p_bottom : nan;
  CurveRow row;
  row.time = sim.time();
  row.displacement = u;
  row.strain = strain;
  row.p_top = o.p_top;
  row.p_bottom = o.p_bottom;
  row.k0 = o.k0;
  row.void_ratio = o.void_ratio;
  row.void_ratio_eq2 = r_.started ? r_.e0_cylinder - strain * (1 + r_.e0_cylinder) : nan;
  row.stage = x.st.stage;
  row.branch = static_cast<std::uint8_t>(branch_of(x, x.st.stage));
  return row;
}

std::string OedometerLab::series_columns(LabContext& x) {
  const sim::Simulation& sim = x.view();
  const auto o = measure::measure_oedometer(sim, cell_of(e_, top_, bottom_, side_));
  double inertial = 0, balance = 0;
  CurveRow row = measure_row(x, inertial, balance);
  if (r_.started) {
    if (!e_.is_programme() && branch_of(x, row.stage) == Branch::other) {
      // explicit stages: a row is on the loading branch while the plate moves in
      const walls::Wall& top = sim.walls()[static_cast<std::size_t>(top_)];
      const double v = dot(top.velocity, top.normal);
      row.branch = static_cast<std::uint8_t>(v > 0 ? Branch::load : v < 0 ? Branch::unload : Branch::hold);
    }
    r_.curve.push_back(row);
    if (!e_.is_programme() && e_.target_pressure > 0 && !r_.target_reached &&
        o.p_top >= e_.target_pressure * (1 - 1e-12)) {
      r_.target_reached = true;
      r_.target = row;
      x.event("target_pressure",
              fmt::format("p_top = {:.6g} Pa reached at u = {:.6g} m (strain {:.4g} %), e = {:.4f} (Eq. 2), {:.6g} s "
                          "after the start",
                          o.p_top, row.displacement, 100 * row.strain, row.void_ratio_eq2, sim.time() - r_.t0));
    }
    if (o.p_top >= e_.min_pressure && o.p_top > 0) {
      const double area = e_.area();
      if (std::isfinite(inertial)) {
        r_.max_inertial = std::max(r_.max_inertial, inertial);
        if (inertial > e_.inertial_limit) {
          ++r_.rows_inertial;
          if (!r_.warned_inertial) {
            r_.warned_inertial = true;
            x.warn(
                fmt::format("oedometer: inertial number I = {:.3g} > {:g} at p_top = {:.4g} Pa: the compression "
                            "is not quasi-static; move the plate slower",
                            inertial, e_.inertial_limit, o.p_top));
          }
        }
      }
      if (std::isfinite(balance)) {
        r_.max_balance = std::max(r_.max_balance, std::fabs(balance));
        if (std::fabs(balance) > e_.balance_limit) {
          ++r_.rows_balance;
          if (!r_.warned_balance) {
            r_.warned_balance = true;
            x.warn(fmt::format(
                "oedometer: force balance off by {:.3g} % (p_top + W/A - F_side,z/A = {:.6g} Pa "
                "against p_bottom = {:.6g} Pa; limit {:g} %): the sample is not in quasi-static "
                "equilibrium",
                100 * balance, o.p_top + o.weight / area - o.f_side_z / area, o.p_bottom, 100 * e_.balance_limit));
          }
        }
      }
    }
  }
  return fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", g(o.p_top), g(o.p_bottom), g(o.sigma_r),
                     g(o.k0), g(o.f_side_z), g(o.weight), g(o.height), g(row.displacement), g(row.strain),
                     g(o.void_ratio), g(row.void_ratio_eq2), g(o.porosity), g(inertial), g(balance),
                     sim.particles().n_owned(), g(o.grain_volume));
}

void OedometerLab::sample_seat_coordination(const sim::Simulation& sim) {
  const double z = sim.coordination_number();
  r_.seat_zmin_sampled = std::min(r_.seat_zmin_sampled, z);
  r_.seat_zsum += z;
  r_.seat_zn += 1;
  if (sim.time() - r_.seat_zt0 >= e_.settle_window - 0.5 * sim.dt()) {
    r_.seat_zmin = std::min(r_.seat_zmin, r_.seat_zsum / r_.seat_zn);
    r_.seat_zsum = r_.seat_zn = 0;
    r_.seat_zt0 = sim.time();
  }
}

// Settled: over the last settle_window, p_top within pressure_tolerance of the step's pressure
// at every sample, and the plate's mean strain rate |du/dt| / H below settlement_rate.
bool OedometerLab::stage_done(LabContext& x, const app::StageSpec&) {
  const int k = programme_step(x);
  if (k < 0) return false;
  const sim::Simulation& sim = x.sim;
  const std::int64_t steps = sim.step_count() - x.st.stage_step0;
  if (steps % e_.check_every != 0) return false;
  const double t = sim.time();
  const double p = measure::wall_load(sim, top_).normal / e_.area();
  r_.samples.insert(r_.samples.end(), {t, top_displacement(sim), p});
  if (r_.seating) sample_seat_coordination(sim);
  const double window = e_.settle_window, half = 0.5 * sim.dt();
  std::size_t first = 0;  // drop the samples before the window, keeping the one at its start
  while (first + 3 < r_.samples.size() && r_.samples[first + 3] <= t - window + half) first += 3;
  r_.samples.erase(r_.samples.begin(), r_.samples.begin() + static_cast<std::ptrdiff_t>(first));
  const double t_old = r_.samples[0];
  if (t - t_old < window - half) return false;
  const double target = e_.programme[static_cast<std::size_t>(k)].pressure;
  for (std::size_t j = 0; j < r_.samples.size(); j += 3)
    if (std::fabs(r_.samples[j + 2] - target) > e_.pressure_tolerance * target) return false;
  const double h =
      r_.h_ref > 0 ? r_.h_ref : measure::measure_oedometer(x.view(), cell_of(e_, top_, bottom_, side_)).height;
  const double rate = std::fabs(r_.samples[r_.samples.size() - 2] - r_.samples[1]) / (h * (t - t_old));
  return rate < e_.settlement_rate;
}

std::string OedometerLab::stage_progress(LabContext& x, const app::StageSpec&) {
  const int k = programme_step(x);
  if (k < 0) return {};
  const double p = measure::wall_load(x.sim, top_).normal / e_.area();
  return fmt::format("p_top {:.4g} of {:.4g} kPa", p / 1e3, e_.programme[static_cast<std::size_t>(k)].pressure / 1e3);
}

void OedometerLab::end_stage(LabContext& x, const std::string& reason) {
  const std::uint32_t stage = x.st.stage;
  const int k = programme_step(x);
  if (k >= 0) {
    const ProgrammeStep& s = e_.programme[static_cast<std::size_t>(k)];
    double inertial = 0, balance = 0;
    StepEnd end;
    end.step = static_cast<std::uint32_t>(k);
    end.row = measure_row(x, inertial, balance);
    end.settled = reason == "condition";
    r_.steps.push_back(end);
    if (!end.settled) {
      ++r_.unsettled;
      x.warn(
          fmt::format("oedometer: step '{}' ({:g} kPa) did not settle within max_step_time = {:g} s (p_top {:.4g} "
                      "kPa); the test is incomplete",
                      s.stage, s.pressure / 1e3, e_.max_step_time, end.row.p_top / 1e3));
    }
    if (s.branch == Branch::seat) {
      r_.seating = false;
      if (r_.seat_zmin == r_.seat_z0 && r_.seat_zn > 0)  // a seat shorter than one block
        r_.seat_zmin = std::min(r_.seat_zmin, r_.seat_zsum / r_.seat_zn);
      const double drop = r_.seat_z0 > 0 ? 1 - r_.seat_zmin / r_.seat_z0 : 0;
      x.event("seated",
              fmt::format("p_top = {:.4g} Pa; coordination {:.4f} at the start, least {:.4f} over {:g} s "
                          "({:.3g} % lower; least sample {:.4f})",
                          end.row.p_top, r_.seat_z0, r_.seat_zmin, e_.settle_window, 100 * drop, r_.seat_zmin_sampled));
    } else if (s.branch == Branch::load && s.pressure == e_.target_pressure && end.settled && !r_.target_reached) {
      r_.target_reached = true;
      r_.target = end.row;
      x.event("target_pressure",
              fmt::format("settled at p_top = {:.6g} Pa: u = {:.6g} m (strain {:.4g} %), e = {:.4f} "
                          "(Eq. 2)",
                          end.row.p_top, end.row.displacement, 100 * end.row.strain, end.row.void_ratio_eq2));
    }
  }
  // pressure drops in loading stages only: unloading is an intended fall
  if (!r_.started) return;
  std::vector<measure::CurvePoint> pts;
  for (const auto& c : r_.curve)
    if (c.stage == stage) pts.push_back({c.time, c.strain, c.p_top, c.void_ratio_eq2});
  const bool loading =
      e_.is_programme() ? loads(branch_of(x, stage)) : pts.size() >= 3 && pts.back().strain > pts.front().strain;
  if (!loading || pts.size() < 3) return;
  for (const auto& d : measure::pressure_drops(pts, e_.drop_threshold))
    if (d.p_before >= e_.min_pressure)
      x.event("pressure_drop", fmt::format("at t = {:.8g} s: p_top fell by {:.6g} Pa from {:.6g} Pa ({:.3g} %)", d.time,
                                           d.size, d.p_before, 100 * d.size / d.p_before));
}

std::string OedometerLab::stage_name(const LabContext& x, std::uint32_t stage) const {
  const std::size_t n = x.c.stages.size();
  if (stage < n) return x.c.stages[stage].name;
  return stage - n < r_.gone.size() ? r_.gone[stage - n] : std::string("?");
}

void OedometerLab::remap_stages(LabContext& x, const std::vector<std::string>& old_names) {
  const std::size_t n_old = old_names.size();
  std::vector<std::string> names;  // every stage a row may name: the old case's, then those gone before
  names.insert(names.end(), old_names.begin(), old_names.end());
  names.insert(names.end(), r_.gone.begin(), r_.gone.end());
  std::vector<std::string> gone;
  std::vector<std::uint32_t> to(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::size_t j = 0;
    while (j < x.c.stages.size() && x.c.stages[j].name != names[i]) ++j;
    if (j == x.c.stages.size() || i >= n_old) {  // gone: its name is kept after the case's stages
      auto g = std::find(gone.begin(), gone.end(), names[i]);
      if (g == gone.end()) g = gone.insert(gone.end(), names[i]);
      j = x.c.stages.size() + static_cast<std::size_t>(g - gone.begin());
    }
    to[i] = static_cast<std::uint32_t>(j);
  }
  auto map = [&](std::uint32_t s) { return s < to.size() ? to[s] : s; };
  for (auto& c : r_.curve) c.stage = map(c.stage);
  r_.target.stage = map(r_.target.stage);
  std::vector<StepEnd> kept;
  for (auto s : r_.steps) {  // a step is its stage's name in the new programme
    s.row.stage = map(s.row.stage);
    const std::string name =
        s.row.stage < to.size() || s.row.stage < x.c.stages.size() + gone.size()
            ? (s.row.stage < x.c.stages.size() ? x.c.stages[s.row.stage].name : gone[s.row.stage - x.c.stages.size()])
            : std::string();
    for (std::size_t k = 0; k < e_.programme.size(); ++k)
      if (e_.programme[k].stage == name) {
        s.step = static_cast<std::uint32_t>(k);
        kept.push_back(s);
        break;
      }
  }
  r_.steps = kept;
  r_.gone = gone;
  // a raised (or changed) target is not reached by the old one's row
  const double tol = e_.is_programme() ? e_.pressure_tolerance : 1e-12;
  if (r_.target_reached &&
      (e_.target_pressure <= 0 ||
       (e_.is_programme() ? std::fabs(r_.target.p_top - e_.target_pressure) > tol * e_.target_pressure
                          : r_.target.p_top < e_.target_pressure * (1 - tol))))
    r_.target_reached = false;
}

std::string OedometerLab::missed() const {
  if (e_.target_pressure > 0 && !r_.target_reached)
    return fmt::format("the oedometer did not reach target_pressure = {:g} Pa", e_.target_pressure);
  if (r_.unsettled > 0)
    return fmt::format("{} oedometer load step(s) did not settle within max_step_time", r_.unsettled);
  return {};
}

}  // namespace granum::protocol
