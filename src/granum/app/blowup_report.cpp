#include "granum/app/blowup_report.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"

namespace granum::app {

namespace {

struct Cause {
  double score;
  std::string text;
};

}  // namespace

std::string explain_blow_up(const std::string& engine_message, const CaseConfig& c, const sim::Simulation& sim,
                            const RunnerState& st) {
  // the engine's generic sentence ("... are the usual causes") gives way to the ranking
  std::string msg = engine_message;
  const auto cut = msg.find("; a step above about 0.3 of it");
  if (cut != std::string::npos) msg.erase(cut);

  const auto& p = sim.particles();
  const double max_overlap = sim.config().max_overlap, dt = sim.dt();
  // the fastest finite grain, and the speed scale v_c of its material and size
  std::size_t kf = 0;
  double v_max = 0;
  for (std::size_t k = 0; k < p.n_owned(); ++k) {
    const double v = norm(p.v[k]);
    if (std::isfinite(v) && v > v_max) {
      v_max = v;
      kf = k;
    }
  }
  double v_c = 0;
  if (p.n_owned()) {
    const state::Material& m = sim.materials()[p.material[kf]];
    const double e_star = m.E / (1 - m.nu * m.nu), r = p.radius[kf], mass = p.mass[kf];
    const double dc = max_overlap * r;
    v_c = std::sqrt(16 * e_star * std::sqrt(r) * dc * dc * std::sqrt(dc) / (15 * mass));
  }
  const double overlap = sim.diagnostics().max_overlap_ratio;

  std::vector<Cause> causes;
  if (v_c > 0) {
    // too soft for the speeds (grains hit at more than v_c), or for the load (a slow overlap)
    double s = v_max / v_c;
    if (std::isfinite(overlap) && overlap > max_overlap)
      s = std::max(s, overlap / max_overlap * (1 - std::min(1.0, v_max / v_c)));
    causes.push_back({s, fmt::format("stiffness: the fastest grain moves at {:.3g} m/s, {:.2g} of v_c = {:.3g} m/s "
                                     "(the impact speed at which these grains reach max_overlap = {:g}), the worst "
                                     "overlap is {:.3g} of a radius: the grains are too soft for these speeds or "
                                     "loads; raise youngs_modulus, or lower the load (servo pressure, wall force, "
                                     "gravity, drop height)",
                                     v_max, v_max / v_c, v_c, max_overlap, overlap)});
  }
  double v_wall = 0;
  std::string wall_name;
  for (const auto& w : sim.walls())
    if (norm(w.velocity) > v_wall) {
      v_wall = norm(w.velocity);
      wall_name = w.name;
    }
  if (v_c > 0 && v_wall > 0)
    causes.push_back({v_wall / v_c, fmt::format("wall speed: wall '{}' moves at {:.3g} m/s, {:.2g} of v_c = {:.3g} m/s "
                                                "(the impact speed at which a Hertz contact reaches max_overlap); "
                                                "slow the wall (velocity, servo max_speed)",
                                                wall_name, v_wall, v_wall / v_c, v_c)});
  // the last insertion of grains that may overlap: a file or dump source with a raised
  // overlap_tolerance (generated and poured grains are placed without overlap, and imports are
  // checked against their tolerance), at the start of the current stage
  double tol = 0;
  if (st.stage < c.stages.size())
    for (const auto& s : c.sources)
      if ((s.kind == SourceKind::file || s.kind == SourceKind::dump) &&
          (s.stage == c.stages[st.stage].name || (st.stage == 0 && s.stage.empty())))
        tol = std::max<double>(tol, overlap_tolerance_of(s));
  if (tol > 0) {
    const double steps = (sim.time() - st.stage_t0) / dt;
    if (steps < 500)
      causes.push_back({std::min(2.0, tol / (0.1 * max_overlap)) * (1 - steps / 500),
                        fmt::format("overlaps at insertion: the blow-up comes {:.0f} steps after grains were imported "
                                    "with overlap_tolerance = {:g}; let them start apart (a lower tolerance, or fix "
                                    "the file)",
                                    steps, tol)});
  }
  // the time step: against the Rayleigh step, and the travel per step against the engine's limit
  const double ratio = st.dt_rayleigh > 0 ? dt / st.dt_rayleigh : 0;
  const double r_min = [&] {
    double r = 0;
    for (std::size_t k = 0; k < p.n_owned(); ++k) r = k == 0 ? p.radius[k] : std::min(r, p.radius[k]);
    return r;
  }();
  const double travel = r_min > 0 ? v_max * dt / (sim.config().max_step_travel * r_min) : 0;
  causes.push_back({std::max(ratio / 0.3, travel),
                    fmt::format("time step: dt = {:.3g} dt_Rayleigh (practice 0.1-0.3), and the fastest grain moves "
                                "{:.2g} of the per-step limit {:g} R_min; lower dt (simulation.dt or "
                                "dt_rayleigh_fraction)",
                                ratio, travel, sim.config().max_step_travel)});
  // bonds add springs the Rayleigh step does not know (sim/critical_step.cpp)
  if (sim.bonds().size() > 0) {
    const sim::CriticalStep cs = sim.rows_critical_step();
    if (std::isfinite(cs.dt) && cs.dt > 0)
      causes.push_back(
          {dt / cs.dt, fmt::format("bonded time step: dt = {:.3g} of the packing's critical step {:.3g} s at the "
                                   "blow-up (grain {}: {} contacts and bonds); lower dt (simulation.dt or "
                                   "dt_rayleigh_fraction)",
                                   dt / cs.dt, cs.dt, cs.id, cs.springs)});
  }
  std::stable_sort(causes.begin(), causes.end(), [](const Cause& a, const Cause& b) { return a.score > b.score; });
  msg += "\n  likely causes, from the evidence (score: 1 is the limit of each):";
  int shown = 0;
  for (const auto& cs : causes)
    if (cs.score >= 0.5 || shown == 0) msg += fmt::format("\n    {}. [{:.2g}] {}", ++shown, cs.score, cs.text);
  return msg;
}

}  // namespace granum::app
