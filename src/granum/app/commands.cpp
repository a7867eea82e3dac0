#include "granum/app/commands.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <new>

#include <fmt/format.h>
#include <omp.h>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_keys.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/check_command.hpp"
#include "granum/app/continuation.hpp"
#include "granum/app/progress.hpp"
#include "granum/app/restart_guard.hpp"
#include "granum/app/runner.hpp"
#include "granum/app/unit_sanity.hpp"
#include "granum/core/error.hpp"
#include "granum/io/checkpoint.hpp"
#include "granum/io/vtk_writer.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

namespace fs = std::filesystem;

namespace {

// Maps the error types to exit statuses, with one readable message on stderr.
int guarded(const std::function<int()>& fn) {
  try {
    return fn();
  } catch (const InputError& e) {
    std::fprintf(stderr, "granum: error: %s\n", e.what());
    return exit_input;
  } catch (const FileFormatError& e) {
    std::fprintf(stderr, "granum: error: %s\n", e.what());
    return exit_input;
  } catch (const BlowUpError& e) {
    std::fprintf(stderr, "granum: the simulation blew up: %s\n", e.what());
    return exit_blow_up;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "granum: error: out of memory: the case needs more memory than this machine (or its limit, ulimit "
                 "-v) gives; lower the number of grains (count, volume, lattice counts, the imported file) or the "
                 "outputs held in memory\n");
    return exit_runtime;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granum: error: %s\n", e.what());
    return exit_runtime;
  }
}

CaseConfig load(const RunArgs& a) {
  CaseConfig c = load_case(a.case_path, a.sets);
  if (a.seed) c.simulation.seed = *a.seed;
  if (a.threads > 0) c.simulation.threads = a.threads;
  return c;
}

void set_threads(int n) {
  if (n > 0) omp_set_num_threads(n);
}

fs::path out_dir(const RunArgs& a, const CaseConfig& c) {
  if (!a.out.empty()) return a.out;
  if (!c.output.dir.empty()) return c.output.dir;
  return fs::path("runs") / c.name;
}

// After a blow-up, blowup/ in the run folder keeps the last good step and the blown-up one:
// last_good.ckpt (restartable: granum restart DIR/blowup/last_good.ckpt), blown_up.ckpt (for
// inspection; a restart refuses its non-finite values), and last_good/ and blown_up/ ParaView
// series (particles.pvd). The last good step is replayed, bitwise, from the run's last checkpoint
// (or from the start) to the step before the blow-up: nothing is copied per step in the run.
void keep_blow_up(const Runner& r, const fs::path& out, const CaseConfig& c, const RunOptions& o,
                  const fs::path& resumed_from) {
  const fs::path dir = out / "blowup";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const std::int64_t step = r.sim().step_count();  // the engine threw before counting the bad step
  io::VtkOptions vo;
  vo.contacts = c.output.vtk_contacts;
  std::string good = "not kept";
  RunOptions ro = o;
  ro.out = dir / "replay";
  try {
    ro.quiet = true;
    ro.stop_at_step = step;
    const fs::path from = !r.last_checkpoint().empty() ? r.last_checkpoint() : resumed_from;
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
      fs::rename(ro.out / "checkpoints" / "stop.ckpt", dir / "last_good.ckpt");
      good = fmt::format(
          "last_good.ckpt and last_good/particles.pvd (step {}; continue with: granum restart {} "
          "--out NEW_DIR)",
          step, (dir / "last_good.ckpt").string());
    }
  } catch (const std::exception& e) {
    good = fmt::format("not kept (the replay failed: {})", e.what());
  }
  fs::remove_all(ro.out, ec);
  io::VtkSeries(dir / "blown_up", vo).write_frame(r.sim());
  io::CheckpointMeta meta;
  meta.case_path = c.path;
  meta.case_text = c.text;
  meta.overrides = c.overrides;
  meta.seed = c.simulation.seed;
  meta.runner_state = encode(r.state());
  meta.inputs = o.inputs;
  io::write_checkpoint(dir / "blown_up.ckpt", r.sim(), meta);
  std::fprintf(stderr,
               "granum: kept in %s: the last good step: %s; the blown-up step: blown_up.ckpt and "
               "blown_up/particles.pvd\n",
               dir.string().c_str(), good.c_str());
}

int finish(Runner& r, const fs::path& out) {
  const RunOutcome res = r.run();
  if (res == RunOutcome::interrupted) {
    std::fprintf(stderr, "granum: interrupted; checkpoint %s\n  continue with: granum restart %s\n",
                 r.last_checkpoint().c_str(), r.last_checkpoint().c_str());
    return exit_interrupted;
  }
  const auto& sim = r.sim();
  const std::string summary = r.summary();
  if (!summary.empty()) std::fprintf(stdout, "%s", summary.c_str());
  std::fflush(stdout);
  if (res == RunOutcome::incomplete) {
    std::fprintf(stderr, "granum: incomplete: %s; %zu grains, t = %.6g s, %lld steps; results in %s\n",
                 r.missed().c_str(), sim.particles().n_owned(), sim.time(), static_cast<long long>(sim.step_count()),
                 out.string().c_str());
    return exit_incomplete;
  }
  std::fprintf(stderr, "granum: done: %zu grains, t = %.6g s, %lld steps; results in %s\n", sim.particles().n_owned(),
               sim.time(), static_cast<long long>(sim.step_count()), out.string().c_str());
  if (const std::string ph = phase_line(sim, r.timings()); !ph.empty()) std::fprintf(stderr, "  %s\n", ph.c_str());
  return exit_ok;
}

// finish(), keeping the blown-up state when the engine blows up
int finish_or_keep(Runner& r, const fs::path& out, const CaseConfig& c, const RunOptions& o,
                   const fs::path& resumed_from) {
  try {
    return finish(r, out);
  } catch (const BlowUpError&) {
    try {
      keep_blow_up(r, out, c, o, resumed_from);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "granum: warning: the blown-up state could not be kept: %s\n", e.what());
    }
    throw;
  }
}

}  // namespace

int cmd_run(const RunArgs& a) {
  catch_stop_signals();
  return guarded([&] {
    const CaseConfig c = load(a);
    set_threads(c.simulation.threads);
    BuildOptions bo;
    bo.granule_log = !a.quiet;
    BuiltCase b = build_case(c, bo);
    const fs::path out = out_dir(a, c);
    remove_stale_temporaries(out);  // a killed run's NAME.tmpPID files
    RunOptions o;
    o.out = out;
    o.quiet = a.quiet;
    o.command_line = a.command_line;
    o.inputs = case_inputs(c);
    const std::vector<std::string> warnings = b.warnings;
    Runner r(c, std::move(b), o);
    try {
      return finish_or_keep(r, out, c, o, {});
    } catch (const BlowUpError& e) {
      throw BlowUpError(with_unit_note(e.what(), warnings));  // a unit slip is the likely cause
    }
  });
}

int cmd_check(const RunArgs& a) {
  return guarded([&] {
    const CaseConfig c = load(a);
    set_threads(c.simulation.threads);
    BuildOptions bo;
    bo.granules = false;  // a granule build takes seconds to minutes: check validates, `run` builds
    BuiltCase b = build_case(c, bo);
    return check_case(c, b);
  });
}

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

int cmd_restart(const RunArgs& a) {
  catch_stop_signals();
  return guarded([&] {
    const fs::path ckpt = find_checkpoint(a.case_path);
    const io::CheckpointMeta meta = io::read_checkpoint_meta(ckpt);
    // the inputs the run began with: refused when changed, unless accepted (restart_guard.hpp)
    std::vector<std::string> changed;
    if (meta.has_inputs) changed = changed_inputs(meta.inputs);
    if (!changed.empty() && !a.accept_changed) {
      std::string all;
      for (const auto& s : changed) all += "\n  " + s;
      throw InputError(fmt::format(
          "{}: cannot continue this run: an input changed since it began:{}\n  a continuation would not be the run "
          "it continues. Restore the file, or pass --accept-changed to continue with the files as they are now (the "
          "case text is always the one stored in the checkpoint)",
          ckpt.string(), all));
    }
    // the case's path as the run resolved it (meta.case_path may be relative to another folder)
    const std::string case_path = meta.has_inputs && !meta.inputs.empty() ? meta.inputs[0].path : meta.case_path;
    // --set on a restart changes the case from here on (docs/cli.md, "Continuing a run")
    std::vector<std::string> overrides = meta.overrides;
    overrides.insert(overrides.end(), a.sets.begin(), a.sets.end());
    CaseConfig c = parse_case(meta.case_text, case_path, overrides);
    c.simulation.seed = meta.seed;
    if (a.threads > 0) c.simulation.threads = a.threads;
    set_threads(c.simulation.threads);
    RunnerState st = decode_runner_state(meta.runner_state);
    BuiltCase b = build_case(c, BuildOptions{false});
    io::restore_checkpoint(ckpt, *b.sim);
    // the run's folder is the one the checkpoint lies in, never the one stored in it: a copied
    // folder continues in the copy, and the original is left alone
    const fs::path from = run_folder_of(ckpt);
    const fs::path out = a.out.empty() ? from : fs::path(a.out);
    const auto later = later_checkpoints(out, b.sim->step_count());
    if (!later.empty())
      throw InputError(fmt::format(
          "{}: {} holds a later checkpoint ({}) of this run; continuing from step {} there would overwrite the "
          "later part of the run. Restart from the newest checkpoint (granum restart {}), or give --out NEW_DIR",
          ckpt.string(), out.string(), later.back().filename().string(), b.sim->step_count(), out.string()));
    remove_stale_temporaries(out);
    RunOptions o;
    o.out = out;
    o.quiet = a.quiet;
    o.command_line = a.command_line;
    o.inputs = case_inputs(c);
    if (meta.has_inputs && !meta.inputs.empty()) o.inputs[0].path = meta.inputs[0].path;
    Runner r(c, std::move(b), o);
    for (const auto& s : changed) std::fprintf(stderr, "granum: warning: --accept-changed: %s\n", s.c_str());
    const std::uint32_t at = st.stage;
    r.resume(st, from, ckpt);
    if (!a.sets.empty()) {
      const CaseConfig before = parse_case(meta.case_text, case_path, meta.overrides);
      const std::size_t k = first_changed_stage(before, c);
      if (k >= c.stages.size() && at >= c.stages.size())
        throw InputError(fmt::format(
            "restart --set {}: the run is finished and the change touches none of its stages, so there is nothing to "
            "continue; raise a stage's target, add load steps or stages, or start a new run",
            a.sets.front()));
      std::vector<std::string> names;
      for (const auto& s : before.stages) names.push_back(s.name);
      r.continue_at(k, names);
    }
    return finish_or_keep(r, out, c, o, ckpt);
  });
}

int cmd_keys(const std::string& section, const std::vector<const KeyTable*>& extra) {
  return guarded([&] {
    std::vector<std::string> names;
    for (const KeyTable* t : all_key_tables()) {
      names.push_back(t->section);
      if (section.empty() || section == t->section || section == t->group) std::printf("%s\n", t->markdown().c_str());
    }
    for (const KeyTable* t : extra) {
      names.push_back(t->section);
      if (section == t->section || section == t->group) std::printf("%s\n", t->markdown().c_str());
    }
    if (!section.empty() && std::find(names.begin(), names.end(), section) == names.end())
      throw InputError(fmt::format("keys {}: no key table for this section; tables: {}", section, join(names)));
    return exit_ok;
  });
}

int cmd_plot(const std::string& run_dir) {
  return guarded([&] {
    if (!fs::exists(fs::path(run_dir) / "series.csv"))
      throw InputError(
          fmt::format("{}: not a run folder (no series.csv); give the folder `granum run` wrote", run_dir));
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("GRANUM_PLOT_SCRIPT")) candidates.emplace_back(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      fs::path d = exe.parent_path();
      candidates.push_back(d / ".." / "share" / "granum" / "granum_plot.py");
      for (int k = 0; k < 5 && !d.empty(); ++k, d = d.parent_path())
        candidates.push_back(d / "scripts" / "granum_plot.py");
    }
    candidates.push_back(fs::path(GRANUM_SOURCE_DIR) / "scripts" / "granum_plot.py");
    fs::path script;
    for (const auto& c : candidates)
      if (fs::is_regular_file(c)) {
        script = c;
        break;
      }
    if (script.empty())
      throw std::runtime_error("cannot find scripts/granum_plot.py (set GRANUM_PLOT_SCRIPT to its path)");
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("cannot start /usr/bin/python3");
    if (pid == 0) {
      const std::string s = script.string();
      ::execl("/usr/bin/python3", "python3", s.c_str(), run_dir.c_str(), static_cast<char*>(nullptr));
      std::perror("granum: cannot run /usr/bin/python3");
      ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFEXITED(status)) return WEXITSTATUS(status) == 0 ? exit_ok : exit_runtime;
    return exit_runtime;
  });
}

}  // namespace granum::app
