#include "granum/app/restart.hpp"

#include <cstdint>

#include <fmt/format.h>
#include <omp.h>

#include "granum/app/case_parser.hpp"
#include "granum/app/continuation.hpp"
#include "granum/app/restart_guard.hpp"
#include "granum/app/runner.hpp"
#include "granum/core/error.hpp"

namespace granum::app {

namespace fs = std::filesystem;

std::string find_checkpoint(const std::string& path) {
  fs::path p(path);
  if (!fs::is_directory(p)) return path;
  if (fs::is_directory(p / "checkpoints")) p /= "checkpoints";
  fs::path best;
  std::int64_t best_step = -1;
  for (const auto& e : fs::directory_iterator(p)) {
    const auto k = checkpoint_step(e.path().filename().string());  // stray names are not the run's
    if (k && *k > best_step) {
      best = e.path();
      best_step = *k;
    }
  }
  // a completed run's final.ckpt is written after every periodic one
  if (fs::exists(p / "final.ckpt") &&
      (best.empty() || fs::last_write_time(p / "final.ckpt") >= fs::last_write_time(best)))
    best = p / "final.ckpt";
  if (best.empty()) throw InputError(fmt::format("{}: no checkpoint (step_*.ckpt or final.ckpt) in this folder", path));
  return best.string();
}

PreparedRestart prepare_restart(const RestartRequest& q) {
  const fs::path ckpt = find_checkpoint(q.checkpoint);
  const io::CheckpointMeta meta = io::read_checkpoint_meta(ckpt);
  std::vector<std::string> changed;
  if (meta.has_inputs) changed = changed_inputs(meta.inputs);
  if (!changed.empty() && !q.accept_changed) {
    std::string all;
    for (const auto& s : changed) all += "\n  " + s;
    throw InputError(fmt::format(
        "{}: cannot continue this run: an input changed since it began:{}\n  a continuation would not be the run "
        "it continues. Restore the file, or pass {} to continue with the files as they are now (the case text is "
        "always the one stored in the checkpoint)",
        ckpt.string(), all, q.accept_hint));
  }
  // the case's path as the run resolved it (meta.case_path may be relative to another folder)
  const std::string case_path = meta.has_inputs && !meta.inputs.empty() ? meta.inputs[0].path : meta.case_path;
  std::vector<std::string> overrides = meta.overrides;
  overrides.insert(overrides.end(), q.sets.begin(), q.sets.end());
  PreparedRestart p{ckpt,
                    run_folder_of(ckpt),
                    {},
                    parse_case(meta.case_text, case_path, meta.overrides),
                    parse_case(meta.case_text, case_path, overrides),
                    {},
                    decode_runner_state(meta.runner_state),
                    {},
                    std::move(changed)};
  p.config.simulation.seed = meta.seed;
  if (q.threads > 0) p.config.simulation.threads = q.threads;
  if (p.config.simulation.threads > 0) omp_set_num_threads(p.config.simulation.threads);
  p.built = build_case(p.config, BuildOptions{false});
  io::restore_checkpoint(ckpt, *p.built.sim);
  // the run's folder is the one the checkpoint lies in, never the one stored in it: a copied
  // folder continues in the copy, and the original is left alone
  p.out = q.out.empty() ? p.from : fs::path(q.out);
  const std::int64_t step = p.built.sim->step_count();
  const auto later = later_checkpoints(p.out, step);
  if (!later.empty())
    throw InputError(fmt::format(
        "{}: {} holds a later checkpoint ({}) of this run; continuing from step {} there would overwrite the "
        "later part of the run. Restart from the newest checkpoint (of {}), or give {}",
        ckpt.string(), p.out.string(), later.back().filename().string(), step, p.out.string(), q.out_hint));
  remove_stale_temporaries(p.out);  // a killed run's NAME.tmpPID files
  p.inputs = case_inputs(p.config);
  if (meta.has_inputs && !meta.inputs.empty()) p.inputs[0].path = meta.inputs[0].path;
  return p;
}

void resume_restart(Runner& r, const PreparedRestart& p, const RestartRequest& q) {
  const std::uint32_t at = p.state.stage;
  r.resume(p.state, p.from, p.checkpoint);
  if (q.sets.empty()) return;
  const std::size_t k = first_changed_stage(p.before, p.config);
  if (k >= p.config.stages.size() && at >= p.config.stages.size())
    throw InputError(fmt::format(
        "restart --set {}: the run is finished and the change touches none of its stages, so there is nothing to "
        "continue; raise a stage's target, add load steps or stages, or start a new run",
        q.sets.front()));
  std::vector<std::string> names;
  for (const auto& s : p.before.stages) names.push_back(s.name);
  r.continue_at(k, names);
}

}  // namespace granum::app
