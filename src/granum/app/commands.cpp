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

#include "granum/app/blowup_report.hpp"
#include "granum/app/case_builder.hpp"
#include "granum/app/case_keys.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/check_command.hpp"
#include "granum/app/continuation.hpp"
#include "granum/app/progress.hpp"
#include "granum/app/restart.hpp"
#include "granum/app/restart_guard.hpp"
#include "granum/app/runner.hpp"
#include "granum/app/unit_sanity.hpp"
#include "granum/core/error.hpp"
#include "granum/io/checkpoint.hpp"
#include "granum/io/vtk_writer.hpp"
#include "granum/parallel/comm.hpp"
#include "granum/protocol/lab_test.hpp"

namespace granum::app {

namespace fs = std::filesystem;

namespace {

// The rank of this process in a run on several MPI ranks, else 0: only rank 0 speaks and writes.
int g_rank = 0;

// Maps the error types to exit statuses, with one readable message on stderr. On several ranks,
// the errors every rank meets alike (the case, a blow-up) are told by rank 0 alone.
int guarded(const std::function<int()>& fn) {
  try {
    return fn();
  } catch (const InputError& e) {
    if (g_rank == 0) std::fprintf(stderr, "granum: error: %s\n", e.what());
    return exit_input;
  } catch (const FileFormatError& e) {
    if (g_rank == 0) std::fprintf(stderr, "granum: error: %s\n", e.what());
    return exit_input;
  } catch (const BlowUpError& e) {
    if (g_rank == 0) std::fprintf(stderr, "granum: the simulation blew up: %s\n", e.what());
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

int finish(Runner& r, const fs::path& out) {
  const RunOutcome res = r.run();
  const std::int64_t grains = r.sim().grain_count();  // of all ranks (collective)
  if (g_rank != 0)
    return res == RunOutcome::interrupted  ? exit_interrupted
           : res == RunOutcome::incomplete ? exit_incomplete
                                           : exit_ok;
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
    std::fprintf(stderr, "granum: incomplete: %s; %lld grains, t = %.6g s, %lld steps; results in %s\n",
                 r.missed().c_str(), static_cast<long long>(grains), sim.time(),
                 static_cast<long long>(sim.step_count()), out.string().c_str());
    return exit_incomplete;
  }
  std::fprintf(stderr, "granum: done: %lld grains, t = %.6g s, %lld steps; results in %s\n",
               static_cast<long long>(grains), sim.time(), static_cast<long long>(sim.step_count()),
               out.string().c_str());
  if (const std::string ph = phase_line(sim, r.timings()); !ph.empty()) std::fprintf(stderr, "  %s\n", ph.c_str());
  return exit_ok;
}

// finish(), keeping the blown-up state when the engine blows up
int finish_or_keep(Runner& r, const fs::path& out, const CaseConfig& c, const fs::path& resumed_from) {
  try {
    return finish(r, out);
  } catch (const BlowUpError&) {
    try {
      const std::string kept = keep_blow_up(r, c, resumed_from);
      if (g_rank == 0) std::fprintf(stderr, "granum: %s\n", kept.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "granum: warning: the blown-up state could not be kept: %s\n", e.what());
    }
    throw;
  }
}

}  // namespace

int cmd_run(const RunArgs& a) {
  catch_stop_signals();
  g_rank = a.comm ? a.comm->rank() : 0;
  // On several ranks every rank runs the case; rank 0 writes the run folder and speaks, the others
  // write theirs into a temporary folder that goes at the end (docs/parallel.md).
  fs::path scratch;
  const int rc = guarded([&] {
    const CaseConfig c = load(a);
    set_threads(c.simulation.threads);
    BuildOptions bo;
    bo.granule_log = !a.quiet && g_rank == 0;
    bo.granule_save = g_rank == 0;  // every rank builds the granule; one writes its file
    BuiltCase b = build_case(c, bo);
    fs::path out = out_dir(a, c);
    if (g_rank != 0) {
      scratch = fs::temp_directory_path() / fmt::format("granum-rank{}-{}", g_rank, ::getpid());
      out = scratch;
    }
    remove_stale_temporaries(out);  // a killed run's NAME.tmpPID files
    RunOptions o;
    o.out = out;
    o.quiet = a.quiet || g_rank != 0;
    if (g_rank != 0) o.message = [](const std::string&) {};
    o.command_line = a.command_line;
    o.inputs = case_inputs(c);
    o.comm = a.comm;
    const std::vector<std::string> warnings = b.warnings;
    Runner r(c, std::move(b), o);
    try {
      return finish_or_keep(r, out, c, {});
    } catch (const BlowUpError& e) {
      throw BlowUpError(with_unit_note(e.what(), warnings));  // a unit slip is the likely cause
    }
  });
  if (!scratch.empty()) {
    std::error_code ec;
    fs::remove_all(scratch, ec);
  }
  return rc;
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

int cmd_restart(const RunArgs& a) {
  catch_stop_signals();
  g_rank = a.comm ? a.comm->rank() : 0;
  fs::path scratch;  // as for run: the folder of a rank other than 0
  if (g_rank != 0) scratch = fs::temp_directory_path() / fmt::format("granum-rank{}-{}", g_rank, ::getpid());
  const int rc = guarded([&] {
    RestartRequest q;
    q.checkpoint = a.case_path;
    q.out = g_rank != 0 ? scratch.string() : a.out;
    q.sets = a.sets;
    q.threads = a.threads;
    q.accept_changed = a.accept_changed;
    PreparedRestart p = prepare_restart(q);
    RunOptions o;
    o.out = p.out;
    o.quiet = a.quiet || g_rank != 0;
    if (g_rank != 0) o.message = [](const std::string&) {};
    o.command_line = a.command_line;
    o.inputs = p.inputs;
    o.comm = a.comm;
    Runner r(p.config, std::move(p.built), o);
    if (g_rank == 0)
      for (const auto& s : p.changed) std::fprintf(stderr, "granum: warning: --accept-changed: %s\n", s.c_str());
    resume_restart(r, p, q);
    return finish_or_keep(r, p.out, p.config, p.checkpoint);
  });
  if (!scratch.empty()) {
    std::error_code ec;
    fs::remove_all(scratch, ec);
  }
  return rc;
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
