// `granum check CASE`: the report of a built case (docs/cli.md), and its run-time estimate.
//
// The estimate is steps x grains x cost per grain-step. The steps come from the stages
// (preflight.hpp: stage_steps), and for the stages a lab test generates from the test
// (LabTestSpec::estimate_steps: [crush] gives the steps expected to a stated displacement and a
// bound). The cost per grain-step is measured: on up to 200 trial steps of the initial grains
// when the case starts with all its grains; otherwise (a pour, grains inserted by a later stage,
// a granule that check does not build) by a calibration run of the case's own contact law,
// material and time step on a dense simple-cubic block of 8 x 8 x 8 grains of the pour's mean
// size (a granule's primary size), touching with an overlap of 1e-4 R (6 contacts per inner grain,
// near the 4-6 of a settled packing), for up to 400 steps or 0.5 s. With [bonds] the trial grains
// and the block are bonded first (the block's touching pairs: 6 bonds per inner grain, near the
// 5.7 of a built granule), so the cost includes the bonds. The planned grain count is used for
// every stage, so a pour stage, whose count grows from 0, is over-estimated: the figure is an
// upper bound of the pour's share. A granule that `granum run` builds costs at most its max_steps
// builder steps on its primaries, at the block's cost without bonds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <fmt/printf.h>
#include <omp.h>

#include "granum/app/check_command.hpp"

#include "granum/app/bond_section.hpp"
#include "granum/app/case_builder.hpp"
#include "granum/app/commands.hpp"
#include "granum/app/pair_table.hpp"
#include "granum/app/particle_insertion.hpp"
#include "granum/app/preflight.hpp"
#include "granum/app/progress.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

namespace {

std::string held(const StageSpec& s) {
  return s.hold_time > 0 ? fmt::format(" at every test over {:g} s", s.hold_time) : std::string();
}

std::string describe_end(const StageSpec& s) {
  switch (s.end) {
    case EndKind::time:
      return fmt::format("after {:g} s", s.value);
    case EndKind::steps:
      return fmt::format("after {:g} steps", s.value);
    case EndKind::kinetic_energy_below:
      return fmt::format("when the kinetic energy is below {:g} J{}", s.value, held(s));
    case EndKind::wall_force_above:
      return fmt::format("when the force ({}) on {} exceeds {:g} N", s.component, s.wall, s.value);
    case EndKind::wall_pressure_above:
      return fmt::format("when the pressure on {} exceeds {:g} Pa", s.wall, s.value);
    case EndKind::wall_displacement:
      return fmt::format("when {} has moved {:g} m", s.wall, s.value);
    case EndKind::kinetic_energy_per_grain_below:
      return fmt::format("when the kinetic energy per grain is below {:g} J{}{}", s.value, held(s),
                         s.poured ? " and all grains are poured" : "");
    case EndKind::poured:
      return "when all grains are poured";
    case EndKind::lab_test:
      return fmt::format("at the lab test's end condition for its {} stage (at most max_time)", s.kind);
  }
  return {};
}

// Seconds per grain and step of `sim` itself, from up to 200 trial steps or 1 s; bonded first
// when the case has [bonds] (the sim is check's own and is dropped after).
double trial_cost(const CaseConfig& c, sim::Simulation& sim) {
  if (c.bonds) create_stage_bonds(c.bonds, sim, c.bonds->at_stage);
  const auto t0 = std::chrono::steady_clock::now();
  sim.compute_forces();
  int k = 0;
  double el = 0;
  for (; k < 200 && el < 1.0; ++k) {
    sim.step();
    el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return k > 0 ? el / k / static_cast<double>(sim.particles().n_owned()) : 0;
}

// Seconds per grain and step of a dense calibration block (see the file comment); 0 if the case
// has no grain material.
double calibration_cost(const CaseConfig& c, const BuiltCase& b, bool bonded) {
  const ParticleSourceSpec* src = nullptr;
  for (const auto& s : c.sources)
    if (s.kind == SourceKind::random || s.kind == SourceKind::lattice || s.kind == SourceKind::granule) {
      src = &s;
      if (s.pour || s.kind == SourceKind::granule) break;
    }
  int mat = -1;
  real_t r = 0;
  if (src && src->kind == SourceKind::granule) {
    mat = b.sim->materials().index_of(src->material);
    r = planned_granule_r_min(*src);
  } else if (src) {
    mat = b.sim->materials().index_of(src->material);
    r = !src->dist.kind.empty() ? 0.5 * std::cbrt(make_distribution(src->dist).mean_d3())
                                : 0.5 * (src->r_min + std::max(src->r_min, src->r_max));
  } else {
    for (int m = 0; m < b.sim->materials().size() && mat < 0; ++m)
      if (!b.sim->materials()[m].rigid) mat = m;
    const auto& ps = b.sim->particles();
    for (std::size_t k = 0; k < ps.n_owned(); ++k) r = std::max(r, ps.radius[k]);
  }
  if (mat < 0 || !(r > 0)) return 0;
  state::MaterialTable mats = b.sim->materials();
  sim::SimulationConfig cfg;
  cfg.law = c.law;
  cfg.gravity = Vec3{};
  cfg.dt = b.dt;
  cfg.skin = c.simulation.skin;
  cfg.local_damping = c.simulation.local_damping;
  cfg.max_overlap = c.simulation.max_overlap;
  sim::Simulation cal(std::move(mats), cfg);
  constexpr int n = 8;
  const real_t a = 2 * r * (1 - 0.5e-4);  // overlap 1e-4 R per contact
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        state::ParticleInit p;
        p.radius = r;
        p.material = mat;
        p.x = Vec3{i * a, j * a, k * a};
        cal.add_particle(p);
      }
  if (bonded && c.bonds) create_stage_bonds(c.bonds, cal, c.bonds->at_stage);
  const auto t0 = std::chrono::steady_clock::now();
  cal.compute_forces();
  int steps = 0;
  double el = 0;
  for (; steps < 400 && el < 0.5; ++steps) {
    cal.step();
    el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return steps > 0 ? el / steps / (n * n * n) : 0;
}

}  // namespace

// Appends the report to `o` as it goes: a blow-up in the trial steps leaves the lines before it.
static void check_report_into(const CaseConfig& c, BuiltCase& b, std::string& o) {
  sim::Simulation& sim = *b.sim;
  real_t mass = 0;
  for (std::size_t k = 0; k < sim.particles().n_owned(); ++k) mass += sim.particles().mass[k];
  o += fmt::sprintf("case:            %s%s\n", c.path.c_str(), c.title.empty() ? "" : (" (" + c.title + ")").c_str());
  o += fmt::sprintf("grains:          %zu at the start, %lld over all sources\n", sim.particles().n_owned(),
                    static_cast<long long>(b.planned_particles));
  o += fmt::sprintf("total mass:      %.6g kg (at the start)\n", mass);
  for (const auto& s : c.sources)
    if (s.kind == SourceKind::granule)
      o += fmt::sprintf(
          "granule:         %s: D = %.6g m, porosity %.4g, %s primaries; built by `granum run`, not by check\n",
          s.where.c_str(), s.granule.diameter, s.granule.porosity,
          s.granule.count > 0 ? std::to_string(s.granule.count).c_str() : "drawn");
  o += fmt::sprintf(
      "materials:       %d; walls: %zu; contact law: %s (normal %s, damping %s, tangential %s, rolling %s)\n",
      sim.materials().size(), sim.walls().size(), c.preset.c_str(), contact::to_string(c.law.normal).c_str(),
      contact::to_string(c.law.damping).c_str(), contact::to_string(c.law.tangential).c_str(),
      contact::to_string(c.law.rolling).c_str());
  for (const auto& line : pair_table_text(pair_table(c, sim))) o += fmt::sprintf("  %s\n", line.c_str());
  o += fmt::sprintf("Rayleigh step:   %.6g s (smallest grain)\n", b.dt_rayleigh);
  o += fmt::sprintf("time step:       %.6g s = %.3g dt_Rayleigh\n", b.dt, b.dt / b.dt_rayleigh);
  // steps: `expected` to each stage's end (a lab test's: to the point it states), `bound` the
  // sum of the bounds (-1 once a stage has none)
  double steps = 0, bound = 0;
  bool open_ended = false, upper = false, lab_expected = false;
  for (std::size_t k = 0; k < c.stages.size(); ++k) {
    const StageSpec& s = c.stages[k];
    bool bounded = false;
    double n = stage_steps(c, b, k, bounded), n_max = n;
    std::string text =
        n < 0 ? "steps unknown (no max_time)" : fmt::format("{}{:.0f} steps", bounded ? "at most " : "", n);
    if (s.end == EndKind::lab_test && s.owner >= 0) {
      const protocol::StepEstimate e =
          c.lab_tests[static_cast<std::size_t>(s.owner)]->estimate_steps(c, b, c.stages[k]);
      if (e.expected >= 0) {
        n = e.expected;
        n_max = e.at_most;
        bounded = false;
        lab_expected = lab_expected || e.at_most != e.expected;
        text = e.at_most == e.expected ? fmt::format("{:.0f} steps ({})", n, e.basis) : "steps " + e.basis;
      }
    }
    if (n < 0)
      open_ended = true;
    else
      steps += n;
    bound = bound < 0 || n_max < 0 ? -1 : bound + n_max;
    upper = upper || bounded;
    o += fmt::sprintf("stage %zu:         %s%s ends %s; %s\n", k + 1, s.name.c_str(),
                      s.kind.empty() ? "" : (" [" + s.kind + "]").c_str(), describe_end(s).c_str(), text.c_str());
  }
  for (const auto& l : c.lab_tests) o += fmt::sprintf("%s", l->check_text().c_str());
  for (const auto& w : b.warnings) o += fmt::sprintf("warning:         %s\n", w.c_str());
  // trial steps on the initial grains (they also catch an immediate blow-up); a calibration block
  // when grains are still to come (a pour, a granule)
  const bool later = b.planned_particles > static_cast<std::int64_t>(sim.particles().n_owned());
  double cost = sim.particles().n_owned() > 0 ? trial_cost(c, sim) : 0;
  if (later || cost <= 0) cost = calibration_cost(c, b, true);
  const double grains = static_cast<double>(std::max<std::int64_t>(b.planned_particles, 1));
  // "about" once a lab test's expected count is in (then the sum of the bounds follows)
  const char* qual = open_ended ? "at least " : (lab_expected ? "about " : (upper ? "at most " : ""));
  const std::string bound_text =
      lab_expected && !open_ended && bound > steps ? fmt::format(" (at most {:.0f})", bound) : std::string();
  o += fmt::sprintf("estimated steps: %s%.0f%s\n", qual, steps, bound_text.c_str());
  if (cost > 0) {
    std::string source = later ? "calibration block of 512 grains" : "measured on the first grains";
    if (c.bonds) source += ", bonded";
    if (later && b.planned_particles > 0 &&
        std::any_of(c.sources.begin(), c.sources.end(), [](const auto& s) { return s.pour; }))
      source += "; the pour counted at its full grain count";
    o += fmt::sprintf(
        "estimated time:  %s%s%s for %.0f grains at %.3g s per grain-step (%d threads; %s)\n", qual,
        format_duration(steps * grains * cost).c_str(),
        bound_text.empty() ? "" : fmt::format(" (at most {})", format_duration(bound * grains * cost)).c_str(), grains,
        cost, omp_get_max_threads(), source.c_str());
  }
  // the granule builds `granum run` does first (check does not build): bounded by max_steps
  const bool granules =
      std::any_of(c.sources.begin(), c.sources.end(), [](const auto& s) { return s.kind == SourceKind::granule; });
  const double build_cost = granules ? calibration_cost(c, b, false) : 0;
  for (std::size_t k = 0; k < c.sources.size(); ++k) {
    const ParticleSourceSpec& s = c.sources[k];
    if (s.kind != SourceKind::granule || !(build_cost > 0)) continue;
    const double n = static_cast<double>(s.granule.count > 0 ? s.granule.count : b.planned_particles);
    o += fmt::sprintf(
        "granule build:   %s: at most %s (max_steps = %lld builder steps on %.0f primaries at %.3g s per "
        "grain-step, the block's cost without bonds); the builds measured took 7,000-37,000 steps "
        "(docs/models/granule_builder.md), about %s at 37,000\n",
        s.where.c_str(), format_duration(static_cast<double>(s.granule.max_steps) * n * build_cost).c_str(),
        static_cast<long long>(s.granule.max_steps), n, build_cost,
        format_duration(std::min<double>(37000, static_cast<double>(s.granule.max_steps)) * n * build_cost).c_str());
  }
  o += fmt::sprintf("ok\n");
}

std::string check_report(const CaseConfig& c, BuiltCase& b) {
  std::string o;
  check_report_into(c, b, o);
  return o;
}

int check_case(const CaseConfig& c, BuiltCase& b) {
  std::string o;
  try {
    check_report_into(c, b, o);
  } catch (...) {  // the report up to a blow-up of the trial steps, before the error
    std::fputs(o.c_str(), stdout);
    std::fflush(stdout);
    throw;
  }
  std::fputs(o.c_str(), stdout);
  return exit_ok;
}

}  // namespace granum::app
