#include "granum/app/blowup_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/runner.hpp"
#include "granum/io/checkpoint.hpp"
#include "granum/io/vtk_writer.hpp"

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

// After a blow-up, blowup/ in the run folder keeps the last good step and the blown-up one:
// last_good.ckpt (restartable: granum restart DIR/blowup/last_good.ckpt), blown_up.ckpt (for
// inspection; a restart refuses its non-finite values), and last_good/ and blown_up/ ParaView
// series (particles.pvd). The last good step is replayed, bitwise, from the run's last checkpoint
// (or from the start) to the step before the blow-up: nothing is copied per step in the run.
std::string keep_blow_up(const Runner& r, const CaseConfig& c, const std::filesystem::path& resumed_from) {
  const std::filesystem::path& out = r.options().out;
  const std::vector<io::InputFile>& inputs = r.options().inputs;
  const std::filesystem::path dir = out / "blowup";
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  const std::int64_t step = r.sim().step_count();  // the engine threw before counting the bad step
  io::VtkOptions vo;
  vo.contacts = c.output.vtk_contacts;
  std::string good = "not kept";
  // only what the physics needs: no callbacks of the caller (Python's run without the GIL here)
  RunOptions ro;
  ro.out = dir / "replay";
  ro.inputs = inputs;
  ro.extra_series = r.options().extra_series;  // resume() wants the run's columns; their values are dropped
  if (!ro.extra_series.empty()) {
    std::string nans;
    for (std::size_t k = 0; k < ro.extra_series.size(); ++k) nans += ",nan";
    ro.extra_series_row = [nans] { return nans; };
  }
  try {
    ro.quiet = true;
    ro.stop_at_step = step;
    const std::filesystem::path from = !r.last_checkpoint().empty() ? r.last_checkpoint() : resumed_from;
    std::unique_ptr<Runner> replay;
    CaseConfig rc = c;
    if (from.empty()) {
      BuiltCase b = build_case(rc);
      b.warnings.clear();  // the run printed them
      replay = std::make_unique<Runner>(rc, std::move(b), ro);
    } else {
      const io::CheckpointMeta meta = io::read_checkpoint_meta(from);
      BuiltCase b = build_case(rc, BuildOptions{false});
      io::restore_checkpoint(from, *b.sim);
      replay = std::make_unique<Runner>(rc, std::move(b), ro);
      replay->resume(decode_runner_state(meta.runner_state), out, from);
    }
    replay->run();
    if (replay->sim().step_count() == step) {
      io::VtkSeries(dir / "last_good", vo).write_frame(replay->sim());
      std::filesystem::rename(ro.out / "checkpoints" / "stop.ckpt", dir / "last_good.ckpt");
      good = fmt::format(
          "last_good.ckpt and last_good/particles.pvd (step {}; continue with: granum restart {} "
          "--out NEW_DIR)",
          step, (dir / "last_good.ckpt").string());
    }
  } catch (const std::exception& e) {
    good = fmt::format("not kept (the replay failed: {})", e.what());
  }
  std::filesystem::remove_all(ro.out, ec);
  // on several ranks, all ranks' grains (collective: every rank keeps its blow-up)
  const std::unique_ptr<sim::Simulation> all = r.sim().decomposed() ? r.sim().replica() : nullptr;
  const sim::Simulation& bad = all ? *all : r.sim();
  io::VtkSeries(dir / "blown_up", vo).write_frame(bad);
  io::CheckpointMeta meta;
  meta.case_path = c.path;
  meta.case_text = c.text;
  meta.overrides = c.overrides;
  meta.seed = c.simulation.seed;
  meta.runner_state = encode(r.state());
  meta.inputs = inputs;
  io::write_checkpoint(dir / "blown_up.ckpt", bad, meta);
  return fmt::format("kept in {}: the last good step: {}; the blown-up step: blown_up.ckpt and blown_up/particles.pvd",
                     dir.string(), good);
}

}  // namespace granum::app
